"""Peer for the Rust batch LTE benchmark: the same problem (3D helix, uniform graph Laplacian,
four positional constraints, omega = 1e6) solved with scipy.sparse.linalg.spsolve on the
weighted normal equations (A^T A) x = A^T b, plus the exact elimination for accuracy.

Usage: python engine/lte/bench/scipy_peer.py [n ...]
Prints one line per n: build+solve time (median of repeats) and max error of the normal-equation
solution against the eliminated (Omega -> infinity) solution.
"""
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def helix(n):
    s = np.linspace(0.0, 4.0 * np.pi, n)
    return np.column_stack([np.cos(s), np.sin(s), 0.2 * s])


def laplacian(n):
    main = np.ones(n)
    off = np.full(n - 1, -0.5)
    lo, up = off.copy(), off.copy()
    up[0] = -1.0  # row 0: p0 - p1
    lo[-1] = -1.0  # row n-1: p_{n-1} - p_{n-2}
    return sp.diags([lo, main, up], [-1, 0, 1], format="csr")


def pins(n):
    return [(0, [1.0, 0.0, 0.0]), (n // 3, [0.0, 1.8, 1.2]), (2 * n // 3, [-1.5, 0.5, 2.0]), (n - 1, [1.0, -1.0, 3.5])]


def weighted_normal(p, omega):
    n = p.shape[0]
    lap = laplacian(n)
    delta = lap @ p
    idx = [i for i, _ in pins(n)]
    c = np.array([t for _, t in pins(n)])
    pbar = sp.csr_matrix((np.full(len(idx), omega), (range(len(idx)), idx)), shape=(len(idx), n))
    a = sp.vstack([lap, pbar]).tocsc()
    b = np.vstack([delta, omega * c])
    return spla.spsolve((a.T @ a).tocsc(), a.T @ b)


def eliminated(p):
    n = p.shape[0]
    lap = laplacian(n).tocsc()
    delta = lap @ p
    idx = [i for i, _ in pins(n)]
    c = np.array([t for _, t in pins(n)])
    free = np.setdiff1d(np.arange(n), idx)
    lf, ll = lap[:, free], lap[:, idx]
    rhs = delta - ll @ c
    xf = spla.spsolve((lf.T @ lf).tocsc(), lf.T @ rhs)
    x = np.empty_like(p)
    x[free] = xf
    x[idx] = c
    return x


def main():
    sizes = [int(a) for a in sys.argv[1:]] or [100, 1000, 10000, 100000]
    for n in sizes:
        p = helix(n)
        times = []
        for _ in range(7 if n <= 10000 else 3):
            t0 = time.perf_counter()
            x = weighted_normal(p, 1e6)
            times.append(time.perf_counter() - t0)
        err = np.abs(x - eliminated(p)).max()
        print(f"n={n:>6}  scipy spsolve weighted normal equations: {np.median(times) * 1e3:9.3f} ms   max |x - x_eliminated| = {err:.3e}")


if __name__ == "__main__":
    main()
