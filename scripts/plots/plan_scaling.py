"""Fig. 2.19: time per 1000 biased Laplacian-RRT* iterations as the tree grows to 1e5 nodes.

Data (2D scene of Fig. 2.14, sigma_r = 3, seed 0; each 1000-iteration bucket keeps the fastest
of the repeated runs):
    cargo run --release -p mimic-trajectory-figures --example plan_scaling -- 40000 5 > out/plan_scaling/nearest.csv
    cargo run --release -p mimic-trajectory-figures --example plan_scaling -- 40000 3 reduced > out/plan_scaling/reduced.csv
Then: `.venv/bin/python scripts/plots/plan_scaling.py [out/plan_scaling]`
Writes docs/img/planning/fig2_19_scaling.png and prints the fitted curves.

The thread CPU time comes from /proc/thread-self/schedstat, which this VM updates in 4 ms
ticks, so it is plotted over windows of 5 buckets (5000 iterations, about 0.1 s).
"""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "plan_scaling"
IMG = ROOT / "docs" / "img" / "planning"
WINDOW = 5


def load(name: str) -> dict[str, np.ndarray]:
    with open(DATA / name, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def windows(nodes: np.ndarray, per: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    k = len(per) // WINDOW
    n = nodes[: k * WINDOW].reshape(k, WINDOW).mean(axis=1)
    t = per[: k * WINDOW].reshape(k, WINDOW).mean(axis=1)
    return n, t


def main() -> None:
    IMG.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for name, label, colour in [
        ("nearest.csv", "reduced rewiring, one node of least offset (default)", "tab:blue"),
        ("reduced.csv", "k-nearest Near sets, k = ceil(2e ln N)", "tab:red"),
    ]:
        if not (DATA / name).exists():
            continue
        d = load(name)
        nodes, wall = d["nodes"], d["ms_per_1000"]
        ax.plot(nodes, wall, ".", color=colour, alpha=0.35, ms=4)
        wn, wc = windows(nodes, d["cpu_ms_per_1000"])
        ax.plot(wn, wc, "o-", color=colour, ms=4, label=f"{label}: CPU")
        # least squares t = a + b ln N on the CPU windows
        b, a = np.polyfit(np.log(wn), wc, 1)
        fit = a + b * np.log(wn)
        ax.plot(wn, fit, "--", color=colour, lw=1)
        print(
            f"{name}: CPU ms per 1000 iterations {wc[0]:.1f} at {wn[0]:.0f} nodes -> "
            f"{wc[-1]:.1f} at {wn[-1]:.0f} nodes (x{wc[-1] / wc[0]:.2f} for x{wn[-1] / wn[0]:.1f} "
            f"nodes); fit {a:.1f} + {b:.2f} ln N, max residual {np.max(np.abs(wc - fit)):.1f} ms; "
            f"wall (fastest bucket) {wall[0]:.1f} -> {wall[-1]:.1f} ms"
        )
    ax.set_xlabel("tree nodes")
    ax.set_ylabel("time per 1000 iterations [ms]")
    ax.set_title(
        "Fig. 2.19: biased Laplacian-RRT*, 2D scene of Fig. 2.14 (sigma_r = 3)\n"
        "lines: thread CPU, mean of 5 buckets; dots: wall, fastest run per bucket; "
        "dashed: a + b ln N",
        fontsize=9,
    )
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(IMG / "fig2_19_scaling.png", dpi=130)
    print("wrote", IMG / "fig2_19_scaling.png")


if __name__ == "__main__":
    main()
