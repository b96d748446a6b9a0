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


def harness_main():
    """scripts/bench.sh: the three variants interleaved run by run; accuracy: the ring's
    outputs after the run are the same with the Python unit as with the Rust one."""
    import sys
    import time

    sys.path.insert(0, str(HERE.parent))
    import harness

    global STEPS
    args = harness.parse_args(__doc__)
    STEPS = 2000 if args.quick else 5000
    reps = 2 if args.quick else 7
    tmp = Path(tempfile.mkdtemp())
    (tmp / "trivial_units.py").write_text((HERE / "trivial_units.py").read_text())
    final = {}

    def inproc(kind):
        path = tmp / f"{kind}.toml"
        path.write_text(system(kind))

        def f():
            sim = mimic.System.load(str(path)).start(out=str(tmp / kind))
            t0 = time.perf_counter()
            sim.run_until(STEPS / 1000)
            wall = time.perf_counter() - t0
            final[kind] = (float(sim.get("a.y")), float(sim.get("b.y")))
            sim.close()
            return wall / STEPS

        return f

    binary = str(harness.REPO / "target/release/mimic")

    def child_run(path, remote_rust):
        """One `mimic run` of `path`; for the Rust child, a `mimic serve` of unit a beside it."""
        server = None
        if remote_rust:
            server = subprocess.Popen([binary, "serve", str(path), "--unit", "a"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            out = subprocess.run([binary, "run", str(path), "--json", "-q", "--out", str(tmp / "child")],
                                 capture_output=True, text=True, check=True, timeout=120)
        finally:
            if server is not None:
                try:
                    server.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    server.kill()
        s = json.loads(out.stdout)
        return s["steps"], s["wall_seconds"]

    def f_child(remote_rust):
        """Per-step cost of the ring with unit a in a child process: the wall time of a long
        run minus a short one over the step difference, so the child's start (Python's
        imports, the Zenoh session) is not counted as stepping."""
        short, long = STEPS // 2, STEPS * 3 // 2
        paths = []
        for steps in (short, long):
            path = tmp / f"child_{'rust' if remote_rust else 'python'}_{steps}.toml"
            text = system("rust" if remote_rust else "python").replace("stop = ", f"stop = {steps / 1000} #", 1)
            if remote_rust:
                text = text.replace('kind = "delay"\nparameters', 'kind = "delay"\nremote = true\nparameters', 1)
            path.write_text(text)
            paths.append(path)

        def f():
            (s0, w0), (s1, w1) = child_run(paths[0], remote_rust), child_run(paths[1], remote_rust)
            final["rust_child_steps" if remote_rust else "child_steps"] = (s0, s1) == (short, long)
            return (w1 - w0) / (s1 - s0)

        return f

    with harness.Run(args) as run:
        t = harness.interleave({"rust": inproc("rust"), "python": inproc("python"), "child": f_child(False),
                                "rust_child": f_child(True)}, reps=reps)
        err = max(abs(x - y) for x, y in zip(final["python"], final["rust"]))
        base = harness.peer("mimic, Rust delay unit in-process (same run)", harness.commit(), t["rust"], scale=1e6)
        run.add(harness.row("python_unit_pyo3", "two-unit ring, one trivial Python mimic.Unit in-process (PyO3) vs the Rust delay unit, per step",
                            unit="us", mimic=t["python"], mimic_scale=1e6, peer=base,
                            accuracy=harness.accuracy("max |a.y, b.y (Python) - (Rust)| at the end", mimic_error=err, tolerance=0.0, reference="the Rust-unit run"),
                            notes=f"{STEPS} steps per run, {reps} interleaved runs; ratio < 1: the Python unit is slower"))
        run.add(harness.row("python_unit_child", "the same ring with the Python unit in a child process over Zenoh (`mimic run`, kind python) vs the Rust delay unit in-process, per step",
                            unit="us", mimic=t["child"], mimic_scale=1e6, peer=base,
                            accuracy=harness.accuracy("steps run == steps asked", passed=final["child_steps"], reference="the system file"),
                            notes=f"per step = (wall of {STEPS * 3 // 2} steps - wall of {STEPS // 2}) / {STEPS} (the child's start not counted), {reps} interleaved runs"))
        rust_child = harness.peer("mimic, Rust delay unit in a child process (`mimic serve`, remote = true; same run)", harness.commit(), t["rust_child"], scale=1e6)
        run.add(harness.row("python_unit_child_vs_rust_child", "the ring with unit a in a child process over Zenoh: the Python unit (kind python) vs the Rust delay unit served by `mimic serve`, per step",
                            unit="us", mimic=t["child"], mimic_scale=1e6, peer=rust_child,
                            accuracy=harness.accuracy("steps run == steps asked (both)", passed=final["child_steps"] and final["rust_child_steps"], reference="the system file"),
                            notes=f"issue 21's target: within 1.2x (ratio >= 0.83); per step by the difference of a {STEPS * 3 // 2}- and a {STEPS // 2}-step run, {reps} interleaved runs"))

def main():
    import sys

    if "--json" in sys.argv[1:] or "--quick" in sys.argv[1:]:
        return harness_main()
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
