"""Plots the COM-support inequality and the imitation task of mimic-control on hrp4 into
docs/img/control/ (com_support.png, imitation.png).

Runs the `ik_tasks` example (Rust) to produce the CSVs, then draws:

    .venv/bin/python scripts/plots/control_tasks.py            # build + run + plot
    .venv/bin/python scripts/plots/control_tasks.py --data DIR # plot existing CSVs
"""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "docs" / "img" / "control"
MARGIN = 0.03


def read(path: Path) -> dict[str, np.ndarray]:
    with path.open() as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def com_support(data: Path) -> None:
    free = read(data / "balance_free.csv")
    sup = read(data / "balance_support.csv")
    poly = read(data / "balance_polygon.csv")
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.6))
    px = np.append(poly["x"], poly["x"][0])
    py = np.append(poly["y"], poly["y"][0])
    ax.fill(px, py, color="0.85", label="support polygon (hull of the sole corners)")
    ax.plot(px, py, "k", lw=1)
    ax.plot(free["com_x"], free["com_y"], "r", lw=1.5, label="COM projection, no balance task")
    ax.plot(sup["com_x"], sup["com_y"], "b", lw=2, label="COM projection, com_support")
    ax.plot(free["com_x"][-1], free["com_y"][-1], "rx", ms=8)
    ax.plot(sup["com_x"][-1], sup["com_y"][-1], "bx", ms=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("hands pulled to x = 0.9 m, feet held")
    ax.legend(fontsize=7, loc="lower left")
    steps = free["step"]
    bx.plot(steps, free["margin"], "r", label="no balance task")
    bx.plot(steps, sup["margin"], "b", label="com_support (margin 0.03 m, band 0.02 m)")
    bx.axhline(MARGIN, color="b", ls="--", lw=0.8, label="margin")
    bx.axhline(MARGIN + 0.02, color="b", ls=":", lw=0.8, label="margin + band (rows active below)")
    bx.axhline(0.0, color="k", lw=0.8)
    bx.set_xlabel("IK step")
    bx.set_ylabel("smallest edge distance of the COM projection [m]")
    bx.set_ylim(min(free["margin"].min(), -0.05) * 1.05, 0.13)
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(OUT / "com_support.png", dpi=110)
    plt.close(fig)


def imitation(data: Path) -> None:
    d = read(data / "imitation.csv")
    names = [k[5:] for k in d if k.startswith("demo_")]
    fig, axes = plt.subplots(1, len(names), figsize=(15, 3.4), sharex=True)
    t = d["step"] * 0.01
    for ax, n in zip(axes, names):
        ax.plot(t, d[f"q_{n}"], "b", lw=2.5, label="imitation level 4")
        ax.plot(t, d[f"demo_{n}"], "y--", lw=1.2, label="demonstration (on top)")
        ax.plot(t, d[f"free_{n}"], "r", lw=1, label="without the task")
        ax.set_title(n, fontsize=9)
        ax.set_xlabel("t [s] (100 steps/s)")
    axes[0].set_ylabel("joint [rad]")
    axes[0].legend(fontsize=7)
    fig.suptitle("hrp4: feet / COM x-y / left hand above, imitation of 5 joints at the lowest level", fontsize=10)
    fig.tight_layout()
    fig.savefig(OUT / "imitation.png", dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, help="directory with the CSVs (skip running the example)")
    args = ap.parse_args()
    data = args.data
    if data is None:
        data = REPO / "target" / "ik_tasks"
        env = {**os.environ}
        env.setdefault("CARGO_TARGET_DIR", str(REPO / "target"))
        subprocess.run(["cargo", "run", "--release", "-q", "-p", "mimic-control", "--example", "ik_tasks", "--", str(data)], cwd=REPO, check=True, env=env)
    OUT.mkdir(parents=True, exist_ok=True)
    com_support(data)
    imitation(data)
    for p in ("com_support.png", "imitation.png"):
        print("wrote", (OUT / p).relative_to(REPO))


if __name__ == "__main__":
    main()
