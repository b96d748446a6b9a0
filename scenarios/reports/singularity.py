"""Report of `singularity` (thesis Fig. 3.2 / Table 3.2): WDLS vs LQR-IK vs ILQR on the
shifted reference through the stretched singularity of the planar arm, with a +0.05 rad
elbow kick at 0.3 s, over 3 s (the run of `mimic_control_studies::singularity`'s default,
long enough for WDLS to leave the singular region and ending before the reference's second
one, `q_2 = -pi`).

Metrics per controller: when it left the singular region (the first step after the last one
with w < w0 = 0.05) and how long it was inside, the end-effector speed when leaving (the
peak within 2 steps of the last step inside), the peak joint speed and the peak end-effector
speed after the first 0.1 s and when, the mean and final x/y offset, and the mean wall-clock
time per control step; the ratio of WDLS' leaving speed to the others' (thesis: WDLS "has by
far the largest EE velocity when leaving"), the ILQR / LQR time ratio (thesis: about 50).

The recorder's row at time t holds the outputs of the step that started at t - dt (w, p,
p_ref, offset and qdot at that step's start) and the arms' q after it; the metrics index by
the step: step k starts at k dt, its motion is p_k -> p_{k+1}.
"""

from __future__ import annotations

import numpy as np

from _report import Report, load_csv, parse_args, system_toml

W0 = 0.05
SETTLE = 0.1  # s: the start is 5 cm off the shifted reference, every controller corrects fast
KICK_STEPS = 4  # the step a kick lands in and the three that correct it
METHODS = (("wdls", "WDLS (3.6)"), ("lqr", "LQR-IK (3.12)-(3.14)"), ("ilqr", "ILQR"))


def main() -> None:
    args = parse_args()
    rec = load_csv(args.out / "arms.csv")
    t = rec["time"]
    dt = float(np.median(np.diff(t)))
    ts = t[:-1]  # step k starts at ts[k]; row k + 1 holds its outputs
    kicks = sorted({float(e["time"]) for e in system_toml(args.system).get("events", []) if str(e.get("set", "")).endswith(".kick")})
    # the kick moves the arm within the step it lands in, and the controllers correct it over
    # the next three: leave those four steps out of the speeds
    calm = np.ones(ts.size, bool)
    for tk in kicks:
        calm &= (ts < tk - 0.5 * dt) | (ts > tk + KICK_STEPS * dt - 0.5 * dt)
    late = ts > SETTLE - 0.5 * dt
    rep = Report(args.out, "singularity: WDLS vs LQR-IK vs ILQR through a singularity (Fig. 3.2)")
    times, leave_speed, traces = {}, {}, {}
    for name, _ in METHODS:
        w = rec[f"{name}.w"][1:]
        inside = w < W0
        qd = np.stack([rec[f"{name}.qdot[{i}]"][1:] for i in range(3)], axis=1)
        speed = np.linalg.norm(qd, axis=1)
        p = np.stack([rec[f"{name}.p[{i}]"][1:] for i in range(2)], axis=1)
        ee = np.full(ts.size, np.nan)
        ee[:-1] = np.linalg.norm(np.diff(p, axis=0), axis=1) / dt  # the last step's motion is not recorded
        ee_ok = late & calm & np.isfinite(ee)
        off = rec[f"{name}.offset"][1:]
        last = int(np.nonzero(inside)[0][-1]) if inside.any() else -1
        left = 0 <= last < ts.size - 1
        near = np.zeros(ts.size, bool)
        if last >= 0:
            near[max(last - 2, 0) : last + 3] = True
        leave_speed[name] = float(ee[near & ee_ok].max()) if (near & ee_ok).any() else float("nan")
        k_peak = int(np.argmax(np.where(ee_ok, ee, -1.0)))
        traces[name] = (w, p, ee, off, last)
        rep.metric(f"{name}_left", left, note="left the singular region before the run's last step")
        rep.metric(f"{name}_leave_time", float(ts[last] + dt) if left else float("nan"), "s", note="first step after the last one with w < w0 (null: never left)")
        rep.metric(f"{name}_singular_time", float(inside.sum() * dt), "s", note="time with w < w0")
        rep.metric(f"{name}_leave_ee_speed", leave_speed[name], "m/s", note="peak EE speed within 2 steps of the last step with w < w0")
        rep.metric(f"{name}_peak_ee_speed", float(ee[k_peak]), "m/s", note=f"after the first {SETTLE:g} s, the kick's {KICK_STEPS} steps left out")
        rep.metric(f"{name}_peak_ee_time", float(ts[k_peak]), "s", note="start of the step with the peak EE speed")
        rep.metric(f"{name}_peak_joint_speed", float(speed[late & calm].max()), "rad/s", note=f"commanded; after the first {SETTLE:g} s (start transient), the kick's {KICK_STEPS} steps left out")
        rep.metric(f"{name}_mean_offset", float(off.mean()), "m")
        rep.metric(f"{name}_final_offset", float(off[-1]), "m")
        times[name] = float(rec[f"{name}.compute_us"][1:].mean())
        rep.metric(f"{name}_mean_step_us", times[name], "us", note="wall clock")
    rep.metric(
        "wdls_leave_ee_speed_ratio",
        leave_speed["wdls"] / max(leave_speed["lqr"], leave_speed["ilqr"]),
        note="WDLS' EE speed when leaving over the larger of LQR's and ILQR's (thesis: 'by far the largest')",
    )
    rep.metric("ilqr_over_lqr_time", times["ilqr"] / times["lqr"], thesis=50.0, note="thesis: ILQR ~5 s vs LQR ~100 ms for the run")
    rep.metric("lqr_over_wdls_time", times["lqr"] / times["wdls"], thesis=2.0, note="thesis: LQR ~100 ms vs WDLS ~50 ms")

    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    ax = axes[0]
    ax.plot(rec["lqr.p_ref[0]"][1:], rec["lqr.p_ref[1]"][1:], "b", lw=3, alpha=0.4, label="shifted reference")
    for name, label in METHODS:
        ax.plot(traces[name][1][:, 0], traces[name][1][:, 1], lw=1, label=label)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title("end-effector paths")
    for i, (name, label) in enumerate(METHODS):
        w, _, ee, off, last = traces[name]
        axes[1].plot(ts, off, label=label)
        axes[2].plot(ts[late], ee[late], label=label)
        if last >= 0:
            axes[2].plot(ts[last], ee[last], "v", color=f"C{i}", mec="k", ms=6)
    for name, shade in (("wdls", "C0"), ("lqr", "C1")):
        axes[1].fill_between(ts, 0, 1, where=traces[name][0] < W0, transform=axes[1].get_xaxis_transform(), color=shade, alpha=0.08, label=f"w < w0 ({name.upper()})")
    for a, yl in ((axes[1], "x/y offset [m]"), (axes[2], "EE speed [m/s] (triangle: last step with w < w0)")):
        for tk in kicks:
            a.axvline(tk, color="k", ls=":", lw=0.8)
        a.set_xlabel("time [s]")
        a.set_ylabel(yl)
        a.legend(fontsize=7)
    axes[1].set_title("x/y offset to the shifted reference")
    axes[2].set_title(f"end-effector speed (after {SETTLE:g} s; kick at {', '.join(f'{k:g}' for k in kicks)} s)")
    fig.tight_layout()
    rep.figure(fig, "singularity.png", "Paths, offsets and end-effector speeds of the three controllers (Fig. 3.2)")
    rep.section(
        "Thesis",
        "Fig. 3.2 (Sec. 3.4.2, Evaluation): LQR and ILQR have a larger offset than WDLS out of the singular "
        "configuration (imperfect reference input), the reference input helps them leave it quickly, and "
        "WDLS has by far the largest end-effector velocity when leaving it; ILQR ~5 s, LQR ~100 ms, WDLS "
        "~50 ms for the scenario. Table 3.2: w0 = 0.05, w1 = 1, wq = 1, wr = 1, w_eps < 1e-307 (we use 1e-12).",
    )
    # the three kinematic arms re-rendered in MuJoCo at their recorded joint angles (issue 20)
    from _render import Strip, render_sheet

    top = {"lookat": [0.1, 0.0, 0.0], "distance": 1.9, "elevation": -90.0, "azimuth": 90.0}
    arms = [Strip("planar3", t, np.column_stack([rec[f"arm_{name}.q[{i}]"] for i in range(3)]), label=label)
            for name, label in METHODS]
    render_sheet(rep, arms, name="arms.png", count=7, width=200, height=200, camera=top,
                 caption="The three arms (rows: WDLS, LQR-IK, ILQR) rendered at their recorded joint angles, top view",
                 video="arms.mp4", video_fps=20)
    rep.write(headline=["wdls_leave_time", "lqr_leave_time", "ilqr_leave_time", "wdls_leave_ee_speed", "lqr_leave_ee_speed", "ilqr_over_lqr_time"])


if __name__ == "__main__":
    main()
