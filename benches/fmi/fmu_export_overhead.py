"""FMU export benchmarks (docs/benchmarks.md, "FMU export"), interleaved and repeated in
one run:

1. What the FMI layer adds to a trivial unit: the exported `delay` FMU stepped by a bare C
   loop (bare_loop.c: fmi3SetFloat64, fmi3DoStep, fmi3GetFloat64 per step) against the
   built-in `delay` stepped by mimic's master (a two-delay Gauss-Seidel loop, per unit
   step; difference of N- and 4N-step runs). Target: under 200 ns added.
2. The exported LTE planner (scenarios/lte_replan.toml's parameters) per step under FMPy's
   low-level API (an FMU3Slave loop of doStep + getFloat64) against the built-in planner under `mimic run`, with the largest
   difference of their outputs beside the ratio.

    .venv/bin/python benches/fmi/fmu_export_overhead.py [--quick]
"""

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import fmpy
import numpy as np

REPO = Path(__file__).resolve().parents[2]
MIMIC = REPO / "target" / "release" / "mimic"
sys.path.insert(0, str(Path(__file__).parent))
import fmu_overhead as imp  # noqa: E402  (the delay-loop system and the wall-time helper)


def bare_exported(exe, fmu, steps):
    md = fmpy.read_model_description(str(fmu))
    d = Path(fmpy.extract(str(fmu), unzipdir=str(fmu.with_suffix(".unzipped"))))
    lib = d / "binaries" / "x86_64-linux" / f"{md.coSimulation.modelIdentifier}.so"
    out = subprocess.run([str(exe), str(lib), md.guid, str(d / "resources") + "/", str(steps), "0.001"],
                         capture_output=True, text=True, check=True)
    return float(out.stdout.split()[0])


def fmpy_loop(path, stop):
    """The planner under FMPy's low-level API: instantiate and initialize (not timed), then
    doStep and read q each step, as a careful FMPy user's own master loop would."""
    from fmpy.fmi3 import FMU3Slave

    md = fmpy.read_model_description(str(path))
    q = [v for v in md.modelVariables if v.name == "q"][0]
    n_q = int(q.dimensions[0].start) if q.dimensions else 1
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path), unzipdir=str(path.with_suffix(".unzipped"))), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="p")
    fmu.instantiate()
    fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
    fmu.exitInitializationMode()
    rows = [fmu.getFloat64([q.valueReference], n_q)]
    steps = round(stop / 0.01)
    t0 = time.perf_counter()
    for i in range(steps):
        fmu.doStep(i * 10_000_000 / 1e9, 10_000_000 / 1e9)
        rows.append(fmu.getFloat64([q.valueReference], n_q))
    secs = time.perf_counter() - t0
    fmu.terminate()
    fmu.freeInstance()
    return secs, rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    n = 20_000 if args.quick else 500_000
    reps = 2 if args.quick else 5
    loads = [os.getloadavg()[0]]
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        exe = imp.build(tmp)
        fmu = tmp / "delay.fmu"
        subprocess.run([str(MIMIC), "export", "delay", "-o", str(fmu)], check=True, capture_output=True)
        del_n, del_4n = imp.delay_only(tmp, n), imp.delay_only(tmp, 4 * n)
        fmu_ns, unit_ns = [], []
        for _ in range(reps):
            fmu_ns.append(bare_exported(exe, fmu, 4 * n))
            a, b = imp.mimic_wall(del_n, tmp), imp.mimic_wall(del_4n, tmp)
            unit_ns.append((b - a) / (3 * n) * 1e9 / 2)
            loads.append(os.getloadavg()[0])
        f, u = statistics.median(fmu_ns), statistics.median(unit_ns)
        print(f"1. delay: exported FMU in a bare C loop {f:.0f} ns per step; built-in unit under mimic's master "
              f"{u:.0f} ns per unit-step; added by the FMI layer {f - u:.0f} ns "
              f"(runs: FMU {['%.0f' % x for x in fmu_ns]}, built-in {['%.0f' % x for x in unit_ns]})")

        # 2. the LTE planner
        ref = REPO / "scenarios" / "data" / "lte_reach.csv"
        planner = tmp / "lte_planner.fmu"
        subprocess.run([str(MIMIC), "export", "lte_planner", "-p", f'reference="{ref}"', "-p", "omega=1e6",
                        "-p", "window=10", "-o", str(planner)], check=True, capture_output=True)
        stop = 2.5 if args.quick else 25.0
        system = tmp / "planner.toml"
        system.write_text(f"""[system]
name = "planner"
stop = {stop}
step = "10ms"
[[units]]
name = "p"
kind = "lte_planner"
parameters = {{ reference = "{ref}", omega = 1e6, window = 10 }}
[[recorders]]
file = "p.csv"
variables = ["p.q"]
""")
        mimic_s, fmpy_s = [], []
        for _ in range(reps):
            t0 = time.perf_counter()
            r = subprocess.run([str(MIMIC), "run", str(system), "--out", str(tmp / "o"), "-q", "--json"], capture_output=True, text=True, check=True)
            mimic_s.append(json.loads(r.stdout)["wall_seconds"])
            secs, res = fmpy_loop(planner, stop)
            fmpy_s.append(secs)
            loads.append(os.getloadavg()[0])
        rows = list(csv.reader(open(tmp / "o" / "p.csv")))
        header = rows[0]
        mine = np.array([[float(x) for x in row[1:]] for row in rows[1:]])
        theirs = np.array(res)
        err = float(np.max(np.abs(mine - theirs))) if mine.shape == theirs.shape else float("nan")
        steps = round(stop / 0.01)
        m, fm = statistics.median(mimic_s), statistics.median(fmpy_s)
        print(f"2. lte_planner, {steps} steps: mimic {m / steps * 1e6:.1f} us per step (master run), FMPy "
              f"{fm / steps * 1e6:.1f} us per step (FMU3Slave loop: doStep + getFloat64, instantiation not timed); ratio {fm / m:.1f}x; "
              f"max |difference| of q {err:.1e} ({header[1:]})")
    print(f"load average during the run: {min(loads):.2f} .. {max(loads):.2f}")


if __name__ == "__main__":
    main()
