"""Report of `cost_augmentation` (thesis Fig. 3.5 / Table 3.3): standard LQR vs LQR/LTE cost
augmentation on the particle with friction (3.19), with a push at 1 s and an obstacle
(x > 0.8 during 2-4 s) that appears at 1.5 s.

Metrics: the peak position inside the obstacle window per controller (only the augmented one
may stay below the surface), the tracking error at the end (both converge), the largest error
in the second after the push and in the last second of the reference (recovery), and the
mean wall-clock time per control step.
"""

from __future__ import annotations

import numpy as np

from _report import Report, load_csv, parse_args, system_toml

SURFACE = 0.8


def obstacle(sysfile: dict) -> tuple[float, float, float]:
    for ev in sysfile.get("events", []):
        if ev.get("set") == "aug.obstacle":
            a, b, x = ev["value"]
            return float(a), float(b), float(x)
    return 0.0, 0.0, SURFACE


def main() -> None:
    args = parse_args()
    sysfile = system_toml(args.system)
    rec = load_csv(args.out / "particles.csv")
    t = rec["time"]
    t_from, t_to, bound = obstacle(sysfile)
    push_t = next((float(e["time"]) for e in sysfile.get("events", []) if e.get("set") == "plant_aug.push"), 1.0)
    win = (t >= t_from) & (t < t_to)
    rep = Report(args.out, "cost_augmentation: standard LQR vs LQR/LTE cost augmentation (Fig. 3.5)")
    dur = 6.0
    for name in ("lqr", "aug"):
        x = rec[f"plant_{name}.x"]
        xr = rec[f"{name}.x_ref"]
        err = np.abs(x - xr)
        after_push = (t >= push_t) & (t < push_t + 1.0)
        late = (t >= dur - 1.0) & (t < dur)
        peak = float(x[win].max()) if win.any() else float("nan")
        rep.metric(f"{name}_peak_in_obstacle_window", peak, "m", note=f"largest x for {t_from} <= t < {t_to} s; surface {SURFACE} m")
        rep.metric(f"{name}_clears_obstacle", bool(peak < SURFACE))
        rep.metric(f"{name}_final_error", float(err[-1]), "m", note="|x - x^| at the end (reference at rest)")
        rep.metric(f"{name}_push_peak_error", float(err[after_push].max()), "m", note="largest error in the second after the push")
        rep.metric(f"{name}_late_peak_error", float(err[late].max()), "m", note="largest error in the reference's last second")
        rep.metric(f"{name}_mean_step_us", float(rec[f"{name}.compute_us"][1:].mean()), "us", note="wall clock, replanning + LQR recursion (horizon 100)")
    rep.metric("obstacle_surface", SURFACE, "m")
    rep.metric("plan_bound", bound, "m", note="bound given to the LTE replanning")

    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
    for col, (name, title) in enumerate((("lqr", "standard LQR"), ("aug", "cost augmentation"))):
        ax, bx = axes[0, col], axes[1, col]
        x, xr, xp = rec[f"plant_{name}.x"], rec[f"{name}.x_ref"], rec[f"{name}.x_plan"]
        ax.add_patch(Rectangle((t_from, SURFACE), t_to - t_from, 0.35, color="0.8", label="obstacle (from 1.5 s)"))
        ax.plot(t, xr, "r", label="reference x^")
        if name == "aug":
            ax.plot(t, xp, "g", lw=0.8, label="LTE plan x˘ (next sample)")
        ax.plot(t, x, "k", label="particle x")
        ax.axvline(push_t, color="b", ls=":", lw=0.8, label="push")
        ax.set_title(title)
        ax.set_ylabel("x [m]")
        ax.set_ylim(-0.1, 1.15)
        ax.legend(fontsize=7, loc="upper left")
        bx.plot(t, np.abs(x - xr), "r", label="|x - x^|")
        if name == "aug":
            bx.plot(t, np.abs(x - xp), "g", label="|x - x˘|")
        bx.set_yscale("log")
        bx.set_ylim(1e-6, 1.0)
        bx.set_xlabel("time [s]")
        bx.set_ylabel("offset [m]")
        bx.legend(fontsize=7)
    fig.tight_layout()
    rep.figure(fig, "particles.png", "Top: position (reference red, particle black, LTE plan green, obstacle grey). Bottom: offset to the reference and to the plan (Fig. 3.5)")
    rep.section(
        "Thesis",
        "Fig. 3.5: both controllers behave roughly similarly; the cost augmentation additionally lets the "
        "replanned trajectory carry secondary objectives such as collision avoidance. Table 3.3 weights: "
        "Q = L = diag(1e4, 1e3), R = M = 1, dt = 0.01, M_p = 20, D_p = 5.",
    )
    rep.write(headline=["lqr_peak_in_obstacle_window", "aug_peak_in_obstacle_window", "aug_clears_obstacle", "aug_final_error", "aug_mean_step_us"])


if __name__ == "__main__":
    main()
