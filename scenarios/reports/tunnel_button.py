"""Report of the tunnel/button scenario (thesis Sec. 3.9.2, Fig. 3.17 / 3.18, Table 3.5) on
the HRP-4 in MuJoCo.

Reads `run_{a,b}.csv` (left hand site, button, contacts, balance, controller outputs; 100 Hz),
`state_{a,b}.csv` (the whole MuJoCo state `sim.qpos`, `sim.mocap_pos`, `sim.mocap_quat`, 50 Hz)
and `field_{a,b}.csv` (the prototype, strengths and (3.36) tube: first row before the
adaptation, last row after), the demonstrations `data/tunnel_demos.csv`; writes `report.md`,
`metrics.json` and figures. Everything measured comes from MuJoCo:

- clearance: the smallest MuJoCo geom distance (`mj_geomDistance`) between any geom of the
  robot's left arm (upper arm, forearm, hand, thumb, fingers) and the tunnel's walls and roof,
  over the recorded states (`state_*.csv`);
- contacts: `sim.contacts` (each tunnel geom touching anything: only the robot can);
- the press: the cap's travel below its rest (`sim.button_depth`, the slide joint on its
  spring), pressed when it reaches 5 mm, the time of that, the touch force (`sim.button_touch`);
- balance: pelvis height, the robot's COM (`sim.com`, the pelvis subtree) and the soles.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import Report, load_csv, parse_args, system_toml, unit_parameters  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

TUNNEL_GEOMS = ("tunnel_box_l", "tunnel_box_r", "tunnel_roof")
ARM_GEOMS = ("l_upper_arm_geom", "l_forearm_geom", "l_hand_geom", "l_thumb_geom", "l_fingers_geom")
PRESSED_DEPTH = 0.005  # m of the cap's 10 mm travel
# the demonstrations' end point lies 8 mm above the cap's top at rest (tunnel_make_demos.py)
PLANNED_END_ABOVE_CAP = 0.008


def tunnel_boxes() -> list[tuple[np.ndarray, np.ndarray]]:
    """(offset from the tunnel body, half sizes) of the tunnel's boxes, from the MJCF."""
    import mujoco
    from mimic_sims import model_path

    m = mujoco.MjModel.from_xml_path(str(model_path("button")))
    return [(np.array(m.geom(g).pos), np.array(m.geom(g).size)) for g in TUNNEL_GEOMS]


def arm_clearance(state: dict, unit: str) -> tuple[np.ndarray, np.ndarray]:
    """Per recorded state: the smallest MuJoCo geom distance between the left arm's geoms and the
    tunnel's (negative: penetration), with the times."""
    import mujoco
    from mimic_sims import model_path

    m = mujoco.MjModel.from_xml_path(str(model_path("button")))
    d = mujoco.MjData(m)
    qpos = columns(state, f"{unit}.qpos", m.nq)
    mpos = columns(state, f"{unit}.mocap_pos", 3 * m.nmocap).reshape(-1, m.nmocap, 3)
    mquat = columns(state, f"{unit}.mocap_quat", 4 * m.nmocap).reshape(-1, m.nmocap, 4)
    arm = [m.geom(g).id for g in ARM_GEOMS]
    tun = [m.geom(g).id for g in TUNNEL_GEOMS]
    fromto = np.zeros(6)
    out = np.empty(len(qpos))
    for k in range(len(qpos)):
        d.qpos[:], d.mocap_pos[:], d.mocap_quat[:] = qpos[k], mpos[k], mquat[k]
        mujoco.mj_kinematics(m, d)
        out[k] = min(mujoco.mj_geomDistance(m, d, a, b, 0.5, fromto) for a in arm for b in tun)
    return state["time"], out


def columns(rec: dict, prefix: str, n: int) -> np.ndarray:
    return np.stack([rec[f"{prefix}[{i}]"] for i in range(n)], axis=1)


def field_rows(path: Path) -> tuple[dict, dict]:
    f = load_csv(path)
    first = {k: v[0] for k, v in f.items()}
    last = {k: v[-1] for k, v in f.items()}
    return first, last


def as_path(row: dict, unit: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    keys = sorted((k for k in row if k.startswith(f"{unit}.path[")), key=lambda k: int(k.split("[")[1][:-1]))
    pts = np.array([row[k] for k in keys]).reshape(-1, 3)
    kap = np.array([row[f"{unit}.path_kappa[{i}]"] for i in range(len(pts) - 1)])
    tube = np.array([row[f"{unit}.path_tube[{i}]"] for i in range(len(pts) - 1)])
    sig = np.array([row[f"{unit}.path_sigma[{i}]"] for i in range(len(pts))])
    return pts, kap, tube, sig


def draw_boxes(ax, tunnel, boxes, axes, style):
    for off, half in boxes:
        c = tunnel + off
        (i, j) = axes
        ax.add_patch(plt.Rectangle((c[i] - half[i], c[j] - half[j]), 2 * half[i], 2 * half[j], fill=False, **style))


def frames(rep: Report, out: Path) -> None:
    """A contact sheet of both starts (one row each) re-rendered from their recorded MuJoCo state
    (`state_*.csv`, issue 20; `scenarios/reports/_render.py`), seen from the robot's right."""
    from _render import Strip, qpos_columns, render_sheet
    from mimic_sims import model_path

    try:
        strips = []
        for s in ("a", "b"):
            st = load_csv(out / f"state_{s}.csv")
            strips.append(Strip(model_path("button"), st["time"], qpos_columns(st, f"sim_{s}.qpos"), label=f"start {s}",
                                mocap_pos=qpos_columns(st, f"sim_{s}.mocap_pos"), mocap_quat=qpos_columns(st, f"sim_{s}.mocap_quat")))
    except (OSError, ValueError, KeyError) as e:
        rep.section("Rendered frames", f"Rendering skipped: {e}")
        return
    side = {"lookat": [0.45, 0.0, 0.85], "distance": 1.5, "azimuth": 100.0, "elevation": -20.0}
    render_sheet(rep, strips, name="frames.png", count=6, width=220, height=180, camera=side,
                 caption="The HRP-4 from both starts (rows) in MuJoCo at six times, rendered from the recorded state")


def main() -> None:
    args = parse_args()
    out = args.out
    system = system_toml(args.system)
    params = unit_parameters(system, "pl_a")
    demos_file = (args.system.parent / params["demonstrations"]).resolve()
    demos = np.loadtxt(demos_file, delimiter=",", skiprows=1)
    boxes = tunnel_boxes()
    rep = Report(out, "tunnel_button: the HRP-4's arm through a moved tunnel by a PL field (Sec. 3.9.2, Table 3.5)")
    table_rows = []

    runs = {}
    for s in ("a", "b"):
        rec = load_csv(out / f"run_{s}.csv")
        hand = columns(rec, f"sim_{s}.l_hand.pos", 3)
        tunnel = columns(rec, f"sim_{s}.tunnel.pos", 3)
        button = columns(rec, f"sim_{s}.button_housing.pos", 3)
        depth = -rec[f"sim_{s}.button_depth[0]"]
        depth = depth - np.median(depth[(rec["time"] > 0.2) & (rec["time"] < 0.5)])  # from the rest (cap sags 1 mm)
        touch = rec[f"sim_{s}.button_touch[0]"]
        contacts = columns(rec, f"sim_{s}.contacts", 5)
        # from the first step on the moved tunnel is in place (events at t = 0)
        moved = np.linalg.norm(tunnel - tunnel[-1], axis=1) < 1e-9
        st_t, st_clear = arm_clearance(load_csv(out / f"state_{s}.csv"), f"sim_{s}")
        clear = st_clear[st_t > 0.0]
        first, last = field_rows(out / f"field_{s}.csv")
        runs[s] = dict(t=rec["time"], hand=hand, tunnel=tunnel[-1], button=button[-1], depth=depth, touch=touch,
                       wall_contact=contacts[:, :3].max(), clear=clear, clear_t=st_t[st_t > 0.0], in_region=rec[f"pl_{s}.in_region"],
                       kappa=rec[f"pl_{s}.kappa"], replans=rec[f"pl_{s}.replans"][-1],
                       before=as_path(first, f"pl_{s}"), after=as_path(last, f"pl_{s}"))
        r = runs[s]
        pressed = bool(r["depth"].max() >= PRESSED_DEPTH and r["touch"].max() > 0.0)
        k_press = int(np.argmax(r["depth"] >= PRESSED_DEPTH)) if pressed else None
        goal = r["after"][0][-1]
        adapted = r["after"][0]
        # the planned clearance: the adapted prototype (the hand site's path) to the moved boxes
        plan_clear = min(float(np.linalg.norm(np.maximum(np.abs(adapted - (r["tunnel"] + off)) - half, 0.0), axis=1).min())
                         for off, half in boxes)
        pelvis = columns(rec, f"sim_{s}.pelvis.pos", 3)
        feet = max(float(np.linalg.norm(columns(rec, f"sim_{s}.{f}.pos", 3) - columns(rec, f"sim_{s}.{f}.pos", 3)[0], axis=1).max())
                   for f in ("l_sole", "r_sole"))
        rep.metric(f"{s}_min_clearance", float(r["clear"].min()), "m", thesis="> 0 (no contact)",
                   note=f"start {s}: MuJoCo geom distance, left arm (upper arm, forearm, hand, fingers) to the tunnel")
        rep.metric(f"{s}_planned_clearance", plan_clear, "m", note="the adapted prototype (hand site) to the tunnel boxes")
        rep.metric(f"{s}_tunnel_contacts", float(r["wall_contact"]), "", thesis=0,
                   note="1 if MuJoCo reported any contact with a tunnel wall or the roof")
        rep.metric(f"{s}_button_pressed", pressed, "", thesis=True,
                   note=f"cap pressed >= {PRESSED_DEPTH * 1000:.0f} mm below its rest with touch force")
        rep.metric(f"{s}_press_time", float(r["t"][k_press]) if pressed else float("nan"), "s",
                   note=f"first sample with the cap {PRESSED_DEPTH * 1000:.0f} mm down")
        rep.metric(f"{s}_max_depth", float(r["depth"].max()), "m", note="cap travel below its rest position (range 0.010)")
        rep.metric(f"{s}_max_touch", float(r["touch"].max()), "N", note="touch sensor on the cap")
        rep.metric(f"{s}_final_goal_error", float(np.linalg.norm(r["hand"][-1] - goal)), "m",
                   note="hand site to the adapted end point (the cap and the fingers stop the hand above it)")
        rep.metric(f"{s}_fell", bool(pelvis[:, 2].min() < 0.55), note="pelvis below 0.55 m")
        rep.metric(f"{s}_feet_drift", feet, "m", note="largest sole displacement")
        table_rows.append((s, r, pressed, k_press, plan_clear))
        rep.metric(f"{s}_in_region_fraction", float(r["in_region"].mean()), "",
                   note="share of steps inside the convergence region (3.30)")
        rep.metric(f"{s}_replans", int(r["replans"]), "", note="LTE adaptations (1: the move at t = 0)")

    proto, kap, tube, sig = runs["a"]["before"]
    inside = np.abs(0.5 * (proto[:-1, 0] + proto[1:, 0]) - 0.47) < 0.08
    rep.metric("kappa_tunnel", float(kap[inside].mean()), "1/s", thesis="large (small variance)",
               note=f"mean over the prototype segments inside the tunnel; kappa_max = {params['kappa_max']}")
    rep.metric("kappa_start", float(kap[:3].mean()), "1/s", thesis="small (large variance)",
               note=f"mean over the first three segments; kappa_min = {params['kappa_min']}")
    rep.metric("prototype_tunnel_sigma", float(sig[:-1][inside].mean()), "m", note="det(Sigma)^(1/6) in the tunnel")
    rep.metric("prototype_start_sigma", float(sig[:3].mean()), "m", note="det(Sigma)^(1/6) at the start")

    # Figure 1: top and side views (Fig. 3.17/3.18): demos, prototype, adapted tube, runs.
    fig, axs = plt.subplots(1, 2, figsize=(13, 5.5))
    cmap, norm = plt.get_cmap("viridis"), plt.Normalize(float(params["kappa_min"]), float(params["kappa_max"]))
    demo_tunnel = np.array(params["obstacle_demo"])
    for ax, (i, j), label in ((axs[0], (0, 1), "top view (x, y)"), (axs[1], (0, 2), "side view (x, z)")):
        for k in np.unique(demos[:, 0]):
            d = demos[demos[:, 0] == k][:, 2:]
            ax.plot(d[:, i], d[:, j], color="tab:orange", lw=0.8, alpha=0.7, label="demonstrations" if k == 0 else None)
        ax.plot(proto[:, i], proto[:, j], "k--", lw=1, label="prototype (GMR)")
        draw_boxes(ax, demo_tunnel, boxes, (i, j), dict(ls="--", ec="0.6"))
        adapted, akap, atube, _ = runs["a"]["after"]
        mids = 0.5 * (adapted[1:] + adapted[:-1])
        for c, r, k in zip(mids, atube, akap):
            ax.add_patch(plt.Circle((c[i], c[j]), r, color=cmap(norm(k)), alpha=0.18, lw=0))
        sc = ax.scatter(mids[:, i], mids[:, j], c=akap, cmap=cmap, norm=norm, s=9,
                        label="adapted prototype (colour kappa), tube (3.36)")
        draw_boxes(ax, runs["a"]["tunnel"], boxes, (i, j), dict(ec="k", lw=1.5))
        for s, c in (("a", "tab:blue"), ("b", "tab:red")):
            h = runs[s]["hand"]
            ax.plot(h[:, i], h[:, j], color=c, lw=1.8, label=f"hand from start {s}")
            ax.plot(h[0, i], h[0, j], "o", color=c)
        ax.set_xlabel("xyz"[i] + " [m]")
        ax.set_ylabel("xyz"[j] + " [m]")
        ax.set_title(label)
        ax.set_aspect("equal")
    fig.colorbar(sc, ax=axs, label="kappa [1/s]", shrink=0.8)
    axs[1].legend(fontsize=7, loc="upper right")
    rep.figure(fig, "paths.png", "Demonstrations (orange) and their GMR prototype (dashed) in the original layout "
               "(dashed boxes); the tunnel and button moved (solid boxes); the adapted prototype with the (3.36) tube "
               "(shaded circles, start offset 5 cm) coloured by kappa; the hand's paths from the two starts.")

    fig, axs = plt.subplots(1, 3, figsize=(13, 3.6))
    s_len = np.r_[0, np.cumsum(np.linalg.norm(np.diff(proto, axis=0), axis=1))]
    axs[0].plot(s_len[:-1], kap, "o-", ms=3)
    axs[0].set_xlabel("arc length along the prototype [m]")
    axs[0].set_ylabel("kappa [1/s]")
    ax2 = axs[0].twinx()
    ax2.plot(s_len, sig * 1000, color="tab:orange")
    ax2.set_ylabel("det(Sigma)^(1/6) [mm]", color="tab:orange")
    axs[0].set_title("strength from variance")
    for s, c in (("a", "tab:blue"), ("b", "tab:red")):
        r = runs[s]
        axs[1].plot(r["clear_t"], r["clear"] * 1000, color=c, label=f"start {s}")
        axs[2].plot(r["t"], r["depth"] * 1000, color=c, label=f"start {s}")
    axs[1].axhline(0, color="k", lw=0.8)
    axs[1].set_ylim(-5, 80)
    axs[1].set_xlabel("t [s]")
    axs[1].set_ylabel("arm to tunnel (MuJoCo) [mm]")
    axs[1].legend()
    axs[2].axhline(PRESSED_DEPTH * 1000, color="k", ls=":", lw=0.8)
    axs[2].set_xlabel("t [s]")
    axs[2].set_ylabel("button travel [mm]")
    fig.tight_layout()
    rep.figure(fig, "kappa_clearance_button.png", "Left: kappa along the prototype and the demonstrations' spread. "
               "Middle: clearance of the hand to the tunnel. Right: button travel.")
    frames(rep, out)
    rows = []
    for s, r, pressed, k_press, plan_clear in table_rows:
        rows.append(f"| start {s}: clearance arm / tunnel | {r['clear'].min() * 1000:.1f} mm (geom distance) | "
                    f"{plan_clear * 1000:.1f} mm (hand-site path to the boxes) | passes without touching (no number) |")
        rows.append(f"| start {s}: contacts with the tunnel | {int(r['wall_contact'])} | 0 | 0 |")
        rows.append(f"| start {s}: button travel | {r['depth'].max() * 1000:.1f} mm (of 10) | end point "
                    f"{PLANNED_END_ABOVE_CAP * 1000:.0f} mm above the cap top | pressed |")
        rows.append(f"| start {s}: time of the press (5 mm) | " + (f"{r['t'][k_press]:.2f} s" if pressed else "not pressed")
                    + " | - (the field is autonomous) | - |")
    rep.section("MuJoCo vs plan vs thesis", "| | MuJoCo (recorded) | planned | thesis (Sec. 3.9.2) |\n|---|---|---|---|\n"
                + "\n".join(rows))
    rep.section("What ran", "Five demonstrations -> DTW to the medoid demonstration -> GMM (8 states) / GMR -> "
                "prototype (60 points) with covariances; kappa_i ~ 1/sqrt(det Sigma_i) in [2.5, 10] 1/s; PL field "
                "(3.26)-(3.29); tunnel and button moved; LTE with the tunnel points and the end pinned to the moved "
                "objects; the field at the measured left hand, integrated into the hand's position command, drives "
                "the HRP-4 through the prioritized IK of Table 3.5 (feet K_f 0.05 > COM K_com 0.3 > hand K_im 1, "
                "pi_d 0.001, arms apart K_ca 0.5) and its position servos in MuJoCo, from two start postures.")
    rep.write()


if __name__ == "__main__":
    main()
