"""Plots the CSV files written by `examples/figures.rs` into PNGs (thesis Figs. 2.1, 2.2, 2.6, 2.7).

Usage: python experiments/trajectory_figures/examples/plot_figures.py CSV_DIR OUT_DIR
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    series = defaultdict(list)
    with open(path) as f:
        r = csv.reader(f)
        next(r)
        for row in r:
            series[row[0]].append([float(v) for v in row[2:]])
    return series


def fig21(src, out):
    s = load(src / "fig21.csv")
    fig, axes = plt.subplots(2, 2, figsize=(9, 5), sharex=True, sharey=True)
    for k, ax in enumerate(axes.flat):
        o = s["original"]
        ax.plot([p[0] for p in o], [p[1] for p in o], color="0.7", label="original")
        d = s[f"case{k}"]
        ax.plot([p[0] for p in d], [p[1] for p in d], color="C0", label="LTE")
        pins = s[f"pins{k}"]
        ax.plot([p[0] for p in pins], [p[1] for p in pins], "o", color="C3", label="pinned")
        ax.set_aspect("equal")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle("Fig. 2.1: positional constraints on individual sampling points")
    fig.tight_layout()
    fig.savefig(out / "fig21_deformations.png", dpi=110)


def fig22(src, out):
    s = load(src / "fig22.csv")
    fig, ax = plt.subplots(figsize=(8, 5))
    for name, style in [("original", dict(color="0.7")), ("linear", dict(color="C1")), ("arap", dict(color="C0"))]:
        d = s[name]
        ax.plot([p[0] for p in d], [p[1] for p in d], label={"linear": "without nonlin. effects", "arap": "with nonlin. effects (ARAP)"}.get(name, name), **style)
    pins = s["pins"]
    ax.plot([p[0] for p in pins], [p[1] for p in pins], "o", color="C3", label="fixed sampling points")
    ax.set_aspect("equal")
    ax.legend(fontsize=8)
    ax.set_title("Fig. 2.2: rotated constraints, linear LTE shears, ARAP keeps the shape")
    fig.tight_layout()
    fig.savefig(out / "fig22_nonlinear.png", dpi=110)


def fig26(src, out):
    s = load(src / "fig26.csv")
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    for k, (name, d) in enumerate(s.items()):
        if name == "pins":
            ax.scatter(*zip(*d), color="k", s=25, label="constraints")
            continue
        ax.plot(*zip(*d), label=name, color="0.7" if name == "original" else f"C{k}", lw=1.2)
    ax.legend(fontsize=6)
    ax.set_title("Fig. 2.6: helix, four positional constraints")
    rows = list(csv.reader(open(src / "fig26_similarity.csv")))[1:]
    ax2 = fig.add_subplot(1, 2, 2)
    names = [r[0] for r in rows]
    width = 0.13
    for j, label in enumerate(["E1", "E2", "E3", "E4"]):
        vals = [float(r[j + 1]) for r in rows]
        mx = max(vals)
        ax2.bar([x + (j - 1.5) * 0.2 for x in range(len(rows))], [v / mx for v in vals], width=0.2, label=label)
    ax2.set_xticks(range(len(rows)))
    ax2.set_xticklabels(names, rotation=30, ha="right", fontsize=7)
    ax2.set_ylabel("normalised similarity measure")
    ax2.legend(fontsize=7)
    del width
    fig.tight_layout()
    fig.savefig(out / "fig26_methods.png", dpi=110)


def fig27(src, out):
    s = load(src / "fig27.csv")
    fig = plt.figure(figsize=(11, 7))
    for row, l in enumerate([2, 3]):
        ax = fig.add_subplot(2, 2, 2 * row + 1)
        for a in range(l):
            r = s[f"{l}agents_ref{a}"]
            d = s[f"{l}agents_def{a}"]
            ax.plot([p[0] for p in r], [p[1] for p in r], "--", color=f"C{a}", lw=0.8)
            ax.plot([p[0] for p in d], [p[1] for p in d], color=f"C{a}", label=f"agent {a}" + (" (constrained)" if a == 0 else ""))
        ax.set_title(f"{l} agents (x-y), dashed: undeformed")
        ax.legend(fontsize=7)
        ax2 = fig.add_subplot(2, 2, 2 * row + 2)
        dist = defaultdict(list)
        with open(src / "fig27_distance.csv") as f:
            r = csv.reader(f)
            next(r)
            for pair, i, d0, d1 in r:
                if pair.startswith(f"{l}:"):
                    dist[pair].append(float(d1) - float(d0))
        for pair, v in dist.items():
            ax2.plot(v, label=f"d_{pair[2:]} deformed - reference")
        ax2.set_title("distance error between agents")
        ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "fig27_agents.png", dpi=110)


def main():
    src, out = Path(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    for f in (fig21, fig22, fig26, fig27):
        f(src, out)
    print("wrote", sorted(p.name for p in out.glob("*.png")))


if __name__ == "__main__":
    main()
