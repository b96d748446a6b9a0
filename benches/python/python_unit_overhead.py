"""Step overhead of a Python unit: in-process (PyO3) and in a child process over Zenoh,
next to the same system with Rust units, in one run.

    PATH=target/release:$PATH .venv/bin/python benches/python/python_unit_overhead.py
"""

import json
import subprocess
import tempfile
from pathlib import Path

import mimic

HERE = Path(__file__).resolve().parent
STEPS = 5000


def system(kind_a: str) -> str:
    a = 'kind = "python"\nmodule = "trivial_units:Delay"' if kind_a == "python" else 'kind = "delay"\nparameters = { increment = 1.0 }'
    return f"""
[system]
name = "pyoverhead"
stop = {STEPS / 1000}
step = "1ms"
[zenoh]
endpoint = "tcp/127.0.0.1:17521"
[[units]]
name = "a"
{a}
[[units]]
name = "b"
kind = "delay"
[[connections]]
from = "a.y"
to = "b.u"
[[connections]]
from = "b.y"
to = "a.u"
"""


def main():
    tmp = Path(tempfile.mkdtemp())
    (tmp / "trivial_units.py").write_text((HERE / "trivial_units.py").read_text())
    results = {}
    for label, kind in [("rust unit, in-process", "rust"), ("python unit, in-process (PyO3)", "python")]:
        path = tmp / f"{kind}.toml"
        path.write_text(system(kind))
        best = min(mimic.System.load(str(path)).run(out=str(tmp / kind))["summary"]["wall_seconds"] for _ in range(3))
        results[label] = best / STEPS
    path = tmp / "child.toml"
    path.write_text(system("python"))
    runs = []
    for _ in range(3):
        out = subprocess.run(["mimic", "run", str(path), "--json", "-q", "--out", str(tmp / "child")], capture_output=True, text=True, check=True)
        runs.append(json.loads(out.stdout)["wall_seconds"])
    results["python unit, child process over Zenoh"] = min(runs) / STEPS
    for label, per in results.items():
        print(f"{label:42s} {per * 1e6:9.2f} us per step")


if __name__ == "__main__":
    main()
