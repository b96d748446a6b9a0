"""Figure of the pooltool comparison (benches/peers/pool_vs_pooltool.py):
left, the distribution of final-position differences per shot kind; right, time per shot of
both simulators. Reads docs/img/pool/physics_pooltool.json, writes physics_pooltool.png."""

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "docs/img/pool/physics_pooltool.json"
OUT = ROOT / "docs/img/pool/physics_pooltool.png"


def main():
    d = json.loads(DATA.read_text())
    rows = [r for r in d["rows"] if "error" not in r]
    kinds = ["single", "cut", "cushion", "break"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for k in kinds:
        diffs = np.sort(np.concatenate([r["diffs"] for r in rows if r["kind"] == k] or [np.zeros(0)]))
        if len(diffs):
            a.step(diffs, np.arange(1, len(diffs) + 1) / len(diffs), where="post", label=f"{k} ({len(diffs)} balls)")
    a.set_xscale("log")
    a.set_xlabel("final position difference thesis vs pooltool [m]")
    a.set_ylabel("fraction of balls")
    a.set_title("Final positions (balls moved, on the table in both)")
    a.grid(alpha=0.3)
    a.legend()
    for k, m in zip(kinds, "os^D"):
        rs = [r for r in rows if r["kind"] == k]
        b.scatter([r["t_pooltool_us"] / 1e3 for r in rs], [r["t_thesis_us"] / 1e3 for r in rs], marker=m, label=k)
    lim = [1e-3, 1e4]
    for ratio, ls in [(1, "-"), (50, "--"), (500, ":")]:
        b.plot(lim, [x / ratio for x in lim], "k" + ls, lw=0.8, label=f"{ratio}x faster")
    b.set_xscale("log")
    b.set_yscale("log")
    b.set_xlim(0.3, 3e3)
    b.set_ylim(1e-3, 30)
    b.set_xlabel("pooltool time per shot [ms]")
    b.set_ylabel("ThesisPhysics time per shot [ms]")
    s = d["summary"]
    b.set_title(f"Time per shot (median ratio {s['ratio_per_shot_median']:.0f}x)")
    b.grid(alpha=0.3, which="both")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT, dpi=110)
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
