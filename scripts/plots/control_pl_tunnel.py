"""Runs the tunnel_button scenario (thesis Sec. 3.9.2) and copies its report figures into
docs/img/control/ (pl_tunnel_paths.png, pl_tunnel_kappa_clearance.png) for docs/control.md and
docs/scenarios/tunnel_button.md.

    cargo build --release -p mimic-cli
    .venv/bin/python scripts/plots/control_pl_tunnel.py
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    out = REPO / "out" / "tunnel_button"
    mimic = REPO / "target" / "release" / "mimic"
    env = {**os.environ, "PATH": f"{mimic.parent}:{os.environ.get('PATH', '')}"}
    subprocess.run([str(mimic), "run", str(REPO / "scenarios" / "tunnel_button.toml"), "--out", str(out), "-q", "--no-report"],
                   check=True, env=env)
    subprocess.run([sys.executable, str(REPO / "scenarios" / "reports" / "tunnel_button.py"), "--out", str(out),
                    "--system", str(REPO / "scenarios" / "tunnel_button.toml")], check=True, env=env)
    dst = REPO / "docs" / "img" / "control"
    dst.mkdir(parents=True, exist_ok=True)
    for src, name in (("paths.png", "pl_tunnel_paths.png"), ("kappa_clearance_button.png", "pl_tunnel_kappa_clearance.png")):
        shutil.copyfile(out / src, dst / name)
        print(f"wrote {dst / name}")


if __name__ == "__main__":
    main()
