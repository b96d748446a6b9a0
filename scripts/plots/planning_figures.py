"""Plots of the Sec. 2.9.3 / 2.10.3 figures (Laplacian-RRT*, RRT*, lift-the-cup).

Data: `cargo run --release -p mimic-trajectory-figures --example planning_figures -- out/planning_figures`
Then: `.venv/bin/python scripts/plots/planning_figures.py [out/planning_figures]`
Writes PNGs to docs/img/planning/.
"""

from __future__ import annotations

import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as mpatches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "out" / "planning_figures"
IMG = ROOT / "docs" / "img" / "planning"


def rows(name: str) -> list[dict[str, str]]:
    with open(DATA / name, newline="") as f:
        return list(csv.DictReader(f))


def points(name: str) -> np.ndarray:
    return np.array([[float(v) for v in r.values()] for r in rows(name)])


def draw_obstacles(ax, name: str) -> None:
    for r in rows(name):
        cx, cy, a, b = float(r["cx"]), float(r["cy"]), float(r["a"]), float(r["b"])
        if r["kind"] == "sphere":
            ax.add_patch(mpatches.Circle((cx, cy), a, color="tab:red", alpha=0.6))
        else:
            ax.add_patch(mpatches.Rectangle((cx - a, cy - b), 2 * a, 2 * b, color="tab:red", alpha=0.6))


def draw_tree(ax, name: str, color="0.75") -> None:
    t = rows(name)
    xy = np.array([[float(r["x"]), float(r["y"])] for r in t])
    par = np.array([int(r["parent"]) for r in t])
    segs = [[xy[p], xy[i]] for i, p in enumerate(par) if p >= 0]
    from matplotlib.collections import LineCollection

    ax.add_collection(LineCollection(segs, colors=color, linewidths=0.3))


def fig2_14() -> None:
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    ref = points("reference_sinusoid.csv")
    for ax, name in zip(axes, ["unbiased", "biased"]):
        draw_tree(ax, f"fig2_14_{name}_tree.csv")
        draw_obstacles(ax, "obstacles_sinusoid.csv")
        path = points(f"fig2_14_{name}_path.csv")
        ax.plot(ref[:, 0], ref[:, 1], color="tab:orange", lw=2, label="reference")
        ax.plot(path[:, 0], path[:, 1], color="tab:blue", lw=2, label="optimal (best found)")
        ax.set_title(f"{name} Laplacian-RRT* (seed 0)")
        ax.set_aspect("equal")
        ax.set_xlim(-0.1, 1.1)
        ax.set_ylim(-0.4, 0.4)
    axes[0].legend(loc="lower left", fontsize=8)
    fig.tight_layout()
    fig.savefig(IMG / "fig2_14_trees.png", dpi=130)


def fig2_15() -> None:
    data = defaultdict(lambda: defaultdict(list))
    for r in rows("fig2_15_cost.csv"):
        data[r["version"]][int(r["seed"])].append((int(r["iteration"]), float(r["d_sum"])))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for ax, name in zip(axes, ["unbiased", "biased"]):
        grid = np.arange(1, 10_001 if name == "biased" else 5001, 50)
        curves = []
        for seed, pts in data[name].items():
            it, c = np.array(pts).T
            ax.semilogy(it, c, color="0.7", lw=0.6)
            curves.append(np.interp(grid, it, c, left=np.nan))
        curves = np.array(curves)
        mean = np.nanmean(curves, axis=0)
        lo, hi = np.nanpercentile(curves, 10, axis=0), np.nanpercentile(curves, 90, axis=0)
        ax.semilogy(grid, mean, color="tab:blue", lw=2, label="mean over found runs")
        ax.fill_between(grid, lo, hi, color="tab:blue", alpha=0.2, label="10-90 %")
        ax.set_title(f"{name}: d_sum vs iterations ({len(data[name])} seeds)")
        ax.set_xlabel("iteration")
        ax.set_ylabel("d_sum (2.37)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(IMG / "fig2_15_cost.png", dpi=130)


def fig2_17() -> None:
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8), sharey=True)
    ref = points("reference_straight.csv")
    for ax, name, title in zip(axes, ["rrt", "lap"], ["RRT*", "Laplacian-RRT* (biased)"]):
        draw_tree(ax, f"fig2_17_{name}_tree.csv")
        draw_obstacles(ax, "obstacles_straight.csv")
        path = points(f"fig2_17_{name}_path.csv")
        ax.plot(ref[:, 0], ref[:, 1], color="tab:orange", lw=2, label="reference")
        ax.plot(path[:, 0], path[:, 1], color="tab:blue", lw=2, label="result")
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlim(-0.1, 1.1)
        ax.set_ylim(-0.4, 0.4)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(IMG / "fig2_17_straight.png", dpi=130)


def fig2_18() -> None:
    agg = defaultdict(lambda: [[], []])
    for r in rows("fig2_18_rewiring.csv"):
        agg[r["algorithm"]][0].append(float(r["parent_share"]))
        agg[r["algorithm"]][1].append(float(r["rewire_share"]))
    names = [n for n in ["RRT*", "unbiased", "biased", "biased Near sets"] if n in agg]
    x = np.arange(len(names))
    fig, ax = plt.subplots(figsize=(6, 3.8))
    for k, (label, off) in enumerate([("Parent(-Id)", -0.2), ("Rewire(-Id)", 0.2)]):
        means = [100 * np.mean(agg[n][k]) for n in names]
        sds = [100 * np.std(agg[n][k]) for n in names]
        ax.bar(x + off, means, 0.4, yerr=sds, label=label)
    ax.set_xticks(x, [n.replace(" ", "\n") for n in names])
    ax.set_ylabel("operations per new node [%]")
    ax.set_title("Share of rewiring operations (10 seeds)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(IMG / "fig2_18_rewiring.png", dpi=130)


def fig2_27() -> None:
    ref = points("fig2_27_reference.csv")
    lap = points("fig2_27_lap.csv")
    pf = points("fig2_27_pf.csv")
    d = {r["method"]: float(r["d_sum"]) for r in rows("fig2_27_dsum.csv")}
    fig = plt.figure(figsize=(12, 4.2))
    ax = fig.add_subplot(1, 2, 1)
    for r in rows("obstacles_cup.csv"):
        cx, cz, a, c = float(r["cx"]), float(r["cz"]), float(r["a"]), float(r["c"])
        ax.add_patch(mpatches.Rectangle((cx - a, cz - c), 2 * a, 2 * c, color="tab:red", alpha=0.5))
    ax.plot(ref[:, 0], ref[:, 2], color="tab:orange", lw=2, label="reference (demo)")
    ax.plot(lap[:, 0], lap[:, 2], color="tab:blue", lw=2, label="Laplacian-RRT*")
    ax.plot(pf[:, 0], pf[:, 2], color="tab:green", lw=2, label="potential field")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_aspect("equal")
    ax.set_title("Lift the cup: hand paths (side view; table top and books in red)")
    ax.legend(fontsize=8)
    ax2 = fig.add_subplot(1, 2, 2)
    names = list(d)
    ax2.bar(names, [d[n] for n in names], color=["tab:blue", "tab:green"])
    ax2.set_yscale("log")
    ax2.set_ylabel("d_sum (2.37)")
    ax2.set_title(f"d_sum ratio {d['potential field'] / d['Laplacian-RRT*']:.1f}")
    fig.tight_layout()
    fig.savefig(IMG / "fig2_27_cup.png", dpi=130)

    # Fig. 2.28: velocity / acceleration magnitude (dt = 4 s / 79).
    dt = 4.0 / 79
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for path, label, col in [(ref, "reference", "tab:orange"), (lap, "Laplacian-RRT*", "tab:blue"), (pf, "potential field", "tab:green")]:
        v = np.linalg.norm(np.diff(path, axis=0), axis=1) / dt
        a = np.linalg.norm(np.diff(path, 2, axis=0), axis=1) / dt**2
        axes[0].plot(np.arange(len(v)) * dt, v, color=col, label=label)
        axes[1].plot(np.arange(len(a)) * dt, a, color=col, label=label)
    axes[0].set_ylabel("|v| [m/s]")
    axes[1].set_ylabel("|a| [m/s^2]")
    for ax in axes:
        ax.set_xlabel("t [s]")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(IMG / "fig2_28_cup_vel_acc.png", dpi=130)


def main() -> None:
    IMG.mkdir(parents=True, exist_ok=True)
    for f in [fig2_14, fig2_15, fig2_17, fig2_18, fig2_27]:  # Fig. 2.19: plan_scaling.py
        f()
        print("plotted", f.__name__)


if __name__ == "__main__":
    main()
