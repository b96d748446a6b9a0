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
- hand tracking error of the IK + servo loop;
- the grasp, all from the MuJoCo recording: when the weld `grasp` closed
  (`robot.grasp.active`), the measured hand-grip distance at that instant
  (`robot.grasp.distance`, r_hand site to cup_grasp site), when it opened; the cup's lift and
  where it ends (`robot.cup_grasp.pos`), its fall under gravity after the release and whether
  it rests on the table top (`robot.contacts`: cup/table top, cup/shelf), how far the books
  were pushed (`robot.book1..3.pos`); each beside the planned value and the thesis'.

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


def frames(rep: Report, args, system: dict, method: str) -> None:
    """A contact sheet of the run re-rendered from its recorded MuJoCo state (`frames.csv`:
    `robot.qpos`, issue 20; `scenarios/reports/_render.py`), seen from the robot's right."""
    from _render import Strip, qpos_columns, render_sheet

    try:
        fr = load_csv(args.out / "frames.csv")
        model = Path(unit_parameters(system, "robot")["model"])
        model = model if model.is_absolute() else (Path(args.system).parent / model).resolve()
        strip = Strip(model, fr["time"], qpos_columns(fr, "robot.qpos"), label=method)
    except (OSError, ValueError, KeyError) as e:
        rep.section("Rendered frames", f"Rendering skipped: {e}")
        return
    side = {"lookat": [0.25, -0.2, 0.95], "distance": 1.5, "azimuth": 100.0, "elevation": -15.0}
    render_sheet(rep, strip, name="frames.png", count=8, width=240, height=200, camera=side,
                 caption=f"{method}: the robot, the cup and the books in MuJoCo at eight times, rendered from the recorded state")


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

    # ---- the grasp, from the MuJoCo recording ----
    grasp_rows = []
    if "robot.grasp.active[0]" in rec:
        active = rec["robot.grasp.active[0]"] > 0.5
        dist = rec["robot.grasp.distance[0]"]
        cup = vec(rec, "robot.cup_grasp.pos")
        contacts = vec(rec, "robot.contacts", 2)
        book_pos = [vec(rec, f"robot.book{i}.pos") for i in (1, 2, 3)]
        grasped = bool(active.any())
        k_on = int(np.argmax(active)) if grasped else None
        k_off = (k_on + int(np.argmax(~active[k_on:]))) if grasped and (~active[k_on:]).any() else None
        end_plan = plan[-1]
        lift_planned = float(plan[:, 2].max() - plan[0, 2])
        request = rec["robot.grasp.request[0]"] > 0.5
        k_req_off = int(np.argmax(~request[1:])) + 1 if (~request[1:]).any() else None
        rest = cup[k_off:] if k_off is not None else cup[-1:]
        # after the release: the cup falls onto the table top (the plan's end is 1 cm above it)
        fall = float(cup[k_off - 1, 2] - cup[-1, 2]) if k_off is not None else float("nan")
        on_table = bool(contacts[-1, 0] > 0.5)
        rep.metric("grasped", grasped, note="the weld closed (robot.grasp.active)")
        rep.metric("grasp_time", float(t[k_on]) if grasped else float("nan"), "s", note="first sample with the weld closed")
        rep.metric("grasp_distance", float(dist[k_on]) if grasped else float("nan"), "m",
                   note="measured r_hand site to cup_grasp at that sample (the weld closes within 5 mm)")
        rep.metric("grasp_distance_start", float(dist[0]), "m", note="hand site to grip at t = 0 (the pre-grasp posture)")
        rep.metric("grasp_distance_min_before", float(dist[:k_on].min()) if grasped and k_on > 0 else float(dist.min()), "m",
                   note="closest approach before the weld closed")
        rep.metric("cup_still_before_grasp", float(np.linalg.norm(cup[: (k_on or len(t))] - cup[0], axis=1).max()), "m",
                   note="the cup's largest motion before the weld closed (0: it waited on the shelf)")
        rep.metric("release_time", float(t[k_off]) if k_off is not None else float("nan"), "s", note="first sample with the weld open again")
        rep.metric("held_offset_max", float(np.linalg.norm(hand[k_on:k_off] - cup[k_on:k_off], axis=1).max()) if grasped else float("nan"),
                   "m", note="hand site to grip while welded")
        rep.metric("cup_lift", float(cup[:, 2].max() - cup[0, 2]), "m", note=f"measured rise of the grip; planned {lift_planned:.3f}")
        rep.metric("cup_goal_error", float(np.linalg.norm(cup[-1] - goal)), "m", note="measured grip at the end to the demonstrated goal")
        rep.metric("cup_fall_after_release", fall, "m", note="grip height at release minus at the end (gravity; the plan ends 1 cm above the table)")
        rep.metric("cup_on_table", on_table, note="cup/table-top contact at the end (robot.contacts)")
        rep.metric("books_moved_max", float(max(np.linalg.norm(b - b[0], axis=1).max() for b in book_pos)), "m",
                   note="largest displacement of a book (free bodies)")
        grasp_rows = [
            ("grasp closes", f"t = {t[k_on]:.2f} s, hand-grip {dist[k_on] * 1000:.1f} mm" if grasped else
             f"never (closest {dist.min() * 1000:.1f} mm)", f"requested from t = 0, hand at the grip by t = {delay:g} s", "grasped"),
            ("release", f"t = {t[k_off]:.2f} s" if k_off is not None else "never",
             f"t = {t[k_req_off]:.2f} s (request off; plan end {delay + float(demo[-1, 0]):g} s)" if k_req_off else "never", "-"),
            ("cup rise (highest)", f"{cup[:, 2].max() - cup[0, 2]:.3f} m", f"{lift_planned:.3f} m", "under the table onto it"),
            ("cup end to goal", f"{np.linalg.norm(cup[-1] - goal):.3f} m", f"{float(rec['planner.end_error'][-1]):.3f} m", "on the table"),
            ("fall after release", f"{fall * 1000:.1f} mm, on table: {on_table}", "10 mm (plan end above the top)", "-"),
            ("books moved", f"{max(np.linalg.norm(b - b[0], axis=1).max() for b in book_pos) * 1000:.1f} mm", "0 (plan clears them)", "no collision"),
        ]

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

    frames(rep, args, system, method)
    if grasp_rows:
        rows = "\n".join(f"| {a} | {b} | {c} | {d} |" for a, b, c, d in grasp_rows)
        rep.section("Grasp: MuJoCo vs plan vs thesis",
                    "| | MuJoCo (recorded) | planned | thesis (Sec. 2.10.3) |\n|---|---|---|---|\n" + rows)
    rep.section("Run", f"method = {method}. The cup (0.2 kg) and the books (0.6 kg each) are free MuJoCo bodies that "
                "collide with the robot and the table; the weld `grasp` closes only when the measured hand is within 5 mm "
                "of the cup's grip and opens 0.5 s after the plan's end. The robot's motion, contacts and balance are simulated.")
    rep.write(headline=["method", "d_sum", "end_error", "grasped", "grasp_distance", "cup_goal_error",
                        "book_clearance_hand", "books_moved_max", "fell"])


if __name__ == "__main__":
    main()
