"""mimic.lte (through the Python bindings) against scipy.sparse on the same batch LTE problem.

Problem (the one of engine/lte/bench/scipy_peer.py and the Rust batch benchmark): 3D helix,
uniform graph Laplacian, four positional constraints, Omega = 1e6 (thesis (2.4)).
Per n, median wall time of:
  scipy  weighted: spsolve on the normal equations (A^T A) x = A^T b   (build + solve)
  scipy  exact:    spsolve on the eliminated normal equations            (build + solve)
  mimic  weighted: mimic.lte.deform(omega=1e6)  (one-shot streamed square-root-free Givens QR,
                   LteProblem::solve_weighted: build + factor + solve, numpy in and out)
  mimic  exact:    mimic.lte.deform(omega=None) (eliminated, build + factor + solve)
  mimic  replan:   Solver.set_target + Solver.solve on a kept factorization
the ratios scipy / mimic, and the max error of scipy's two solutions and of mimic's weighted
one against mimic's exact (eliminated, banded QR) solution.

The machine's load average (os.getloadavg) is printed before and after: the ratios are
measured in the same run, so they hold under load; absolute times do not.

Usage: python benches/peers/lte_vs_scipy.py [n ...]   (default 1000 10000 100000)
"""

import os
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "engine" / "lte" / "bench"))
import scipy  # noqa: E402
import scipy_peer as sp_peer  # noqa: E402

import mimic  # noqa: E402
from mimic import lte  # noqa: E402


def median_time(f, repeats):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


CPU = {}


def median_times(fs, repeats):
    """Median wall time of each function, the calls interleaved round by round so that load
    changes on a shared machine hit all of them alike; returns [(median, last result)].
    The median CPU time of this process per call (time.process_time: user + system, so page
    faults count, waiting for a core does not) goes to CPU[f]."""
    times, cpus, outs = [[] for _ in fs], [[] for _ in fs], [None] * len(fs)
    for _ in range(repeats):
        for k, f in enumerate(fs):
            c0, t0 = time.process_time(), time.perf_counter()
            outs[k] = f()
            times[k].append(time.perf_counter() - t0)
            cpus[k].append(time.process_time() - c0)
    for f, c in zip(fs, cpus):
        CPU[f] = float(np.median(c))
    return [(float(np.median(t)), o) for t, o in zip(times, outs)]


def main():
    sizes = [int(a) for a in sys.argv[1:]] or [1000, 10000, 100000]
    print(f"numpy {np.__version__}, scipy {scipy.__version__}, mimic {mimic.__version__}, "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"{'n':>7} | {'scipy weighted':>14} | {'scipy exact':>11} | {'mimic weighted':>14} | {'mimic exact':>11} | "
          f"{'mimic replan':>12} | {'ratio w':>7} | {'ratio exact':>11} | {'err scipy w':>11} | {'err scipy e':>11} | {'err mimic w':>11}")
    cpu_lines = []
    for n in sizes:
        p = sp_peer.helix(n)
        cons = {i: t for i, t in sp_peer.pins(n)}
        reps = 15 if n <= 10000 else 9
        fs = [lambda: sp_peer.weighted_normal(p, 1e6), lambda: sp_peer.eliminated(p),
              lambda: lte.deform(p, cons, omega=1e6), lambda: lte.deform(p, cons, omega=None)]
        (t_sw, x_sw), (t_se, x_se), (t_mw, x_mw), (t_me, x_me) = median_times(fs, reps)
        cpu_ratio_w, cpu_ratio_e = CPU[fs[0]] / CPU[fs[2]], CPU[fs[1]] / CPU[fs[3]]
        cpu_lines.append(f"{n:>7} | cpu scipy weighted {CPU[fs[0]] * 1e3:9.3f} ms | cpu mimic weighted "
                         f"{CPU[fs[2]] * 1e3:8.3f} ms | cpu ratio w {cpu_ratio_w:6.1f} | cpu scipy exact "
                         f"{CPU[fs[1]] * 1e3:9.3f} ms | cpu mimic exact {CPU[fs[3]] * 1e3:8.3f} ms | "
                         f"cpu ratio exact {cpu_ratio_e:6.1f}")
        solver = lte.Solver(p, cons, omega=1e6)
        goals = [np.array(cons[n - 1]) + [0.0, 0.0, 0.1 * k] for k in range(reps)]
        it = iter(goals)
        t_mr, _ = median_time(lambda: (solver.set_target(n - 1, next(it)), solver.solve()), reps)
        print(f"{n:>7} | {t_sw * 1e3:11.3f} ms | {t_se * 1e3:8.3f} ms | {t_mw * 1e3:11.3f} ms | {t_me * 1e3:8.3f} ms | "
              f"{t_mr * 1e3:9.3f} ms | {t_sw / t_mw:7.1f} | {t_se / t_me:11.1f} | "
              f"{np.abs(x_sw - x_me).max():11.2e} | {np.abs(x_se - x_me).max():11.2e} | {np.abs(x_mw - x_me).max():11.2e}")
    print("\n".join(cpu_lines))
    print(f"load average at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
