"""Report of `volleyball` (thesis Sec. 2.10.1, App. A): return rate, replanning times, Fig. 2.21/2.22.

Reads `table.csv` (MuJoCo side, every 2 ms) and `planner.csv` (planner and tracker, every
1 ms). A throw is the interval from one launch to the next. It is *returned* when, after the
plate first touched the puck, the puck crosses the net line x = -0.4 above the net (y > net
top + puck radius) without touching the net, and then comes down to y = 0 (the landing line a
puck radius above the lower rail) in the far field (x < -0.4 - puck radius). The replanning
time is the planner's own measurement of each (re)plan (`planner.replan_us`, wall clock).
"""

from __future__ import annotations

import numpy as np

from _render import Strip, qpos_columns, render_sheet
from _report import Report, load_csv, parse_args, system_toml, unit_parameters

X_NET, NET_TOP, PUCK_R, Y_LAND = -0.4, 0.20, 0.032, 0.0
REASONS = {1: "no crossing", 2: "too late", 3: "no approach", 4: "no outgoing parabola",
           5: "plate too fast", 6: "kinematics", 7: "boundary"}


def col(rec: dict, name: str, n: int) -> np.ndarray:
    return np.column_stack([rec[f"{name}[{i}]"] for i in range(n)])


def throws(table: dict) -> list[tuple[int, float, float, bool]]:
    """(id, start, end, reachable) of each launch."""
    t, tid = table["time"], table["table.throw[0]"]
    starts = np.flatnonzero(np.diff(tid, prepend=0.0) > 0)
    out = []
    for j, i in enumerate(starts):
        end = t[starts[j + 1]] if j + 1 < len(starts) else t[-1] + 1e-9
        out.append((int(tid[i]), float(t[i]), float(end), bool(table["table.throw[5]"][i] > 0.5)))
    return out


def judge(table: dict, t0: float, t1: float) -> dict:
    """Outcome of one throw from the puck's recorded flight."""
    t = table["time"]
    w = (t >= t0) & (t < t1)
    tt, xy = t[w], col(table, "table.puck_xy", 2)[w]
    plate, net = table["table.contacts[0]"][w] > 0.5, table["table.contacts[1]"][w] > 0.5
    out = {"touched": bool(plate.any()), "returned": False, "t_contact": None, "net": False}
    if not plate.any():
        return out
    k = int(np.argmax(plate))
    out["t_contact"] = float(tt[k])
    out["net"] = bool(net[k:].any())
    cross = np.flatnonzero(xy[k:, 0] < X_NET)
    if out["net"] or cross.size == 0:
        return out
    c = k + int(cross[0])
    if xy[c, 1] <= NET_TOP + PUCK_R:
        return out
    land = np.flatnonzero(xy[c:, 1] <= Y_LAND)
    if land.size:
        out["returned"] = bool(xy[c + int(land[0]), 0] < X_NET - PUCK_R)
    return out


def interp_cross(tt: np.ndarray, a: np.ndarray, b: np.ndarray, level: float) -> tuple[float, float] | None:
    """(time, b) where `a` first falls through `level` (linear between samples), or None."""
    k = np.flatnonzero((a[:-1] > level) & (a[1:] <= level))
    if not k.size:
        return None
    i = int(k[0])
    f = (a[i] - level) / (a[i] - a[i + 1])
    return float(tt[i] + f * (tt[i + 1] - tt[i])), float(b[i] + f * (b[i + 1] - b[i]))


def measured(table: dict, plan: dict, r: dict) -> dict:
    """Per throw, from the MuJoCo recording (`table.*`) and, beside it, the plan (`planner.*`)."""
    t, pt = table["time"], plan["time"]
    w = (t >= r["t0"]) & (t < r["t1"])
    wp = (pt >= r["t0"]) & (pt < r["t1"])
    tt, xy, vxy = t[w], col(table, "table.puck_xy", 2)[w], col(table, "table.puck_vxy", 2)[w]
    ee, q, force = col(table, "table.p3_ee.pos", 3)[w][:, :2], col(table, "table.q", 3)[w], col(table, "table.force", 3)[w]
    out: dict = {}
    reach = np.flatnonzero(wp & (plan["planner.phase"] >= 2))
    if r["planned"] and reach.size:
        t_start = float(pt[reach[0]])
        before = np.flatnonzero(wp & (plan["planner.phase"] == 2))
        h = col(plan, "planner.hit", 9)[before[-1] if before.size else reach[0]]
        motion = wp & (plan["planner.phase"] >= 2)
        out.update(plan_hit_time=h[1] - r["t0"], plan_reach=h[1] - t_start, plan_puck=h[2:4], plan_plate_speed=float(np.hypot(h[5], h[6])),
                   plan_acc=float(h[8]), plan_joint_speed=float(np.abs(col(plan, "planner.qd_des", 3)[motion]).max()), t_start=t_start)
    if r["t_contact"] is not None and tt.size > 3:
        k = int(np.searchsorted(tt, r["t_contact"]))
        v_ee = np.gradient(ee, tt, axis=0)
        out.update(hit_time=r["t_contact"] - r["t0"], puck=xy[k], plate_speed=float(np.hypot(*v_ee[max(k - 1, 0)])))
        if "t_start" in out:
            out["reach"] = r["t_contact"] - out["t_start"]
            m = (tt >= out["t_start"]) & (tt < r["t_contact"] - 0.004)
            if m.sum() > 10:
                # plate acceleration: velocity smoothed over 5 samples (10 ms), differentiated again
                vs = np.stack([np.convolve(v_ee[:, j], np.ones(5) / 5, mode="same") for j in range(2)], axis=1)
                acc = np.hypot(*np.gradient(vs, tt, axis=0).T)
                out["acc"] = float(acc[m][3:-3].max()) if m.sum() > 16 else float("nan")
            mm = tt >= out["t_start"]
            out["joint_speed"] = float(np.abs(np.gradient(q, tt, axis=0))[mm].max())
            out["torque"] = np.abs(force[mm]).max(axis=0)
        after = tt > r["t_contact"] + 0.01
        if after.any():
            out["puck_speed_out"] = float(np.hypot(*vxy[np.argmax(after)]))
        c = interp_cross(tt[k:], xy[k:, 0], xy[k:, 1], X_NET)
        if c is not None:
            out["net_y"] = c[1]
            land = interp_cross(tt[k:], xy[k:, 1], xy[k:, 0], Y_LAND)
            if land is not None and land[0] > c[0]:
                out["land_x"] = land[1]
    return out


def stat(rows: list, key: str, f=np.mean) -> float:
    v = [np.linalg.norm(r[key]) if np.ndim(r[key]) else r[key] for r in rows if key in r and r[key] is not None]
    v = [x for x in v if np.isfinite(x)]
    return float(f(v)) if v else float("nan")


def main() -> None:
    args = parse_args()
    sysfile = system_toml(args.system)
    table = load_csv(args.out / "table.csv")
    plan = load_csv(args.out / "planner.csv")
    pp = unit_parameters(sysfile, "planner")
    tp = unit_parameters(sysfile, "table")
    waypoints = pp.get("waypoints", [-0.40, 0.34, -0.80, 0.0])

    pt = plan["time"]
    plans, no_hits = plan["planner.plans"], plan["planner.no_hits"]
    rows = []
    for tid, t0, t1, reachable in throws(table):
        w = (pt >= t0) & (pt < t1)
        planned = bool(np.diff(plans[w]).sum() > 0) if w.sum() > 1 else False
        refused = bool(np.diff(no_hits[w]).sum() > 0) if w.sum() > 1 else False
        reason = int(plan["planner.no_hit_reason"][w][-1]) if refused else 0
        rows.append({"id": tid, "t0": t0, "t1": t1, "reachable": reachable, "planned": planned,
                     "refused": refused, "reason": reason, **judge(table, t0, t1)})
    for r in rows:
        r.update(measured(table, plan, r))
    n = len(rows)
    reach = [r for r in rows if r["reachable"]]
    returned = sum(r["returned"] for r in rows)
    ret_reach = sum(r["returned"] for r in reach)
    refused = sum(r["refused"] for r in rows)
    planned = sum(r["planned"] for r in rows)
    hits = [r for r in rows if r["planned"] and r["t_contact"] is not None]
    back = [r for r in rows if r["returned"]]
    for r in hits:
        r["hit_time_err"] = abs(r["hit_time"] - r["plan_hit_time"]) if "plan_hit_time" in r else None
        r["hit_point_err"] = float(np.linalg.norm(r["puck"] - r["plan_puck"])) if "plan_puck" in r else None

    # replanning times: one sample per (re)plan, read where the counter steps
    step = np.flatnonzero(np.diff(plan["planner.replans"], prepend=0.0) > 0)
    us = plan["planner.replan_us"][step]
    q = (lambda p: float(np.percentile(us, p))) if us.size else (lambda p: float("nan"))

    rep = Report(args.out, "volleyball: planar 3-DOF arm bats the puck over the net")
    rep.metric("throws", n, note="launches recorded (table.throw)")
    rep.metric("reachable", len(reach), note="throws the arm can meet in time (table.throw[5]: ArmReach, independent of the planner)")
    rep.metric("return_rate", returned / n if n else float("nan"), thesis="works reliably (no rate given)",
               note="returned / all throws (MuJoCo: table.puck_xy, table.contacts)")
    rep.metric("return_rate_reachable", ret_reach / len(reach) if reach else float("nan"),
               note=f"returned / {len(reach)} reachable throws")
    rep.metric("planned_rate", planned / n if n else float("nan"), note="throws the planner planned a hit for (planner.plans) / all")
    rep.metric("planned_rate_reachable", sum(r["planned"] for r in reach) / len(reach) if reach else float("nan"),
               note="planned / reachable")
    rep.metric("no_hits", refused, note="throws the planner refused (counted, no crash)")
    rep.metric("no_hits_reachable", sum(r["refused"] for r in reach), note="of them reachable")
    rep.metric("touched", sum(r["touched"] for r in rows), note="throws the plate touched (table.contacts[0])")
    rep.metric("returned_of_planned", sum(r["returned"] for r in rows if r["planned"]) / planned if planned else float("nan"),
               note="MuJoCo outcome of the planned hits")
    # MuJoCo beside plan, over the planned hits that touched
    rep.metric("hit_time", stat(hits, "hit_time"), "s", note="launch to first plate contact, MuJoCo (table.contacts[0]), mean")
    rep.metric("hit_time_plan", stat(hits, "plan_hit_time"), "s", note="launch to the planned hit (planner.hit[1]), mean")
    rep.metric("hit_time_error", stat(hits, "hit_time_err"), "s", note="mean |MuJoCo - planned| hit time")
    rep.metric("hit_point_error", stat(hits, "hit_point_err"), "m", note="mean |puck at contact (table.puck_xy) - planned hit point (planner.hit[2:4])|")
    rep.metric("reach_time", stat(hits, "reach"), "s", thesis="0.35 (Fig. 2.21: 0.381)", note="motion start (planner.phase -> 2) to contact, MuJoCo, mean")
    rep.metric("reach_time_plan", stat(hits, "plan_reach"), "s", thesis="0.35 (Fig. 2.21: 0.381)", note="motion start to the planned hit, mean")
    rep.metric("plate_speed_hit", stat(hits, "plate_speed"), "m/s", note="plate speed at contact, MuJoCo (d/dt table.p3_ee.pos), mean")
    rep.metric("plate_speed_hit_plan", stat(hits, "plan_plate_speed"), "m/s", note="planned plate speed at the hit (planner.hit[5:7]), mean")
    rep.metric("net_height", stat(back, "net_y"), "m", note=f"puck y crossing the net line x = {X_NET}, MuJoCo (table.puck_xy), mean over returned")
    rep.metric("net_height_min", stat(back, "net_y", np.min), "m", note=f"lowest crossing (net top + puck radius {NET_TOP + PUCK_R:.3f} m)")
    rep.metric("net_height_plan", float(waypoints[1]), "m", note="the outgoing parabola's first waypoint (planner waypoints[1])")
    rep.metric("landing_x", stat(back, "land_x"), "m", note="where the returned puck comes down to y = 0, MuJoCo, mean")
    rep.metric("landing_x_plan", float(waypoints[2]), "m", note="the outgoing parabola's second waypoint (planner waypoints[2])")
    rep.metric("max_acceleration", stat(hits, "acc", np.max), "m/s^2", thesis="grows with the deformation (Fig. 2.22)",
               note="largest plate acceleration before contact, MuJoCo (table.p3_ee.pos, 10 ms smoothing)")
    rep.metric("max_acceleration_plan", stat(hits, "plan_acc", np.max), "m/s^2", thesis="grows with the deformation (Fig. 2.22)",
               note="largest planned plate acceleration (planner.hit[8])")
    rep.metric("peak_joint_speed", stat(hits, "joint_speed", np.max), "rad/s", thesis="max 7", note="MuJoCo (d/dt table.q)")
    rep.metric("peak_joint_speed_plan", stat(hits, "plan_joint_speed", np.max), "rad/s", thesis="max 7", note="planned (planner.qd_des)")
    torques = np.array([r["torque"] for r in hits if "torque" in r])
    rep.metric("max_torque_joint1", float(torques[:, 0].max()) if torques.size else float("nan"), "N m",
               note=f"MuJoCo actuator force (table.force), limit {tp.get('forcerange', 30)}")
    rep.metric("replans", int(us.size), note="plans + refinements, each timed inside the unit")
    rep.metric("replan_p50_us", q(50), "us")
    rep.metric("replan_p99_us", q(99), "us", thesis="< 1000 (one 1 ms step)")
    rep.metric("replan_max_us", float(us.max()) if us.size else float("nan"), "us")
    rep.metric("replan_p99_under_1ms", bool(us.size and q(99) < 1000.0))
    rep.metric("ik_failures", int(plan["planner.ik_failures"][-1]), note="plan samples without IK (held)")
    rep.metric("avoidance_rounds_max", int(plan["planner.avoid_iters"].max()), note="hull shifts in one (re)plan")
    reasons: dict = {}
    for r in rows:
        if r["refused"]:
            k = REASONS.get(r["reason"], str(r["reason"]))
            reasons[k] = reasons.get(k, 0) + 1
    missed = [r for r in reach if r["planned"] and not r["returned"]]
    m = {k: v["value"] for k, v in rep.metrics.items()}
    f = lambda x, d=3: "n/a" if x is None or (isinstance(x, float) and not np.isfinite(x)) else f"{x:.{d}f}"  # noqa: E731
    rep.section("Throws", "\n".join([
        f"- {n} throws over the whole human half, {len(reach)} reachable by the arm (ArmReach: workspace, joint speed "
        f"{tp.get('v_max', 7.0)} rad/s, torque-limited acceleration, {tp.get('latency', 0.08) * 1000:.0f} ms tracking latency).",
        f"- returned: {returned} ({ret_reach} of the reachable); planned: {planned}; "
        f"refused: {refused} ({', '.join(f'{k}: {v}' for k, v in sorted(reasons.items())) or 'none'}).",
        f"- planned but not returned: {len(missed)} (touched: {sum(r['touched'] for r in missed)}, "
        f"net: {sum(r['net'] for r in missed)}).",
        f"- impact model: restitution {pp.get('restitution', 0.1)}, stick {pp.get('stick', 0.5)}; waypoints {waypoints}.",
    ]))
    rep.section("MuJoCo beside the plan", "\n".join([
        "| quantity | MuJoCo (recorded) | planned | thesis |", "|---|---|---|---|",
        f"| return rate, all throws | {f(m['return_rate'])} (table.puck_xy, table.contacts) | planned {f(m['planned_rate'])} (planner.plans) | works reliably (no rate) |",
        f"| return rate, reachable throws | {f(m['return_rate_reachable'])} | planned {f(m['planned_rate_reachable'])} | - |",
        f"| launch to hit [s] | {f(m['hit_time'])} (table.contacts[0]) | {f(m['hit_time_plan'])} (planner.hit[1]); mean error {f(m['hit_time_error'], 4)} | - |",
        f"| hit point error [m] | puck at contact (table.puck_xy) | planner.hit[2:4]: mean {f(m['hit_point_error'], 4)} | - |",
        f"| reach time [s] | {f(m['reach_time'])} | {f(m['reach_time_plan'])} | 0.35 (Fig. 2.21: 0.381) |",
        f"| plate speed at the hit [m/s] | {f(m['plate_speed_hit'])} (table.p3_ee.pos) | {f(m['plate_speed_hit_plan'])} (planner.hit[5:7]) | - |",
        f"| net crossing height [m] | {f(m['net_height'])}, lowest {f(m['net_height_min'])} (table.puck_xy) | {f(m['net_height_plan'])} (waypoint) | over the net |",
        f"| landing x [m] | {f(m['landing_x'])} (table.puck_xy) | {f(m['landing_x_plan'])} (waypoint) | in the far field |",
        f"| max plate acceleration [m/s^2] | {f(m['max_acceleration'], 1)} (table.p3_ee.pos) | {f(m['max_acceleration_plan'], 1)} (planner.hit[8]) | grows with the deformation |",
        f"| peak joint speed [rad/s] | {f(m['peak_joint_speed'], 2)} (table.q) | {f(m['peak_joint_speed_plan'], 2)} (planner.qd_des) | max 7 |",
        f"| max joint-1 torque [N m] | {f(m['max_torque_joint1'], 1)} (table.force) | - | - |",
        f"| replanning p99 [us] | - | {f(m['replan_p99_us'], 0)} (planner.replan_us) | within one 1 ms step |",
    ]))

    figures(rep, table, plan, rows, us, args)
    frames(rep, rows, args)
    rep.write(headline=["throws", "reachable", "return_rate", "return_rate_reachable", "planned_rate", "no_hits", "replan_p99_us"])


def figures(rep: Report, table: dict, plan: dict, rows: list, us: np.ndarray, args) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection

    pt = plan["time"]
    pose, vel = col(plan, "planner.pose", 3), col(plan, "planner.pose_vel", 3)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    phase = plan["planner.phase"]
    hit = col(plan, "planner.hit", 9)

    # Fig. 2.21 (left): deformed motions coloured by the plate speed, hit points, rest pose
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    vmax = float(np.percentile(speed[phase >= 2], 99)) if (phase >= 2).any() else 1.0
    for r in rows:
        w = (pt >= r["t0"]) & (pt < r["t1"]) & (phase >= 2)
        if w.sum() < 2:
            continue
        seg = np.stack([pose[w][:-1, :2], pose[w][1:, :2]], axis=1)
        lc = LineCollection(seg, cmap="RdYlGn_r", norm=plt.Normalize(0, vmax), linewidths=1.2)
        lc.set_array(speed[w][:-1])
        ax.add_collection(lc)
    try:
        ref = np.loadtxt(args.system.parent / "data" / "volleyball_reference.csv", delimiter=",", skiprows=1)
        ax.plot(ref[:, 1], ref[:, 2], "b-", lw=2, label="reference (undeformed)")
        ax.plot(ref[0, 1], ref[0, 2], "o", color="red", ms=8, label="rest")
    except OSError:
        pass
    hits = np.array([hit[np.flatnonzero((pt >= r["t0"]) & (pt < r["t1"]))[-1]] for r in rows if r["planned"]])
    if hits.size:
        ax.plot(hits[:, 2], hits[:, 3], "o", color="tab:blue", ms=4, label="hit points (puck)")
    ws = unit_parameters(system_toml(args.system), "planner").get("workspace", [-0.33, 0.33, 0.0, 0.68])
    ax.plot([ws[0], ws[1], ws[1], ws[0], ws[0]], [ws[2], ws[2], ws[3], ws[3], ws[2]], "r-", lw=1, label="workspace boundary")
    ax.plot([-1.2, 0.4, 0.4, -1.2, -1.2], [-0.05, -0.05, 0.75, 0.75, -0.05], "k-", lw=0.8)
    ax.plot([X_NET, X_NET], [-0.05, NET_TOP], "k-", lw=3, label="net")
    sm = plt.cm.ScalarMappable(cmap="RdYlGn_r", norm=plt.Normalize(0, vmax))
    fig.colorbar(sm, ax=ax, label="plate speed [m/s]")
    ax.set_aspect("equal")
    ax.set_xlim(-0.5, 0.45)
    ax.set_ylim(-0.08, 0.78)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m] (up the slope)")
    ax.legend(fontsize=7, loc="lower left")
    rep.figure(fig, "ee_paths.png", "Deformed hitting motions coloured by plate speed, with hit points and the reference (cf. Fig. 2.21 left)")

    # Fig. 2.21 (speed): planned and measured plate speed over the motion
    ee = col(table, "table.p3_ee.pos", 3)
    tt = table["time"]
    ee_v = np.hypot(*np.gradient(ee[:, :2], tt, axis=0).T)
    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    for r in rows:
        if not r["planned"]:
            continue
        w = (pt >= r["t0"]) & (pt < r["t1"]) & (phase >= 2)
        if w.sum() < 2:
            continue
        t_s = pt[w][0]
        ax.plot(pt[w] - t_s, speed[w], color="tab:green", lw=0.6, alpha=0.6)
        wm = (tt >= t_s) & (tt <= pt[w][-1])
        ax.plot(tt[wm] - t_s, ee_v[wm], color="tab:red", lw=0.6, alpha=0.4)
    ax.plot([], [], color="tab:green", label="planned")
    ax.plot([], [], color="tab:red", label="measured (MuJoCo)")
    ax.set_xlabel("time since motion start [s]")
    ax.set_ylabel("plate speed [m/s]")
    ax.legend(fontsize=8)
    rep.figure(fig, "ee_speed.png", "Plate speed along each hitting motion: plan vs MuJoCo (cf. Fig. 2.21)")

    # Fig. 2.22: max acceleration and max torque over hit positions
    force = col(table, "table.force", 3)
    ang, acc, tau = [], [], []
    for r in rows:
        if not r["planned"]:
            continue
        w = np.flatnonzero((pt >= r["t0"]) & (pt < r["t1"]) & (phase >= 2))
        if not w.size:
            continue
        h = hit[w[-1]]
        wm = (tt >= pt[w[0]]) & (tt <= pt[w[-1]])
        ang.append(h[7])
        acc.append(h[8])
        tau.append(np.abs(force[wm]).max(axis=0))
    if ang:
        ang, acc, tau = np.array(ang), np.array(acc), np.array(tau)
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.4))
        a1.plot(ang, acc, "o", ms=4)
        a1.set_xlabel("hit position on the circle [deg]")
        a1.set_ylabel("max planned acceleration [m/s^2]")
        for j in range(3):
            a2.plot(ang, tau[:, j], "o", ms=4, label=f"joint {j + 1}")
        a2.set_xlabel("hit position on the circle [deg]")
        a2.set_ylabel("max |actuator torque| [N m]")
        a2.legend(fontsize=8)
        fig.tight_layout()
        rep.figure(fig, "acc_torque.png", "Max plate acceleration (plan) and joint torque (MuJoCo) over the hit position (cf. Fig. 2.22)")

    if us.size:
        fig, ax = plt.subplots(figsize=(6, 3))
        ax.hist(us, bins=50, color="tab:blue")
        ax.axvline(np.percentile(us, 99), color="r", ls="--", label=f"p99 = {np.percentile(us, 99):.0f} us")
        ax.set_xlabel("replanning time [us] (inside the unit)")
        ax.set_ylabel("count")
        ax.legend(fontsize=8)
        rep.figure(fig, "replan_times.png", "Distribution of the replanning time per (re)plan")


#: top view of the whole table (x to the right, y up the slope)
TOP_VIEW = {"lookat": [-0.4, 0.35, 0.0], "distance": 1.45, "elevation": -90.0, "azimuth": 90.0}


def frames(rep: Report, rows: list, args) -> None:
    """Fig. 2.20 from the recorded MuJoCo state (`frames.csv`: `table.qpos` every 20 ms): 12
    frames 0.13 s apart from the launch of the first returned throw, and an MP4 of the first
    two throws."""
    try:
        rec = load_csv(args.out / "frames.csv")
        qpos = qpos_columns(rec, "table.qpos")
    except (OSError, ValueError, KeyError) as e:
        rep.section("Rendered frames", f"Rendering skipped: {e}")
        return
    model = unit_parameters(system_toml(args.system), "table").get("model", "airhockey")
    shown = next((r for r in rows if r["returned"]), rows[0] if rows else None)
    if shown is None:
        return
    t0 = shown["t0"]
    render_sheet(rep, Strip(model, rec["time"], qpos, label=f"throw {shown['id']}"), name="frames.png",
                 every=0.13, start=t0, stop=t0 + 11.5 * 0.13, columns=4, width=400, height=240, camera=TOP_VIEW,
                 caption=f"Throw {shown['id']} in MuJoCo, every 0.13 s from its launch (cf. Fig. 2.20)",
                 video="volleyball.mp4", video_start=0.0, video_stop=min(float(rec["time"][-1]), 3.4), video_fps=25)


if __name__ == "__main__":
    main()
