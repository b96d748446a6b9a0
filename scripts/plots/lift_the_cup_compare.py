"""Lift the cup (thesis Sec. 2.10.3): Laplacian-RRT* against the potential-field baseline, both
executed on the humanoid. Runs the scenario twice (or reads two finished runs) and writes
docs/img/lift_the_cup/{d_sum.png, velocity_acceleration.png} (Figs. 2.27 / 2.28) and prints
the d_sum ratio.

    PATH=$PWD/target/release:$PATH .venv/bin/python scripts/plots/lift_the_cup_compare.py \
        [--lap out/lift_the_cup --pf out/lift_the_cup_baseline] [--img docs/img/lift_the_cup]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "scenarios" / "reports"))
from _report import load_csv  # noqa: E402
from bin_the_litter import derivatives, vec  # noqa: E402

SYSTEM = REPO / "scenarios" / "lift_the_cup.toml"


def run(out: Path, method: str) -> None:
    mimic = shutil.which("mimic") or str(REPO / "target" / "release" / "mimic")
    cmd = [mimic, "run", str(SYSTEM), "--out", str(out), "-q", "--set", f'planner.method="{method}"']
    env = {**os.environ, "PATH": f"{REPO / '.venv' / 'bin'}{os.pathsep}{os.environ.get('PATH', '')}"}
    subprocess.run(cmd, check=True, env=env)  # the Python unit runs under the venv's python3


def metrics(out: Path) -> dict:
    return {k: v["value"] for k, v in json.loads((out / "metrics.json").read_text())["metrics"].items()}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--lap", type=Path)
    ap.add_argument("--pf", type=Path)
    ap.add_argument("--img", type=Path, default=REPO / "docs" / "img" / "lift_the_cup")
    args = ap.parse_args()
    if args.lap is None or args.pf is None:
        args.lap, args.pf = REPO / "out" / "lift_the_cup", REPO / "out" / "lift_the_cup_baseline"
        run(args.lap, "laplacian_rrt")
        run(args.pf, "potential_field")
    m_lap, m_pf = metrics(args.lap), metrics(args.pf)
    r_lap, r_pf = load_csv(args.lap / "lift_cup.csv"), load_csv(args.pf / "lift_cup.csv")
    demo = np.loadtxt(REPO / "scenarios" / "data" / "cup_demo.csv", delimiter=",", skiprows=1)
    delay = 2.0

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    args.img.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(5, 3.4))
    ax.bar(["Laplacian-RRT*", "potential field"], [m_lap["d_sum"], m_pf["d_sum"]], color=["tab:blue", "tab:orange"])
    ax.set_yscale("log")
    ax.set_ylabel("d_sum (2.37)")
    ax.set_title("lift the cup: d_sum (cf. Fig. 2.27)")
    fig.tight_layout()
    fig.savefig(args.img / "d_sum.png", dpi=120)

    fig, axs = plt.subplots(2, 2, figsize=(10, 5.5), sharex=True)
    v_d, a_d = derivatives(demo[:, 0] + delay, demo[:, 1:])
    for col, (name, rec) in enumerate((("Laplacian-RRT*", r_lap), ("potential field", r_pf))):
        t = rec["time"]
        v_p, a_p = derivatives(t, vec(rec, "planner.q"))
        v_m, a_m = derivatives(t, vec(rec, "robot.r_hand.pos"))
        axs[0, col].plot(demo[:, 0] + delay, v_d, "--", color="gray", label="demonstration")
        axs[0, col].plot(t, v_p, label="planned")
        axs[0, col].plot(t, v_m, ":", label="simulated hand")
        axs[1, col].plot(demo[:, 0] + delay, a_d, "--", color="gray")
        axs[1, col].plot(t, a_p)
        axs[0, col].set_title(name)
        axs[1, col].set_xlabel("time [s]")
    axs[0, 0].set_ylabel("velocity [m/s]")
    axs[1, 0].set_ylabel("acceleration [m/s²]")
    axs[0, 0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.img / "velocity_acceleration.png", dpi=120)

    for name, m in (("laplacian_rrt", m_lap), ("potential_field", m_pf)):
        print(f"{name}: d_sum {m['d_sum']:.3e}, end_error {m['end_error']:.3f} m, book clearance planned "
              f"{m['book_clearance_planned']:.3f} / hand {m['book_clearance_hand']:.3f} m, fell {m['fell']}, "
              f"COM margin min {m['com_margin_min']:.3f} m, tracking rms {m['tracking_rms']:.3f} m")
    print(f"d_sum ratio potential field / Laplacian-RRT*: {m_pf['d_sum'] / m_lap['d_sum']:.1f}")


if __name__ == "__main__":
    main()
