"""The hull figure of docs/scenarios/volleyball.md (cf. thesis Fig. 2.21 right): one hitting
motion far to the right, its 16-point Minkowski hull boxes per 50 ms piece before and after
the convex-hull avoidance, and the workspace boundary. Runs the Rust example
`volleyball_hulls` and writes docs/img/volleyball/hulls.png:

    .venv/bin/python scripts/plots/volleyball_hulls.py
"""
from __future__ import annotations

import csv
import io
import os
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    env = dict(os.environ)
    out = subprocess.run(["cargo", "run", "--release", "-q", "-p", "mimic-volleyball", "--example", "volleyball_hulls"],
                         cwd=REPO, env=env, check=True, capture_output=True, text=True)
    rows = list(csv.reader(io.StringIO(out.stdout)))[1:]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for ax, name, title in ((axes[0], "before", "without avoidance"), (axes[1], "after", "after hull avoidance")):
        for r in rows:
            if r[0] == f"hull_{name}":
                a, b, c, d = map(float, r[2:])
                ax.add_patch(Rectangle((a, c), b - a, d - c, fill=False, ec="tab:red", lw=0.8))
        xs = [float(r[3]) for r in rows if r[0] == f"path_{name}"]
        ys = [float(r[4]) for r in rows if r[0] == f"path_{name}"]
        ax.plot(xs, ys, "b-", lw=1.5, label="plate site path")
        ax.plot([-0.33, 0.33, 0.33, -0.33, -0.33], [0.0, 0.0, 0.68, 0.68, 0.0], "g-", lw=2, label="workspace boundary")
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlim(-0.1, 0.42)
        ax.set_ylim(0.15, 0.62)
        ax.set_xlabel("x [m]")
    axes[0].set_ylabel("y [m]")
    axes[0].plot([], [], color="tab:red", lw=0.8, label="hull per 50 ms piece (16 points)")
    axes[0].legend(fontsize=7, loc="lower left")
    axes[1].text(0.0, 0.17, out.stderr.strip().splitlines()[-1], fontsize=7)
    dest = REPO / "docs" / "img" / "volleyball" / "hulls.png"
    fig.savefig(dest, dpi=110, bbox_inches="tight")
    print(f"wrote {dest.relative_to(REPO)}")


if __name__ == "__main__":
    main()
