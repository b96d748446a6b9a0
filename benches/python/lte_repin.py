"""Replanning with a new constraint set from Python: `lte.Solver.repin` + `solve` against a
new `Solver` each time (n = 1e5 helix, graph Laplacian, 3 pins of which one moves).

    .venv/bin/python benches/python/lte_repin.py [n] [repeats]

Prints the median wall time of both routes for the weighted form (omega = 1e6) and the exact
limit (omega = None), interleaved, and the largest difference of their plans (0: the same
factorization). The first new `Solver` of each form is timed apart: it pays for fresh pages,
which the allocator then keeps and hands to the later ones.
"""

import sys
import time

import numpy as np

from mimic import lte


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 21
    s = np.arange(n) / (n - 1) * 4 * np.pi
    ref = np.column_stack([np.cos(s), np.sin(s), 0.2 * s])
    for omega in (1e6, None):
        t0 = time.perf_counter()
        solver = lte.Solver(ref, {0: ref[0], n - 1: ref[-1]}, omega=omega)
        solver.solve()
        first = time.perf_counter() - t0
        repin, fresh, diff = [], [], 0.0
        for k in range(repeats):
            i = n // 100 + k * (n // 1000)
            pins = {0: ref[0], i: ref[i] + 0.1, n - 1: ref[-1]}
            t0 = time.perf_counter()
            solver.repin(pins)
            out = solver.solve()
            repin.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            new = lte.Solver(ref, pins, omega=omega).solve()
            fresh.append(time.perf_counter() - t0)
            diff = max(diff, float(np.abs(out - new).max()))
        name = "weighted" if omega else "exact limit"
        print(
            f"{name:12s} n={n}: repin+solve {1e3 * np.median(repin):7.2f} ms, "
            f"new Solver+solve {1e3 * np.median(fresh):7.2f} ms (the first one {1e3 * first:.1f} ms), "
            f"max plan difference {diff:.1e}"
        )


if __name__ == "__main__":
    main()
