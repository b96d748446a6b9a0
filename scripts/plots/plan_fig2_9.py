"""Fig. 2.9 with its own parameters: LTE force field vs Elastic Strips, straight and sinusoidal
reference past a disc.

Data: `cargo run --release -p mimic-trajectory-figures --example fig2_9 -- out/fig2_9`
Then: `.venv/bin/python scripts/plots/plan_fig2_9.py [out/fig2_9]`
Writes docs/img/planning/fig2_9.png.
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
DATA = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "fig2_9"
IMG = ROOT / "docs" / "img" / "planning"
# the scene of experiments/trajectory_figures/examples/fig2_9.rs: disc radius 1.5 at (22.5, amplitude - 0.3)
DISC = {"straight": (22.5, -0.3, 1.5), "sinusoid": (22.5, 1.7, 1.5)}


def points(name: str) -> np.ndarray:
    with open(DATA / name, newline="") as f:
        return np.array([[float(r["x"]), float(r["y"])] for r in csv.DictReader(f)])


def main() -> None:
    IMG.mkdir(parents=True, exist_ok=True)
    with open(DATA / "fig2_9_summary.csv", newline="") as f:
        summary = {(r["shape"], r["method"]): r for r in csv.DictReader(f)}
    fig, axes = plt.subplots(2, 1, figsize=(9, 6.5))
    for ax, shape in zip(axes, ["straight", "sinusoid"]):
        ref = points(f"fig2_9_{shape}_reference.csv")
        ax.plot(ref[:, 0], ref[:, 1], color="tab:orange", lw=2, label="reference")
        for method, file, colour in [("LTE", "lte", "tab:blue"), ("Elastic Strips", "es", "tab:green")]:
            p = points(f"fig2_9_{shape}_{file}.csv")
            s = summary[(shape, method)]
            ax.plot(p[:, 0], p[:, 1], color=colour, lw=1.5,
                    label=f"{method}: E1 {float(s['E1']):.2e}, E2 {float(s['E2']):.2e}, "
                          f"clearance {float(s['clearance']):.2f}")
        cx, cy, r = DISC[shape]
        ax.add_patch(plt.Circle((cx, cy), r, color="tab:red", alpha=0.5))
        ax.set_aspect("equal")
        ax.set_title(f"{shape} reference", fontsize=10)
        ax.legend(fontsize=7, loc="lower left")
        ax.grid(alpha=0.3)
    fig.suptitle("Fig. 2.9 parameters: LTE (alpha 0.05, beta 0.05, gamma 2, phi 0.002, omega 1e6) "
                 "vs Elastic Strips (k_c 0.05, k_r 0.02, d_0 3)", fontsize=9)
    fig.tight_layout()
    fig.savefig(IMG / "fig2_9.png", dpi=130)
    print("wrote", IMG / "fig2_9.png")


if __name__ == "__main__":
    main()
