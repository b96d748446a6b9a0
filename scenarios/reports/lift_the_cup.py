"""Report of `lift_the_cup` (thesis Sec. 2.10.3, Figs. 2.27-2.28): d_sum, clearance to the
books, hand velocity / acceleration, balance.

Reads `lift_cup.csv` (100 Hz) and the demonstration (`planner.reference`), and computes:

- the run's planner method, its d_sum (2.37) (the `planner.d_sum` output; thesis Fig. 2.27) and
  how far its path ends from the demonstrated goal;
- the smallest clearance of the planned hand point and of the simulated right hand to the stack
  of books and to the table top (boxes of `planner.boxes`; the cup's radius is inside the
  planner's margin);
- the hand velocity and acceleration of the demonstration, the plan and the simulated hand
  (thesis Fig. 2.28);
- balance from the *simulated* robot (MuJoCo): pelvis height (fell = below 0.55 m), the COM's
  horizontal margin inside the support polygon (both soles' hull), the feet's drift;
- hand tracking error of the IK + servo loop.

The comparison of both methods (one run each) is scripts/plots/lift_the_cup_compare.py.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from _report import Report, load_csv, parse_args, system_toml, unit_parameters
from bin_the_litter import derivatives, hull, margin, sole_corners, vec, yaw


def point_box_distance(p: np.ndarray, c: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Distance of points p (n, 3) to the axis-aligned box (c, h), 0 inside."""
    return np.linalg.norm(np.maximum(np.abs(p - c) - h, 0.0), axis=1)


def main() -> None:
    args = parse_args()
    system = system_toml(args.system)
    par = unit_parameters(system, "planner")
    method = par.get("method", "laplacian_rrt")
    delay = float(par.get("delay", 0.0))
    demo = np.loadtxt(Path(args.system).parent / par["reference"], delimiter=",", skiprows=1)
    rec = load_csv(args.out / "lift_cup.csv")
    t = rec["time"]
    plan, hand = vec(rec, "planner.q"), vec(rec, "robot.r_hand.pos")
    pelvis, com = vec(rec, "robot.pelvis.pos"), vec(rec, "robot.com")
    ls, rs = vec(rec, "robot.l_sole.pos"), vec(rec, "robot.r_sole.pos")
    lq, rq = vec(rec, "robot.l_sole.quat", 4), vec(rec, "robot.r_sole.quat", 4)
    boxes = np.array(par["boxes"], dtype=float).reshape(-1, 6)
    table, books = boxes[0], boxes[1]

    base_min = float(pelvis[:, 2].min())
    ly, ry = yaw(lq), yaw(rq)
    margins = np.array([
        margin(hull(np.vstack([sole_corners(ls[k], ly[k]), sole_corners(rs[k], ry[k])])), com[k, :2])
        for k in range(len(t))
    ])
    feet_drift = float(max(np.linalg.norm(ls - ls[0], axis=1).max(), np.linalg.norm(rs - rs[0], axis=1).max()))
    moving = t > delay
    clear_plan = float(point_box_distance(plan, books[:3], books[3:]).min())
    clear_hand = float(point_box_distance(hand[moving], books[:3], books[3:]).min())
    clear_table = float(point_box_distance(plan, table[:3], table[3:]).min())
    demo_clear = float(point_box_distance(demo[:, 1:], books[:3], books[3:]).min())
    track = np.linalg.norm(hand - plan, axis=1)
    goal = demo[-1, 1:]
    v_p, a_p = derivatives(t, plan)
    v_m, a_m = derivatives(t, hand)
    v_d, a_d = derivatives(demo[:, 0] + delay, demo[:, 1:])

    rep = Report(args.out, f"lift_the_cup ({method}): HRP-4-class humanoid, MuJoCo")
    rep.metric("method", method)
    rep.metric("d_sum", float(rec["planner.d_sum"][-1]), thesis="Fig. 2.27: Laplacian-RRT* far below the potential field",
               note="(2.37) of the planned path, w1 = %g, w2 = %g" % (par.get("w1", 0.1), par.get("w2", 1.0)))
    rep.metric("end_error", float(rec["planner.end_error"][-1]), "m", note="planned path's end to the demonstrated goal")
    rep.metric("hand_goal_error", float(np.linalg.norm(hand[-1] - goal)), "m", note="simulated hand at the end to the goal")
    rep.metric("tree_nodes", int(rec["planner.nodes"][-1]))
    if "planner.ik_checks" in rec:
        rep.metric("ik_checks", int(rec["planner.ik_checks"][-1]), note="IK feasibility checks while planning")
        rep.metric("ik_refused", int(rec["planner.ik_refused"][-1]), note="tree segments the IK veto refused")
    rep.metric("book_clearance_planned", clear_plan, "m", note=f"planned hand point to the books (demonstration: {demo_clear:.3f})")
    rep.metric("book_clearance_hand", clear_hand, "m", note="simulated right hand site to the books")
    rep.metric("table_clearance_planned", clear_table, "m", note="planned hand point to the table top")
    rep.metric("demo_book_clearance", demo_clear, "m", note="0: the demonstration runs through the books")
    rep.metric("fell", bool(base_min < 0.55), note="pelvis below 0.55 m at any time")
    rep.metric("min_base_height", base_min, "m", note=f"pelvis; {pelvis[0, 2]:.3f} m at the start")
    rep.metric("com_margin_min", float(margins.min()), "m", note="COM to support-polygon edge, > 0 inside")
    rep.metric("com_inside_fraction", float((margins > 0).mean()), note="of all samples")
    rep.metric("feet_drift_max", feet_drift, "m", note="sole displacement from the start")
    rep.metric("tracking_rms", float(np.sqrt(np.mean(track[moving] ** 2))), "m", note="simulated vs planned hand, after the hold")
    rep.metric("tracking_max", float(track[moving].max()), "m")
    rep.metric("peak_velocity_planned", float(v_p.max()), "m/s", note=f"demonstration: {v_d.max():.3f}")
    rep.metric("peak_acceleration_planned", float(a_p.max()), "m/s^2", note=f"demonstration: {a_d.max():.3f}")
    rep.metric("peak_velocity_hand", float(v_m[moving].max()), "m/s", note="simulated")
    rep.metric("duration", float(t[-1]), "s")

    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    axs[0].plot(demo[:, 0] + delay, v_d, "--", color="gray", label="demonstration")
    axs[0].plot(t, v_p, label=f"{method} (planned)")
    axs[0].plot(t, v_m, ":", label="simulated hand")
    axs[1].plot(demo[:, 0] + delay, a_d, "--", color="gray")
    axs[1].plot(t, a_p)
    axs[0].set_ylabel("velocity [m/s]")
    axs[1].set_ylabel("acceleration [m/s²]")
    axs[1].set_xlabel("time [s]")
    axs[0].legend(fontsize=8)
    rep.figure(fig, "hand_velocity_acceleration.png", "Right-hand velocity and acceleration (cf. thesis Fig. 2.28)")

    fig, axs = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, (i, j, lab) in zip(axs, ((0, 2, "x"), (1, 2, "y"))):
        for b, col, name in ((table, "gray", "table top"), (books, "tab:red", "books")):
            ax.add_patch(plt.Rectangle((b[i] - b[3 + i], b[j] - b[3 + j]), 2 * b[3 + i], 2 * b[3 + j], color=col, alpha=0.5, label=name))
        ax.plot(demo[:, 1 + i], demo[:, 1 + j], "--", color="k", label="demonstration")
        ax.plot(plan[:, i], plan[:, j], label=f"{method} (planned)")
        ax.plot(hand[moving, i], hand[moving, j], ":", label="simulated hand")
        ax.set_xlabel(f"{lab} [m]")
        ax.set_ylabel("z [m]")
        ax.set_aspect("equal")
    axs[0].legend(fontsize=7)
    rep.figure(fig, "hand_paths.png", "Right-hand paths, side and front views (cf. thesis Fig. 2.27)")

    fig, axs = plt.subplots(1, 2, figsize=(10, 3.2))
    axs[0].plot(t, pelvis[:, 2])
    axs[0].set_ylabel("pelvis height [m]")
    axs[1].plot(t, margins * 100)
    axs[1].axhline(0, color="k", lw=0.8)
    axs[1].set_ylabel("COM margin to support edge [cm]")
    for ax in axs:
        ax.set_xlabel("time [s]")
    rep.figure(fig, "balance.png", "Balance: base height and COM margin inside the support polygon")

    rep.section("Run", f"method = {method}. The cup is a massless mocap body placed at the planned hand point; "
                f"the measured hand reaches it during the {delay:g} s hold, so it is held from the start. "
                "The robot's motion, contacts with the table and balance are simulated.")
    rep.write(headline=["method", "d_sum", "end_error", "book_clearance_planned", "book_clearance_hand",
                        "fell", "com_margin_min", "tracking_rms"])


if __name__ == "__main__":
    main()
