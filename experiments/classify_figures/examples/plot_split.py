"""Plot the shape-tree split written by `cargo run --release -p mimic-classify-figures --example split_figure -- CSV_DIR`
(docs/classify.md).

usage: plot_split.py CSV_DIR OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(src, out):
    pts = read(f"{src}/points.csv")
    nodes = read(f"{src}/nodes.csv")
    x = [float(p["x"]) for p in pts]
    y = [float(p["y"]) for p in pts]
    depths = sorted({int(n["depth"]) for n in nodes})
    fig, axes = plt.subplots(1, len(depths), figsize=(3.2 * len(depths), 3.4), sharex=True, sharey=True)
    colors = plt.cm.viridis([i / max(1, len(depths) - 1) for i in range(len(depths))])
    for ax, d in zip(axes, depths):
        ax.plot(x, y, ".", color="0.6", ms=2.5, label="samples")
        for n in nodes:
            if int(n["depth"]) != d:
                continue
            s, m, e = int(n["start"]), int(n["split"]), int(n["end"])
            ax.plot([x[s], x[m], x[e]], [y[s], y[m], y[e]], "-", color=colors[d - 1], lw=1.5)
            ax.plot([x[m]], [y[m]], "o", color="crimson", ms=4)
            ax.plot([x[s], x[e]], [y[s], y[e]], "s", color="k", ms=3)
        ax.set_title(f"depth {d} ({sum(int(n['depth']) == d for n in nodes)} node(s))")
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("Shape tree (3.37)-(3.38): chords p_s1 - p_s - p_s2, split points in red")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
