"""The PL vector field of thesis Sec. 3.7 (Fig. 3.9) on a planar trajectory: superposed field,
parallel and orthogonal parts, the convergence region (3.30) of Theorem 4, and integral curves.
The data comes from the Rust test `engine/control/tests/pl_figure.rs` (which also asserts that
the curves started inside the region reach the end point).

    .venv/bin/python scripts/plots/control_pl_field.py     # -> docs/img/control/pl_field.png
"""
from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "MIMIC_PL_FIGURE_DIR": tmp}
        env.setdefault("CARGO_TARGET_DIR", str(REPO / "target"))
        subprocess.run(["cargo", "test", "--release", "-p", "mimic-control", "--test", "pl_figure"], cwd=REPO, env=env, check=True)
        grid = np.loadtxt(Path(tmp) / "pl_grid.csv", delimiter=",", skiprows=1)
        curves = np.loadtxt(Path(tmp) / "pl_curves.csv", delimiter=",", skiprows=1)
        pts = np.loadtxt(Path(tmp) / "pl_points.csv", delimiter=",", skiprows=1)
    n = int(round(np.sqrt(len(grid))))
    x, y = grid[:, 0].reshape(n, n), grid[:, 1].reshape(n, n)
    fig, axs = plt.subplots(1, 3, figsize=(15, 5))
    panels = ((2, "superposed field, region (3.30) shaded, integral curves"), (4, "parallel systems (3.26)"),
              (6, "orthogonal systems (3.27)"))
    for ax, (c, title) in zip(axs, panels):
        u, v = grid[:, c].reshape(n, n), grid[:, c + 1].reshape(n, n)
        ax.streamplot(x.T, y.T, u.T, v.T, density=1.2, color="0.55", linewidth=0.7, arrowsize=0.8)
        ax.plot(pts[:, 0], pts[:, 1], "k-o", ms=4, lw=2)
        ax.set_title(title, fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlim(x.min(), x.max())
        ax.set_ylim(y.min(), y.max())
    inside = grid[:, 8].reshape(n, n)
    axs[0].contourf(x, y, inside, levels=[0.5, 1.5], colors=["tab:green"], alpha=0.15)
    for k in np.unique(curves[:, 0]):
        c = curves[curves[:, 0] == k]
        axs[0].plot(c[:, 1], c[:, 2], color="tab:blue", lw=1.5)
        axs[0].plot(c[0, 1], c[0, 2], "o", color="tab:blue", ms=4)
    fig.tight_layout()
    out = REPO / "docs" / "img" / "control" / "pl_field.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
