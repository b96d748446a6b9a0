"""Report of `bin_the_litter` (thesis Sec. 2.10.2): balance, hand distance, EE kinematics,
clearance to the book.

Reads `bin_litter.csv` (100 Hz) and computes, from the *simulated* robot (MuJoCo):

- the base (pelvis) height and whether the robot fell (pelvis below 0.55 m);
- the COM's horizontal distance to the edge of the support polygon (convex hull of both sole
  boxes, 0.224 x 0.130 m each, at the measured sole poses), positive inside;
- the feet's drift from their initial positions (they must not slip);
- the distance between both hands over time against the imitation run (Fig. 2.26), and its
  deviation while the bag is held (the cooperative scheme should keep it);
- EE velocity and acceleration of the planned and the simulated hands (Fig. 2.25);
- the clearance of the carried bin and of the left hand to the book;
- hand tracking error of the IK + servo loop.
"""

from __future__ import annotations

import numpy as np

from _report import Report, load_csv, parse_args, system_toml, unit_parameters

SOLE_HALF = (0.112, 0.065)


def vec(rec: dict, name: str, n: int = 3) -> np.ndarray:
    return np.stack([rec[f"{name}[{k}]"] for k in range(n)], axis=1)


def yaw(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q.T
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (monotone chain), counter-clockwise."""
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def margin(poly: np.ndarray, p: np.ndarray) -> float:
    """Signed distance of p to the polygon's boundary: > 0 inside (counter-clockwise hull)."""
    d = np.inf
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        e = b - a
        n = np.array([e[1], -e[0]]) / np.linalg.norm(e)  # outward normal of a ccw edge
        d = min(d, -float(np.dot(p - a, n)))
    return d


def sole_corners(pos: np.ndarray, psi: float) -> np.ndarray:
    c, s = np.cos(psi), np.sin(psi)
    out = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            lx, ly = sx * SOLE_HALF[0], sy * SOLE_HALF[1]
            out.append([pos[0] + c * lx - s * ly, pos[1] + s * lx + c * ly])
    return np.array(out)


def box_distance(c1, h1, c2, h2) -> np.ndarray:
    gap = np.maximum(np.abs(c1 - c2) - h1 - h2, 0.0)
    return np.linalg.norm(gap, axis=-1)


def derivatives(t: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    v = np.gradient(p, t, axis=0)
    a = np.gradient(v, t, axis=0)
    return np.linalg.norm(v, axis=1), np.linalg.norm(a, axis=1)


def main() -> None:
    args = parse_args()
    system = system_toml(args.system)
    par = unit_parameters(system, "planner")
    rec = load_csv(args.out / "bin_litter.csv")
    t = rec["time"]
    phase = rec["planner.phase"]
    lt, rt = vec(rec, "planner.l_target"), vec(rec, "planner.r_target")
    li, ri = vec(rec, "planner.l_imitation"), vec(rec, "planner.r_imitation")
    lm, rm = vec(rec, "robot.l_hand.pos"), vec(rec, "robot.r_hand.pos")
    pelvis = vec(rec, "robot.pelvis.pos")
    com = vec(rec, "robot.com")
    ls, rs = vec(rec, "robot.l_sole.pos"), vec(rec, "robot.r_sole.pos")
    lq, rq = vec(rec, "robot.l_sole.quat", 4), vec(rec, "robot.r_sole.quat", 4)
    bin_pos, book_pos = vec(rec, "planner.bin_pos"), vec(rec, "planner.book_pos")
    # the run's mode from the data (the book is parked below the floor in the imitation run)
    adapted = bool(book_pos[:, 2].max() > 0.0)

    # balance
    base_min = float(pelvis[:, 2].min())
    fell = bool(base_min < 0.55)
    ly, ry = yaw(lq), yaw(rq)
    margins = np.array([
        margin(hull(np.vstack([sole_corners(ls[k], ly[k]), sole_corners(rs[k], ry[k])])), com[k, :2])
        for k in range(len(t))
    ])
    feet_drift = float(max(np.linalg.norm(ls - ls[0], axis=1).max(), np.linalg.norm(rs - rs[0], axis=1).max()))

    # hand distance (Fig. 2.26)
    d_exec, d_plan, d_imi = (np.linalg.norm(a - b, axis=1) for a, b in ((lm, rm), (lt, rt), (li, ri)))
    hold = phase == 2
    dev_plan = float(np.abs(d_plan[hold] - d_imi[hold]).max()) if hold.any() else float("nan")
    rel_plan = float(np.linalg.norm((lt - rt)[hold] - (li - ri)[hold], axis=1).max()) if hold.any() else float("nan")
    dev_exec = float(np.abs(d_exec[hold] - d_imi[hold]).max()) if hold.any() else float("nan")

    # clearance to the book
    bin_half = np.array(par.get("bin_half", [0.09, 0.09, 0.08]))
    book_half = np.array(par.get("book_half", [0.07, 0.07, 0.015]))
    carried = phase == 1
    bin_centre = bin_pos + np.array([0.0, 0.0, bin_half[2]])
    if adapted:
        clear_bin = float(box_distance(bin_centre[carried], bin_half, book_pos[carried], book_half).min())
        clear_hand = float(box_distance(lm, 0.0, book_pos, book_half).min())
    else:
        # imitation: where the book would be
        bc = np.array(par.get("book_center", [0.40, 0.21, 0.735]))
        clear_bin = float(box_distance(bin_centre[carried], bin_half, bc, book_half).min())
        clear_hand = float(box_distance(lm, 0.0, bc, book_half).min())

    # EE kinematics (Fig. 2.25)
    vl_p, al_p = derivatives(t, lt)
    vr_p, ar_p = derivatives(t, rt)
    vl_i, al_i = derivatives(t, li)
    vl_m, al_m = derivatives(t, lm)
    track = np.linalg.norm(np.vstack([lm - lt, rm - rt]), axis=1)
    moving = t > float(par.get("delay", 1.0))

    run = "adaptation" if adapted else "imitation"
    rep = Report(args.out, f"bin_the_litter ({run} run): HRP-4-class humanoid, MuJoCo")
    rep.metric("fell", fell, note="pelvis below 0.55 m at any time")
    rep.metric("min_base_height", base_min, "m", note=f"pelvis; {pelvis[0, 2]:.3f} m at the start")
    rep.metric("com_margin_min", float(margins.min()), "m", note="COM to support-polygon edge, > 0 inside")
    rep.metric("com_inside_fraction", float((margins > 0).mean()), note="of all samples")
    rep.metric("feet_drift_max", feet_drift, "m", note="sole displacement from the start")
    rep.metric("bin_book_clearance", clear_bin, "m", note="carried bin box to book box" + ("" if adapted else " (book absent; where it would lie)"))
    rep.metric("hand_book_clearance", clear_hand, "m", note="left hand site to book box")
    rep.metric("hand_distance_dev_planned", dev_plan, "m", thesis="identical", note="| |l-r| - |l-r|_imitation | while the bag is held, planned")
    rep.metric("hand_offset_dev_planned", rel_plan, "m", thesis="identical", note="| (l-r) - (l-r)_imitation | while held, planned")
    rep.metric("hand_distance_dev_executed", dev_exec, "m", note="same, simulated hands")
    rep.metric("tracking_rms", float(np.sqrt(np.mean(track[np.repeat(moving, 2)] ** 2))), "m", note="simulated vs planned hands")
    rep.metric("tracking_max", float(track.max()), "m")
    rep.metric("peak_velocity_left", float(vl_p.max()), "m/s", note="planned (imitation: %.3f)" % vl_i.max())
    rep.metric("peak_acceleration_left", float(al_p.max()), "m/s^2", note="planned (imitation: %.3f)" % al_i.max())
    rep.metric("peak_velocity_right", float(vr_p.max()), "m/s", note="planned")
    rep.metric("duration", float(t[-1]), "s")

    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.4))
    ax.plot(t, d_imi, "--", color="gray", label="imitation run (planned)")
    ax.plot(t, d_plan, label=f"{run} run (planned)")
    ax.plot(t, d_exec, ":", label=f"{run} run (simulated)")
    for ph, col in ((1, "tab:blue"), (2, "tab:green")):
        m = phase == ph
        if m.any():
            ax.axvspan(t[m][0], t[m][-1], color=col, alpha=0.1, label="bin carried" if ph == 1 else "bag held")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("|p_left - p_right| [m]")
    ax.legend(fontsize=8, ncol=2)
    rep.figure(fig, "hand_distance.png", "Distance between both hands (cf. thesis Fig. 2.26)")

    fig, axs = plt.subplots(2, 2, figsize=(10, 5.5), sharex=True)
    for col, (name, pt, pi, pm) in enumerate((("left", lt, li, lm), ("right", rt, ri, rm))):
        v_p, a_p = derivatives(t, pt)
        v_i, a_i = derivatives(t, pi)
        v_m, a_m = derivatives(t, pm)
        axs[0, col].plot(t, v_i, "--", color="gray", label="imitation")
        axs[0, col].plot(t, v_p, label=run)
        axs[0, col].plot(t, v_m, ":", alpha=0.7, label=f"{run}, simulated")
        axs[1, col].plot(t, a_i, "--", color="gray")
        axs[1, col].plot(t, a_p)
        axs[1, col].set_xlabel("time [s]")
        axs[0, col].set_title(f"{name} hand")
    axs[0, 0].set_ylabel("velocity [m/s]")
    axs[1, 0].set_ylabel("acceleration [m/s²]")
    axs[0, 0].legend(fontsize=8)
    rep.figure(fig, "ee_velocity_acceleration.png", "EE velocity and acceleration of both hands, planned (cf. thesis Fig. 2.25)")

    fig, axs = plt.subplots(1, 2, figsize=(10, 3.4))
    axs[0].plot(t, pelvis[:, 2])
    axs[0].set_ylabel("pelvis height [m]")
    axs[0].set_xlabel("time [s]")
    axs[1].plot(t, margins * 100)
    axs[1].axhline(0, color="k", lw=0.8)
    axs[1].set_ylabel("COM margin to support edge [cm]")
    axs[1].set_xlabel("time [s]")
    rep.figure(fig, "balance.png", "Balance: base height and COM margin inside the support polygon")

    fig, axs = plt.subplots(1, 2, figsize=(10, 3.6))
    for ax, (i, j, lab) in zip(axs, ((1, 2, "y"), (0, 2, "x"))):
        ax.plot(li[:, i], li[:, j], "--", color="gray", label="left, imitation")
        ax.plot(lt[:, i], lt[:, j], label=f"left, {run}")
        ax.plot(rt[:, i], rt[:, j], label=f"right, {run}")
        bc = np.array(par.get("book_center", [0.40, 0.21, 0.735]))
        ax.add_patch(plt.Rectangle((bc[i] - book_half[i], bc[j] - book_half[j]), 2 * book_half[i], 2 * book_half[j], color="gold", alpha=0.8, label="book"))
        ax.set_xlabel(f"{lab} [m]")
        ax.set_ylabel("z [m]")
        ax.set_aspect("equal")
    axs[0].legend(fontsize=7)
    rep.figure(fig, "hand_paths.png", "Hand paths, side and front views (cf. thesis Fig. 2.24); the book in gold")

    rep.section("Run", f"mode = {run}; bag raised by {par.get('bag_raise', 0.40) if adapted else 0.0} m, "
                f"book {'on' if adapted else 'off'} the table. Object physics is simplified (mocap objects "
                "follow the measured hands while grasped); the robot's motion and balance are simulated.")
    rep.write(headline=["fell", "min_base_height", "com_margin_min", "bin_book_clearance",
                        "hand_distance_dev_planned", "tracking_rms"])


if __name__ == "__main__":
    main()
