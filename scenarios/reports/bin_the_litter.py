"""Report of `bin_the_litter` (thesis Sec. 2.10.2): grasps, load, balance, clearance to the
book, where the bin and the bag end, hand distance, EE kinematics.

Reads `bin_litter.csv` (100 Hz) and `frames.csv` (the MuJoCo state every 100 ms) and computes
every metric from the *simulated* scene (MuJoCo), each beside the planned value where the plan
has one:

- grasps (`robot.<weld>.active`, `robot.<weld>.distance`: the MuJoCo unit closes a weld only
  with the hand site within 5 mm of the grip site): when each closed, the hand-grip distance
  at the last sample before it closed, against the planned grasp instant (`planner.phase`);
- the load the robot carries: the wrist force sensors (`robot.l_wrist_force`,
  `robot.r_wrist_force`: hand + load, N) while an object is held, against its weight m g;
- balance: pelvis height (fell: below 0.55 m), the COM's margin inside the support polygon
  (convex hull of both sole boxes, 0.224 x 0.130 m, at the measured sole poses) for the
  robot's COM (`robot.com`, hrp4.xml's subtree sensor) and for the robot plus the load it
  holds (bin / bag COM from their recorded poses and the model's inertials), feet drift;
- the bin's clearance to the book: MuJoCo's smallest signed distance between their geoms
  (`robot.distances[0]`, mj_geomDistance) and the contacts between them
  (`robot.distance_contacts[0]`), against the planned box clearance;
- where things end: the bin's final pose on the table (height, tilt, offset from where the
  plan puts it down), the bag inside the bin (`robot.garbage_bag.pos` in the bin's frame),
  the book's displacement;
- the hands: distance between them while the bag is held (Fig. 2.26), tracking error, planned
  EE velocity and acceleration (Fig. 2.25; the planner's own peak before/after its smoothing).
"""

from __future__ import annotations

import math

import numpy as np

from _report import Report, load_csv, parse_args, system_toml, unit_parameters

SOLE_HALF = (0.112, 0.065)
G = 9.81
#: the grasps of the scene and the object each one holds
WELDS = {"bin_grasp": "bin", "bag_grasp_l": "garbage_bag", "bag_grasp_r": "garbage_bag"}
#: the bin's inner box in its frame (origin at the bottom centre): walls 5 mm, 0.16 m high
BIN_INNER = (0.08, 0.08, 0.01, 0.16)


def vec(rec: dict, name: str, n: int = 3) -> np.ndarray:
    return np.stack([rec[f"{name}[{k}]"] for k in range(n)], axis=1)


def scalar(rec: dict, name: str) -> np.ndarray:
    """A scalar or one-element variable."""
    return rec[name] if name in rec else rec[f"{name}[0]"]


def yaw(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q.T
    return np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def tilt_deg(q: np.ndarray) -> np.ndarray:
    """Angle between a body's z axis and the world's (deg), q (n, 4) w x y z."""
    w, x, y, z = q.T
    return np.degrees(np.arccos(np.clip(1 - 2 * (x * x + y * y), -1.0, 1.0)))


def rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotates v (3,) by each quaternion of q (n, 4)."""
    w, x, y, z = q.T
    r = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], -2)
    return r @ v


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


def inertials(model_path) -> dict[str, tuple[float, np.ndarray]]:
    """Mass and COM (in the body's frame) of the bin (with its hook) and the bag, and the
    robot's mass, from the MJCF."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(model_path))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    out = {}
    for b in ("bin", "garbage_bag", "pelvis"):
        i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, b)
        r = d.xmat[i].reshape(3, 3)
        out[b] = (float(m.body_subtreemass[i]), r.T @ (d.subtree_com[i] - d.xpos[i]))
    return out


def grasp(t: np.ndarray, active: np.ndarray, dist: np.ndarray) -> dict:
    """When a weld first closed and the hand-grip distance at the last sample before."""
    on = np.nonzero(active > 0.5)[0]
    if not len(on):
        return {"achieved": False, "time": float("nan"), "distance": float("nan"), "release": float("nan"),
                "min_distance": float(dist.min())}
    i = int(on[0])
    return {"achieved": True, "time": float(t[i]), "distance": float(dist[max(i - 1, 0)]),
            "release": float(t[on[-1]] + (t[1] - t[0])), "min_distance": float(dist.min())}


def main() -> None:
    args = parse_args()
    system = system_toml(args.system)
    par = unit_parameters(system, "planner")
    robot_par = unit_parameters(system, "robot")
    rec = load_csv(args.out / "bin_litter.csv")
    t = rec["time"]
    dt = float(t[1] - t[0])
    phase = rec["planner.phase"]
    lt, rt = vec(rec, "planner.l_target"), vec(rec, "planner.r_target")
    li, ri = vec(rec, "planner.l_imitation"), vec(rec, "planner.r_imitation")
    lm, rm = vec(rec, "robot.l_hand.pos"), vec(rec, "robot.r_hand.pos")
    pelvis = vec(rec, "robot.pelvis.pos")
    com = vec(rec, "robot.com")
    ls, rs = vec(rec, "robot.l_sole.pos"), vec(rec, "robot.r_sole.pos")
    lq, rq = vec(rec, "robot.l_sole.quat", 4), vec(rec, "robot.r_sole.quat", 4)
    bin_p, bin_q = vec(rec, "robot.bin.pos"), vec(rec, "robot.bin.quat", 4)
    bag_p, bag_q = vec(rec, "robot.garbage_bag.pos"), vec(rec, "robot.garbage_bag.quat", 4)
    book_p = vec(rec, "robot.book.pos")
    fl = np.linalg.norm(vec(rec, "robot.l_wrist_force"), axis=1)
    fr = np.linalg.norm(vec(rec, "robot.r_wrist_force"), axis=1)
    dist = vec(rec, "robot.distances")
    contacts = vec(rec, "robot.distance_contacts")
    planned_clearance = (float(rec["planner.planned_clearance[0]"][0]), float(rec["planner.planned_clearance[1]"][0]))
    peak_acc = [float(rec[f"planner.planned_peak_acceleration[{k}]"][0]) for k in range(4)]
    # the run's mode from the data (--set planner.mode does not change the system file)
    adapted = not np.allclose(lt, li)
    run = "adaptation" if adapted else "imitation"
    model = args.system.parent / robot_par["model"] if not str(robot_par["model"]).startswith("/") else robot_par["model"]
    inert = inertials(model)
    m_robot = inert["pelvis"][0]

    # grasps: planned instants from the plan's phases, MuJoCo's from the welds
    def onset(ph):
        i = np.nonzero(phase == ph)[0]
        return (float(t[i[0]]), float(t[i[-1]] + dt)) if len(i) else (float("nan"), float("nan"))

    plan_bin, plan_bag = onset(1), onset(2)
    g = {w: grasp(t, scalar(rec, f"robot.{w}.active"), scalar(rec, f"robot.{w}.distance")) for w in WELDS}
    held = {w: scalar(rec, f"robot.{w}.active") > 0.5 for w in WELDS}
    bag_held = held["bag_grasp_l"] & held["bag_grasp_r"]
    achieved = all(x["achieved"] for x in g.values())

    # the load at the wrists: median |F| while held (transients of closing skipped) minus at rest
    rest = (t > 0.2) & (t < 1.0)
    settle = int(round(0.3 / dt))

    def steady(mask):
        m = mask.copy()
        on = np.nonzero(mask)[0]
        if len(on):
            m[on[0]:on[0] + settle] = False
        return m

    bin_steady = steady(held["bin_grasp"])
    bag_steady = steady(bag_held)
    bin_load = float(np.median(fl[bin_steady]) - np.median(fl[rest])) if bin_steady.any() else float("nan")
    bag_load = float(np.median(fl[bag_steady] + fr[bag_steady]) - np.median(fl[rest] + fr[rest])) if bag_steady.any() else float("nan")

    # balance: robot alone and robot + the load it holds
    ly, ry = yaw(lq), yaw(rq)
    polys = [hull(np.vstack([sole_corners(ls[k], ly[k]), sole_corners(rs[k], ry[k])])) for k in range(len(t))]
    margins = np.array([margin(polys[k], com[k, :2]) for k in range(len(t))])
    m_bin, c_bin = inert["bin"]
    m_bag, c_bag = inert["garbage_bag"]
    bin_com = bin_p + rotate(bin_q, c_bin)
    bag_com = bag_p + rotate(bag_q, c_bag)
    wb, wg = held["bin_grasp"] * m_bin, (held["bag_grasp_l"] | held["bag_grasp_r"]) * m_bag
    loaded = (m_robot * com + wb[:, None] * bin_com + wg[:, None] * bag_com) / (m_robot + wb + wg)[:, None]
    margins_loaded = np.array([margin(polys[k], loaded[k, :2]) for k in range(len(t))])
    carrying = (wb + wg) > 0
    base_min = float(pelvis[:, 2].min())
    fell = bool(base_min < 0.55)
    feet_drift = float(max(np.linalg.norm(ls - ls[0], axis=1).max(), np.linalg.norm(rs - rs[0], axis=1).max()))

    # the book: MuJoCo distance and contacts; the planned box clearance
    clear_bin = float(dist[:, 0].min())
    contact_samples = int((contacts[:, 0] > 0).sum())
    book_moved = float(np.linalg.norm(book_p - book_p[0], axis=1).max())

    # where the bin and the bag end
    handle_table = np.array(par.get("handle_table", [0.42, 0.0, 1.00]))
    grip_in_bin = np.array([-0.085, 0.0, 0.28])  # scene_bin_litter.xml: site bin_grip
    planned_place = handle_table - grip_in_bin  # bin origin when set down level at the release point
    table_z = 0.72
    bin_final_z = float(bin_p[-1, 2] - table_z)
    bin_final_tilt = float(tilt_deg(bin_q[-1:])[0])
    bin_final_offset = float(np.linalg.norm(bin_p[-1, :2] - planned_place[:2]))
    bin_on_table = bool(abs(bin_final_z) < 0.005 and bin_final_tilt < 5.0)
    release = g["bin_grasp"]["release"]
    after = t >= release if math.isfinite(release) else np.zeros_like(t, dtype=bool)
    bin_drop = float(bin_p[after, 2][0] - bin_p[-1, 2]) if after.any() else float("nan")
    # bag in the bin's frame
    wq = bin_q[-1:]
    inv = np.array([[wq[0, 0], -wq[0, 1], -wq[0, 2], -wq[0, 3]]])
    bag_in = rotate(inv, bag_p[-1] - bin_p[-1])[0]
    bag_in_bin = bool(abs(bag_in[0]) < BIN_INNER[0] and abs(bag_in[1]) < BIN_INNER[1] and BIN_INNER[2] < bag_in[2] < BIN_INNER[3])

    # hand distance (Fig. 2.26)
    d_exec, d_plan, d_imi = (np.linalg.norm(a - b, axis=1) for a, b in ((lm, rm), (lt, rt), (li, ri)))
    hold = phase == 2
    dev_plan = float(np.abs(d_plan[hold] - d_imi[hold]).max()) if hold.any() else float("nan")
    rel_plan = float(np.linalg.norm((lt - rt)[hold] - (li - ri)[hold], axis=1).max()) if hold.any() else float("nan")
    dev_exec = float(np.abs(d_exec[hold] - d_imi[hold]).max()) if hold.any() else float("nan")

    # EE kinematics (Fig. 2.25)
    vl_p, al_p = derivatives(t, lt)
    vr_p, ar_p = derivatives(t, rt)
    vl_i, al_i = derivatives(t, li)
    track = np.linalg.norm(np.vstack([lm - lt, rm - rt]), axis=1)
    moving = t > float(par.get("delay", 1.0))

    rep = Report(args.out, f"bin_the_litter ({run} run): HRP-4-class humanoid, MuJoCo")
    rep.metric("grasp_achieved", achieved, thesis="yes", note="all three welds closed (hand within 5 mm of its grip, in MuJoCo)")
    rep.metric("bin_grasp_time", g["bin_grasp"]["time"], "s", note=f"weld bin_grasp closed; planned grasp {plan_bin[0]:.2f} s (requested {float(par.get('grasp_lead', 0.2)):g} s before)")
    rep.metric("bin_grasp_distance", g["bin_grasp"]["distance"], "m", note="hand site to bin_grip at the last sample before closing")
    for side in ("l", "r"):
        w = f"bag_grasp_{side}"
        rep.metric(f"{w}_time", g[w]["time"], "s", note=f"planned grasp {plan_bag[0]:.2f} s")
        rep.metric(f"{w}_distance", g[w]["distance"], "m", note=f"{'left' if side == 'l' else 'right'} hand site to its grip before closing")
    rep.metric("bin_load_wrist", bin_load, "N", note=f"|F| at the left wrist while holding the bin minus at rest; m g = {m_bin * G:.2f} N")
    rep.metric("bag_load_wrists", bag_load, "N", note=f"sum of both wrists while holding the bag minus at rest; m g = {m_bag * G:.2f} N")
    rep.metric("fell", fell, thesis="no", note="pelvis below 0.55 m at any time")
    rep.metric("min_base_height", base_min, "m", note=f"pelvis; {pelvis[0, 2]:.3f} m at the start")
    rep.metric("com_margin_min", float(margins.min()), "m", thesis="inside", note="robot's COM to the support-polygon edge, > 0 inside")
    rep.metric("com_margin_min_loaded", float(margins_loaded.min()), "m", thesis="inside", note="COM of robot + held load")
    rep.metric("com_margin_min_while_carrying", float(margins_loaded[carrying].min()) if carrying.any() else float("nan"), "m", note="same, only while something is held")
    rep.metric("com_inside_fraction", float((margins_loaded > 0).mean()), note="of all samples, with the load")
    rep.metric("feet_drift_max", feet_drift, "m", note="sole displacement from the start")
    rep.metric("bin_book_clearance", clear_bin, "m", thesis="avoided" if adapted else None,
               note=f"MuJoCo signed distance bin-book (mj_geomDistance); planned box clearance {planned_clearance[1 if adapted else 0]:.3f} m")
    rep.metric("bin_book_clearance_planned", planned_clearance[1 if adapted else 0], "m", note="planned: hand path + the hanging bin's box vs the book's box")
    rep.metric("bin_book_contact_samples", contact_samples, thesis=0 if adapted else None, note="samples with a bin-book contact (MuJoCo contact list)")
    rep.metric("book_moved", book_moved, "m", note="largest displacement of the book")
    rep.metric("bin_final_height", bin_final_z, "m", note="bin bottom above the table top at the end")
    rep.metric("bin_final_tilt", bin_final_tilt, "deg", note="bin's axis to the vertical at the end")
    rep.metric("bin_final_offset", bin_final_offset, "m", note=f"horizontal, from the planned place ({planned_place[0]:.3f}, {planned_place[1]:.3f})")
    rep.metric("bin_on_table", bin_on_table, thesis="yes", note="within 5 mm of the table top, tilt < 5 deg")
    rep.metric("bin_drop_after_release", bin_drop, "m", note="height the released bin still lost under gravity")
    rep.metric("bag_in_bin", bag_in_bin, thesis="yes", note=f"bag centre in the bin's frame {np.round(bag_in, 3).tolist()} m")
    rep.metric("hand_distance_dev_planned", dev_plan, "m", thesis="identical", note="| |l-r| - |l-r|_imitation | while the bag is held, planned")
    rep.metric("hand_offset_dev_planned", rel_plan, "m", thesis="identical", note="| (l-r) - (l-r)_imitation | while held, planned")
    rep.metric("hand_distance_dev_executed", dev_exec, "m", note="same, simulated hands")
    rep.metric("tracking_rms", float(np.sqrt(np.mean(track[np.repeat(moving, 2)] ** 2))), "m", note="simulated vs planned hands")
    rep.metric("tracking_max", float(track.max()), "m")
    rep.metric("peak_velocity_left", float(vl_p.max()), "m/s", note="planned (imitation: %.3f)" % vl_i.max())
    rep.metric("peak_velocity_right", float(vr_p.max()), "m/s", note="planned")
    rep.metric("peak_acceleration_left", float(al_p.max()), "m/s^2", thesis="continuous", note="planned, 100 Hz (imitation: %.3f)" % al_i.max())
    rep.metric("peak_acceleration_right", float(ar_p.max()), "m/s^2", thesis="continuous", note="planned, 100 Hz")
    rep.metric("plan_peak_acceleration_unsmoothed", max(peak_acc[0], peak_acc[1]), "m/s^2", note="the plan at 200 Hz before the smoothing pass (both hands)")
    rep.metric("plan_peak_acceleration_smoothed", max(peak_acc[2], peak_acc[3]), "m/s^2", note="after it")
    rep.metric("duration", float(t[-1]), "s")

    rows = [
        ("grasp achieved (bin; bag left, right)", " / ".join("yes" if g[w]["achieved"] else "**no**" for w in WELDS), "yes", "yes"),
        ("bin grasp: time, hand-grip distance", f"{g['bin_grasp']['time']:.2f} s, {g['bin_grasp']['distance'] * 1e3:.1f} mm", f"{plan_bin[0]:.2f} s, 0", "—"),
        ("bag grasp: time left / right, distance", f"{g['bag_grasp_l']['time']:.2f} / {g['bag_grasp_r']['time']:.2f} s, "
         f"{g['bag_grasp_l']['distance'] * 1e3:.1f} / {g['bag_grasp_r']['distance'] * 1e3:.1f} mm", f"{plan_bag[0]:.2f} s, 0", "—"),
        ("load at the wrists: bin / bag", f"{bin_load:.2f} / {bag_load:.2f} N", f"m g = {m_bin * G:.2f} / {m_bag * G:.2f} N", "—"),
        ("fell", "yes" if fell else "no", "—", "no"),
        ("COM margin, robot + load, min", f"{margins_loaded.min():.3f} m", "—", "inside"),
        ("bin-book clearance", f"{clear_bin:.3f} m", f"{planned_clearance[1 if adapted else 0]:.3f} m", "avoided" if adapted else "—"),
        ("bin-book contacts (samples)", str(contact_samples), "0" if adapted else "(book ignored)", "0" if adapted else "—"),
        ("bin on the table: height, tilt, offset", f"{bin_final_z * 1e3:.1f} mm, {bin_final_tilt:.1f} deg, {bin_final_offset * 1e3:.0f} mm", "0, 0, 0", "placed"),
        ("bag in the bin", "yes" if bag_in_bin else "**no**", "yes", "yes"),
        ("hand offset while holding the bag vs imitation", f"{dev_exec * 1e3:.1f} mm (simulated)", f"{rel_plan:.1e} m", "identical"),
        ("peak EE acceleration, left (100 Hz)", "—", f"{al_p.max():.2f} m/s² (unsmoothed plan: {max(peak_acc[0], peak_acc[1]):.1f} at 200 Hz)", "continuous"),
    ]
    rep.section("MuJoCo, plan, thesis", "\n".join(
        ["| metric | MuJoCo | planned | thesis |", "|---|---|---|---|"] + [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]))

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

    fig, axs = plt.subplots(1, 3, figsize=(13, 3.4))
    axs[0].plot(t, pelvis[:, 2])
    axs[0].set_ylabel("pelvis height [m]")
    axs[1].plot(t, margins * 100, label="robot")
    axs[1].plot(t, margins_loaded * 100, "--", label="robot + load")
    axs[1].axhline(0, color="k", lw=0.8)
    axs[1].set_ylabel("COM margin to support edge [cm]")
    axs[1].legend(fontsize=8)
    axs[2].plot(t, fl, label="left wrist")
    axs[2].plot(t, fr, label="right wrist")
    axs[2].set_ylabel("|F| at the wrist [N]")
    axs[2].legend(fontsize=8)
    for ax in axs:
        ax.set_xlabel("time [s]")
    rep.figure(fig, "balance.png", "Balance (base height, COM margin with and without the load) and the wrists' load")

    fig, ax = plt.subplots(figsize=(8, 3.0))
    ax.plot(t, dist[:, 0] * 100, label="bin-book signed distance (MuJoCo)")
    ax.axhline(0, color="k", lw=0.8)
    for w, col in (("bin_grasp", "tab:blue"), ("bag_grasp_l", "tab:green")):
        m = held[w]
        if m.any():
            ax.axvspan(t[m][0], t[m][-1], color=col, alpha=0.1, label="bin held" if w == "bin_grasp" else "bag held")
    ax.set_ylim(-1, 15)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("[cm]")
    ax.legend(fontsize=8)
    rep.figure(fig, "clearance.png", "The bin's clearance to the book in MuJoCo (capped at 0.5 m)")

    fig, axs = plt.subplots(1, 2, figsize=(10, 3.6))
    book_half = np.array(par.get("book_half", [0.07, 0.07, 0.015]))
    bc = np.array(par.get("book_center", [0.40, 0.23, 0.735]))
    for ax, (i, j, lab) in zip(axs, ((1, 2, "y"), (0, 2, "x"))):
        ax.plot(li[:, i], li[:, j], "--", color="gray", label="left, imitation")
        ax.plot(lt[:, i], lt[:, j], label=f"left, {run}")
        ax.plot(rt[:, i], rt[:, j], label=f"right, {run}")
        ax.plot(lm[:, i], lm[:, j], ":", color="k", lw=0.8, label="left, simulated")
        ax.add_patch(plt.Rectangle((bc[i] - book_half[i], bc[j] - book_half[j]), 2 * book_half[i], 2 * book_half[j], color="gold", alpha=0.8, label="book"))
        ax.set_xlabel(f"{lab} [m]")
        ax.set_ylabel("z [m]")
        ax.set_aspect("equal")
    axs[0].legend(fontsize=7)
    rep.figure(fig, "hand_paths.png", "Hand paths, side and front views (cf. thesis Fig. 2.24); the book in gold")

    frames(rep, args, model, t, plan_bin, plan_bag)

    rep.section("Run", f"mode = {run}; bag raised by {par.get('bag_raise', 0.40) if adapted else 0.0} m, book on the table. "
                "The bin (hooked by its handle), the bag and the book are dynamic MuJoCo bodies; grasps are welds that "
                "close only with the hand within 5 mm of the grip.")
    rep.write(headline=["grasp_achieved", "fell", "com_margin_min_loaded", "bin_book_clearance", "bin_book_contact_samples",
                        "bin_on_table", "bag_in_bin", "tracking_rms"])


def frames(rep: Report, args, model, t, plan_bin, plan_bag) -> None:
    """A contact sheet re-rendered from the recorded MuJoCo state (`frames.csv`): the grasps,
    the carry over the book, the release and the bag emptied into the bin."""
    try:
        from _render import Strip, qpos_columns, render_sheet

        rec = load_csv(args.out / "frames.csv")
        qpos = qpos_columns(rec, "robot.qpos")
        mpos, mquat = qpos_columns(rec, "robot.mocap_pos"), qpos_columns(rec, "robot.mocap_quat")
    except (OSError, ValueError, KeyError, ImportError) as e:
        rep.section("Rendered frames", f"Rendering skipped: {e}")
        return
    camera = {"lookat": [0.3, 0.05, 0.85], "distance": 2.0, "azimuth": 200.0, "elevation": -20.0}
    render_sheet(rep, Strip(model, rec["time"], qpos, label="", mocap_pos=mpos, mocap_quat=mquat), name="frames.png",
                 count=8, start=plan_bin[0] - 0.5, stop=min(float(rec["time"][-1]), plan_bag[1] + 1.5), columns=4,
                 width=320, height=240, camera=camera,
                 caption="The run re-rendered from the recorded MuJoCo state: bin grasped, carried over the book, set down; "
                         "bag grasped, emptied into the bin")


if __name__ == "__main__":
    main()
