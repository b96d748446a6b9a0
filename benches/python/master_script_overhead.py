"""What stepping from a Python master script costs (docs/benchmarks.md, "Python master
scripts"), each mode interleaved with the others and repeated in one run:

- ``run()``: the whole run in Rust (the baseline);
- ``sim.step()`` in a Python loop;
- ``sim.run()`` with one ``on_step`` hook that takes no variables;
- ``sim.run()`` with a hook that reads one variable.

The system is the split mass-spring-damper of scenarios/msd_split.toml with one RK4
substep per unit and no recorder, so the units cost little and the master's and Python's
share shows. The per-step figure is (wall time of the mode - wall time of ``run()``) / steps.
Every mode must end in the same state, bit for bit (printed as max |difference|).
Target: under 2 us added per step.

    .venv/bin/python benches/python/master_script_overhead.py [--quick]
"""

import argparse
import os
import statistics
import time

import mimic


def system(steps: int) -> mimic.System:
    s = mimic.System("msd_bench", stop=steps / 1000, step="1ms", algorithm="gauss-seidel")
    s.add_unit("mass", "msd_mass", m=1.0, k=10.0, c=0.1, x0=1.0, substeps=1)
    s.add_unit("coupled", "msd_coupled", m=1.5, k=20.0, c=0.2, kc=100.0, cc=1.0, substeps=1)
    s.connect("mass.x", "coupled.x_in").connect("mass.v", "coupled.v_in").connect("coupled.F", "mass.F")
    return s


def timed(sim, mode: str) -> tuple[float, float]:
    """Seconds for the stepping of one mode (start and close excluded), and the final x."""
    if mode == "run()":
        t0 = time.perf_counter()
        sim.run_until(sim.stop_time)
    elif mode == "sim.step() loop":
        step = sim.step
        n = round((sim.stop_time - sim.time) * 1000)
        t0 = time.perf_counter()
        for _ in range(n):
            step()
    elif mode == "hook, no variables":
        sim.on_step(lambda t, v: None)
        t0 = time.perf_counter()
        sim.run_until(sim.stop_time)
    elif mode == "hook, one variable":
        sim.on_step(lambda t, v: None, variables=["coupled.F"])
        t0 = time.perf_counter()
        sim.run_until(sim.stop_time)
    else:
        raise ValueError(mode)
    return time.perf_counter() - t0, sim.get("coupled.x")


MODES = ["run()", "sim.step() loop", "hook, no variables", "hook, one variable"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a short run for CI: runs every mode, checks agreement")
    args = ap.parse_args()
    steps, reps = (2_000, 2) if args.quick else (100_000, 7)
    sys_ = system(steps)
    sys_.validate()
    times = {m: [] for m in MODES}
    finals = {m: None for m in MODES}
    for _ in range(reps):
        for m in MODES:
            with sys_.start() as sim:
                dt, x = timed(sim, m)
            times[m].append(dt)
            finals[m] = x
    base = statistics.median(times["run()"])
    print(f"Python master-script overhead, {steps} steps x {reps} interleaved repetitions (median; load {os.getloadavg()[0]:.2f})")
    print(f"  {'mode':<22} {'us/step':>9} {'added us/step':>14}")
    for m in MODES:
        med = statistics.median(times[m])
        print(f"  {m:<22} {1e6 * med / steps:9.3f} {1e6 * (med - base) / steps:14.3f}")
    worst = max(abs(finals[m] - finals["run()"]) for m in MODES)
    print(f"  every mode ends at coupled.x = {finals['run()']!r}; max |difference| {worst}")
    if worst != 0.0:
        raise SystemExit("the modes disagree")


if __name__ == "__main__":
    main()
