"""Report of `singularity` (thesis Fig. 3.2 / Table 3.2): WDLS vs LQR-IK vs ILQR on the
shifted reference through the stretched singularity of the planar arm, with a +0.05 rad
elbow kick at 0.3 s.

Metrics per controller: when it left the singular region (last time with w < w0 = 0.05) and
how long it was inside, the peak joint speed after the first 0.1 s, the peak end-effector
speed, the mean and final x/y offset, and the mean wall-clock time per control step; the
ILQR / LQR time ratio (thesis: about 50).
"""

from __future__ import annotations

import numpy as np

from _report import Report, load_csv, parse_args, system_toml

W0 = 0.05
METHODS = (("wdls", "WDLS (3.6)"), ("lqr", "LQR-IK (3.12)-(3.14)"), ("ilqr", "ILQR"))


def main() -> None:
    args = parse_args()
    rec = load_csv(args.out / "arms.csv")
    t = rec["time"]
    dt = float(np.median(np.diff(t)))
    kicks = [float(e["time"]) for e in system_toml(args.system).get("events", []) if str(e.get("set", "")).endswith(".kick")]
    rep = Report(args.out, "singularity: WDLS vs LQR-IK vs ILQR through a singularity (Fig. 3.2)")
    times = {}
    for name, _ in METHODS:
        w = rec[f"{name}.w"][1:]
        tt = t[1:]
        inside = w < W0
        qd = np.stack([rec[f"{name}.qdot[{i}]"][1:] for i in range(3)], axis=1)
        speed = np.linalg.norm(qd, axis=1)
        p = np.stack([rec[f"{name}.p[{i}]"] for i in range(2)], axis=1)
        ee_speed = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt
        # the kick moves the arm instantly: leave the steps it lands in out of the speeds
        calm = np.ones(ee_speed.size, bool)
        for tk in kicks:
            calm &= np.abs(t[1:] - tk) > 1.5 * dt
        calm_q = calm.copy()
        off = rec[f"{name}.offset"][1:]
        late = tt > 0.1
        rep.metric(f"{name}_leave_time", float(tt[inside].max() + dt) if inside.any() else 0.0, "s", note="last time with w < w0, plus one step")
        rep.metric(f"{name}_singular_time", float(inside.sum() * dt), "s", note="time with w < w0")
        rep.metric(f"{name}_peak_joint_speed", float(speed[late & calm_q].max()), "rad/s", note="commanded; after the first 0.1 s (start transient), kick steps left out")
        rep.metric(f"{name}_peak_ee_speed", float(ee_speed[(t[1:] > 0.1) & calm].max()), "m/s", note="kick steps left out")
        rep.metric(f"{name}_mean_offset", float(off.mean()), "m")
        rep.metric(f"{name}_final_offset", float(off[-1]), "m")
        times[name] = float(rec[f"{name}.compute_us"][1:].mean())
        rep.metric(f"{name}_mean_step_us", times[name], "us", note="wall clock")
    rep.metric("ilqr_over_lqr_time", times["ilqr"] / times["lqr"], thesis=50.0, note="thesis: ILQR ~5 s vs LQR ~100 ms for the run")
    rep.metric("lqr_over_wdls_time", times["lqr"] / times["wdls"], thesis=2.0, note="thesis: LQR ~100 ms vs WDLS ~50 ms")

    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    ax = axes[0]
    ax.plot(rec["lqr.p_ref[0]"], rec["lqr.p_ref[1]"], "b", lw=2, label="shifted reference")
    for name, label in METHODS:
        ax.plot(rec[f"{name}.p[0]"], rec[f"{name}.p[1]"], lw=1, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7)
    ax.set_title("end-effector paths")
    for name, label in METHODS:
        axes[1].plot(t[1:], rec[f"{name}.offset"][1:], label=label)
        p = np.stack([rec[f"{name}.p[{i}]"] for i in range(2)], axis=1)
        axes[2].plot(t[1:], np.linalg.norm(np.diff(p, axis=0), axis=1) / dt, label=label)
    for a, yl in ((axes[1], "offset [m]"), (axes[2], "EE speed [m/s]")):
        a.axvline(0.3, color="k", ls=":", lw=0.8)
        a.set_xlabel("time [s]")
        a.set_ylabel(yl)
        a.legend(fontsize=7)
    axes[1].set_title("x/y offset to the shifted reference")
    axes[2].set_title("end-effector speed (kick at 0.3 s)")
    fig.tight_layout()
    rep.figure(fig, "singularity.png", "Paths, offsets and end-effector speeds of the three controllers (Fig. 3.2)")
    rep.section(
        "Thesis",
        "Fig. 3.2: LQR and ILQR have a larger offset than WDLS away from the singularity (imperfect "
        "reference input) but leave the singular configuration faster, since the reference joint velocity "
        "is fed through; ILQR ~5 s, LQR ~100 ms, WDLS ~50 ms for the scenario. Table 3.2: w0 = 0.05, "
        "w1 = 1, wq = 1, wr = 1, w_eps < 1e-307 (we use 1e-12).",
    )
    rep.write(headline=["wdls_leave_time", "lqr_leave_time", "ilqr_leave_time", "ilqr_over_lqr_time"])


if __name__ == "__main__":
    main()
