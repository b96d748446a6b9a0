"""Adapting one demonstration to new goals: movement_primitives' DMP against mimic.lte.

Demonstration: a 3D reaching motion with a lift and a wiggle, n = 201 samples, dt = 0.01 s.
For each of 20 new goals (seeded), the demonstration is adapted so that it starts where it
started and ends at the goal:
  DMP:          imitate once (50 weights per dimension), then per goal configure + open_loop
  LTE replan:   mimic.lte.Solver (graph Laplacian, Omega = 1e6, start and end pinned),
                factorized once, then per goal set_target + solve (thesis Sec. 2.4)
  LTE fresh:    mimic.lte.deform per goal (build + factor + solve)
  LTE ARAP:     mimic.lte.arap per goal (full ARAP, Sec. 2.5; rotation-aware)
Per method: median time per adaptation, mean E2 (ARAP energy of (2.18)-(2.19) family, computed
with mimic.lte.e2, uniform weights) of the result against the demonstration, and the mean
goal error.

Usage: python benches/peers/lte_vs_dmp.py
"""

import time

import numpy as np
from movement_primitives import __version__ as mp_version
from movement_primitives.dmp import DMP

from mimic import lte

N, DT = 201, 0.01


def demonstration():
    s = np.linspace(0.0, 1.0, N)
    x = 0.6 * (10 * s**3 - 15 * s**4 + 6 * s**5)  # minimum-jerk reach
    y = 0.25 * np.sin(np.pi * s) + 0.03 * np.sin(6 * np.pi * s)
    z = 0.3 * np.sin(np.pi * s) ** 2
    return np.column_stack([x, y, z])


def timed(f):
    t0 = time.perf_counter()
    out = f()
    return time.perf_counter() - t0, out


def main():
    demo = demonstration()
    t = np.arange(N) * DT
    rng = np.random.default_rng(4)
    goals = demo[-1] + rng.uniform(-0.3, 0.3, size=(20, 3))

    dmp = DMP(n_dims=3, execution_time=t[-1], dt=DT, n_weights_per_dim=50)
    dmp.imitate(t, demo)

    def run_dmp(g):
        dmp.configure(start_y=demo[0], goal_y=g)
        _, y = dmp.open_loop()
        return np.ascontiguousarray(y[:N])

    solver = lte.Solver(demo, {0: demo[0], N - 1: demo[-1]}, omega=1e6, dt=DT)

    def run_replan(g):
        solver.set_target(N - 1, g)
        return solver.solve()

    methods = {
        "DMP (configure + open_loop)": run_dmp,
        "LTE replan (set_target + solve)": run_replan,
        "LTE fresh (deform)": lambda g: lte.deform(demo, {0: demo[0], N - 1: g}, omega=1e6, dt=DT),
        "LTE ARAP (arap)": lambda g: lte.arap(demo, {0: demo[0], N - 1: g}, max_iterations=200, tolerance=1e-10, dt=DT),
    }
    print(f"movement_primitives {mp_version}; n = {N}, dt = {DT}, {len(goals)} goals")
    print(f"{'method':<34} | {'time / adaptation':>17} | {'mean E2':>10} | {'mean |end - goal|':>17}")
    for name, f in methods.items():
        f(goals[0])  # warm-up
        times, e2s, errs = [], [], []
        for g in goals:
            dt_, y = timed(lambda: f(g))
            assert y.shape == demo.shape
            times.append(dt_)
            e2s.append(lte.e2(demo, y))
            errs.append(np.linalg.norm(y[-1] - g))
        print(f"{name:<34} | {np.median(times) * 1e3:14.3f} ms | {np.mean(e2s):10.3e} | {np.mean(errs):17.2e}")
    same = run_dmp(demo[-1])
    print(f"DMP with the demonstration's own goal: E2 = {lte.e2(demo, same):.3e}, "
          f"max |y - demo| = {np.abs(same - demo).max():.2e} (function-approximation error)")


if __name__ == "__main__":
    main()
