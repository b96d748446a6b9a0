"""``python -m mimic_adapters serve SYSTEM.toml --unit NAME``: serve one unit of a system
file over Zenoh with the file's ``[zenoh]`` settings, until the master terminates it."""

import argparse
import sys


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m mimic_adapters", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    serve = sub.add_parser("serve", help="serve one unit of a system file over Zenoh")
    serve.add_argument("system", help="the TOML system file")
    serve.add_argument("--unit", required=True, help="the [[units]] name to serve")
    serve.add_argument("--run", default=None, help="serve this run only (set by the master for its children)")
    args = parser.parse_args(argv)

    import mimic

    try:
        mimic._native.serve_system_unit(args.system, args.unit, args.run)
    except mimic.MimicError as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    return 0


if __name__ == "__main__":
    sys.exit(main())
