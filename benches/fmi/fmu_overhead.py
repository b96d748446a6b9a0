"""FMU import benchmarks (docs/benchmarks.md, "FMU import"), each pair interleaved and
repeated in one run:

1. The overhead mimic adds per FMU step: Gain3 (tests/fmus) stepped by a bare C loop
   (bare_loop.c: set input, fmi3DoStep, get output) against the same FMU as a mimic unit
   with its input fed back from its output (`mimic run`, one connection, no recorder).
   mimic's per-step time is the difference of two runs (N and 4N steps) divided by 3N, so
   process start and loading cancel. Target: under 1 us added per FMU step.
2. The coupled system of tests/py/test_fmi_coupled.py (Van der Pol -> gain, Gauss-Seidel,
   h = 10 ms, 100 s) under mimic against the same call sequence on FMPy's low-level API, with the
   largest difference of their results beside the ratio.

    .venv/bin/python benches/fmi/fmu_overhead.py [--quick]
"""

import argparse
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


def build(tmp):
    subprocess.run([sys.executable, str(REPO / "tests/fmus/build.py"), str(tmp)], check=True, capture_output=True)
    exe = tmp / "bare_loop"
    subprocess.run(["gcc", "-O2", "-o", str(exe), str(Path(__file__).with_name("bare_loop.c")), "-ldl"], check=True)
    return exe


def bare(exe, fmu, steps):
    md = fmpy.read_model_description(str(fmu))
    d = Path(fmpy.extract(str(fmu), unzipdir=str(fmu.with_suffix(".unzipped"))))
    lib = d / "binaries" / "x86_64-linux" / "Gain3.so"
    out = subprocess.run([str(exe), str(lib), md.guid, str(d / "resources") + "/", str(steps), "0.001"], capture_output=True, text=True, check=True)
    return float(out.stdout.split()[0])


def mimic_system(tmp, fmu, steps):
    p = tmp / f"gain_{steps}.toml"
    p.write_text(f"""[system]
name = "gain_loop"
stop = {steps / 1000}
step = "1ms"
algorithm = "gauss-seidel"

[[units]]
name = "g"
kind = "fmu"
fmu = "{fmu}"
parameters = {{ k = 0.5, c = 1.0 }}

[[units]]
name = "d"
kind = "delay"

[[connections]]
from = "g.y"
to = "d.u"
[[connections]]
from = "d.y"
to = "g.u"
""")
    return p


def mimic_wall(system, tmp):
    r = subprocess.run([str(MIMIC), "run", str(system), "--out", str(tmp / "o"), "-q", "--json"], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["wall_seconds"]


def delay_only(tmp, steps):
    p = tmp / f"delay_{steps}.toml"
    p.write_text(f"""[system]
name = "delay_loop"
stop = {steps / 1000}
step = "1ms"
algorithm = "gauss-seidel"

[[units]]
name = "a"
kind = "delay"
[[units]]
name = "d"
kind = "delay"
[[connections]]
from = "a.y"
to = "d.u"
[[connections]]
from = "d.y"
to = "a.u"
""")
    return p


def load():
    return os.getloadavg()[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    n = 20_000 if args.quick else 200_000
    reps = 2 if args.quick else 5
    with tempfile.TemporaryDirectory() as t:
        tmp = Path(t)
        exe = build(tmp)
        fmu = tmp / "Gain3.fmu"
        sys_n, sys_4n = mimic_system(tmp, fmu, n), mimic_system(tmp, fmu, 4 * n)
        del_n, del_4n = delay_only(tmp, n), delay_only(tmp, 4 * n)
        bare_ns, mimic_ns, master_ns = [], [], []
        loads = [load()]
        for _ in range(reps):
            bare_ns.append(bare(exe, fmu, 4 * n))
            a, b = mimic_wall(sys_n, tmp), mimic_wall(sys_4n, tmp)
            c, d = mimic_wall(del_n, tmp), mimic_wall(del_4n, tmp)
            mimic_ns.append((b - a) / (3 * n) * 1e9)
            master_ns.append((d - c) / (3 * n) * 1e9)
            loads.append(load())
        bare_m, mimic_m, master_m = statistics.median(bare_ns), statistics.median(mimic_ns), statistics.median(master_ns)
        # the FMU unit's step against the same system with a built-in unit in its place:
        # what the FMU path costs beyond the FMU's own work and the master's own work
        added = mimic_m - bare_m - (master_m / 2)
        print(f"1. Gain3 per step: bare C loop {bare_m:.0f} ns; mimic system step {mimic_m:.0f} ns "
              f"(of which master + delay unit {master_m / 2:.0f} ns); added by the FMU unit path {added:.0f} ns "
              f"(runs: bare {['%.0f' % x for x in bare_ns]}, mimic {['%.0f' % x for x in mimic_ns]}, delay pair {['%.0f' % x for x in master_ns]})")

        # 2. the coupled pair, mimic vs FMPy low-level
        sys.path.insert(0, str(REPO / "tests" / "py"))
        import test_fmi_coupled as pair

        pair.STOP = 2.0 if args.quick else 100.0
        stop = pair.STOP
        sysfile = tmp / "pair.toml"
        sysfile.write_text(pair.system(tmp, "gauss-seidel"))
        mimic_s, fmpy_s = [], []
        for _ in range(reps):
            t0 = time.perf_counter()
            subprocess.run([str(MIMIC), "run", str(sysfile), "--out", str(tmp / "p"), "-q"], check=True, capture_output=True)
            mimic_s.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            ref = pair.independent_master(tmp, True)
            fmpy_s.append(time.perf_counter() - t0)
            loads.append(load())
        rows = np.loadtxt(tmp / "p" / "pair.csv", delimiter=",", skiprows=1)
        err = float(np.max(np.abs(rows - ref)))
        ms, fs = statistics.median(mimic_s), statistics.median(fmpy_s)
        steps = round(stop / 0.01)
        print(f"2. coupled pair, {steps} steps x 2 FMUs, Gauss-Seidel: mimic {ms * 1e3:.1f} ms (whole process, "
              f"with recorder), FMPy low-level loop {fs * 1e3:.1f} ms; ratio {fs / ms:.1f}x; max |difference| {err:.1e}")
        print(f"load average during the run: {min(loads):.2f} .. {max(loads):.2f}")


if __name__ == "__main__":
    main()
