"""Plots of the Sec. 4.7 pool study (thesis Figs. 4.3, 4.5, 4.7, 4.8) from `pool_study` output.

usage: .venv/bin/python scripts/plots/pool_study.py --study out/pool_study --out docs/img/pool
"""

import argparse
import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def bars(ax, results, names, labels, title):
    ours = []
    thesis = []
    for n in names:
        r = next((r for r in results if r["name"] == n), None)
        ours.append(2400.0 * r["robot_wins"] / r["games"] if r else np.nan)
        thesis.append(r["thesis_wins"] if r and r["thesis_wins"] is not None else np.nan)
    x = np.arange(len(names))
    ax.bar(x - 0.2, thesis, 0.4, label="thesis (of 2400)", color="0.7")
    ax.bar(x + 0.2, ours, 0.4, label="ours (scaled to 2400)", color="tab:blue")
    for xi, o in zip(x, ours):
        if np.isfinite(o):
            ax.text(xi + 0.2, o + 10, f"{o:.0f}", ha="center", fontsize=7)
    ax.set_xticks(x, labels, fontsize=7)
    ax.set_ylabel("robot wins")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--study", default="out/pool_study")
    ap.add_argument("--out", default="docs/img/pool")
    a = ap.parse_args()
    study = Path(a.study)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    data = json.loads((study / "study.json").read_text())
    res = data["results"]
    n = data["games_per_start"]

    fig, ax = plt.subplots(figsize=(7, 3.2))
    names = [f"{c}/{h}/d1" for c in ("without-constraints", "without-repositioning", "with-repositioning") for h in ("nohuman", "human")]
    labels = [f"{c}\n{h}" for c in ("no constraints", "w/o repos.", "with repos.") for h in ("no human model", "human model")]
    bars(ax, res, names, labels, f"Fig. 4.7: robot wins, {2 * n} games per setting (thesis: 2400)")
    fig.tight_layout()
    fig.savefig(out / "study_fig47.png", dpi=130)

    fig, ax = plt.subplots(figsize=(5, 3.2))
    names = ["fake-repositioning/human/d0", "fake-repositioning/human/d1", "without-repositioning/human/d0", "without-repositioning/human/d1"]
    labels = ["fake\ndepth 0", "fake\ndepth 1", "w/o repos.\ndepth 0", "w/o repos.\ndepth 1"]
    bars(ax, res, names, labels, f"Fig. 4.8: planning depth vs constraint model, {2 * n} games")
    fig.tight_layout()
    fig.savefig(out / "study_fig48.png", dpi=130)

    rows = list(csv.DictReader((study / "reach_map.csv").open()))
    xs = np.array([float(r["x"]) for r in rows])
    ys = np.array([float(r["y"]) for r in rows])
    tr = np.array([float(r["theta_r"]) for r in rows])
    nx, ny = len(np.unique(xs)), len(np.unique(ys))
    fig, ax = plt.subplots(figsize=(7, 3.6))
    im = ax.imshow(tr.reshape(ny, nx), origin="lower", extent=[0, xs.max() + xs.min(), 0, ys.max() + ys.min()], cmap="RdYlGn", vmin=0, vmax=2 * np.pi)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Fig. 4.3 analogue: reachable stroke directions theta_r of the bounding-box robot", fontsize=9)
    fig.colorbar(im, ax=ax, label="theta_r (rad)", shrink=0.8)
    fig.tight_layout()
    fig.savefig(out / "reach_map.png", dpi=130)

    g = data.get("gamma_h")
    if g and g.get("psi"):
        psi = np.array(g["psi"])
        fig, ax = plt.subplots(figsize=(4.5, 3))
        ax.plot(psi[:, 0], psi[:, 1], "o-")
        ax.axvline(0.5, color="0.6", ls="--", label="true gamma_h = 0.5")
        ax.set_xlabel("discount factor gamma_h")
        ax.set_ylabel("Psi: share of choices predicted")
        ax.set_title(f"Fig. 4.5 analogue: {g['records']} human choices", fontsize=9)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(out / "gamma_h_psi.png", dpi=130)
    print(f"wrote {out}/study_fig47.png, study_fig48.png, reach_map.png, gamma_h_psi.png")
    # Markdown tables for docs/pool.md.
    print("\n| setting | robot wins | games | ours scaled to 2400 | thesis (of 2400) | robot pot rate | robot fouls per game | aborted |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for r in res:
        t = r["thesis_wins"]
        print(f"| {r['name']} | {r['robot_wins']} | {r['games']} | {2400 * r['robot_wins'] / r['games']:.0f} | {t if t is not None else '-'} | "
              f"{100 * r['robot_successful'] / max(r['robot_strokes'], 1):.1f} % | {r['robot_fouls'] / r['games']:.1f} | {r['aborted']} |")
    print("\n| comparison (a vs b) | wins a | wins b | p (Welch t) | thesis p |")
    print("|---|---:|---:|---:|---:|")
    for t in data["tests"]:
        print(f"| {t['a']} vs {t['b']} | {t['wins_a']} | {t['wins_b']} | {t['p']:.3f} | {t['thesis_p']} |")


if __name__ == "__main__":
    main()
