"""Report of the tunnel/button scenario (thesis Sec. 3.9.2, Fig. 3.17 / 3.18).

Reads `run_{a,b}.csv` (hand, button, contacts, controller outputs) and `field_{a,b}.csv`
(the prototype, strengths and (3.36) tube: first row before the adaptation, last row after),
the demonstrations `data/tunnel_demos.csv`, and the scene's tunnel geometry; writes
`report.md`, `metrics.json` and figures. Clearance is the distance from the hand sphere to the
nearest tunnel box (walls and roof), from the recorded hand centre and the recorded tunnel
pose, box sizes read from the MJCF.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import Report, load_csv, parse_args, system_toml, unit_parameters  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

HAND_RADIUS = 0.02
TUNNEL_GEOMS = ("tunnel_box_l", "tunnel_box_r", "tunnel_roof")
PRESSED_DEPTH = 0.005  # m of the cap's 10 mm travel


def tunnel_boxes() -> list[tuple[np.ndarray, np.ndarray]]:
    """(offset from the tunnel body, half sizes) of the tunnel's boxes, from the MJCF."""
    import mujoco
    from mimic_sims import model_path

    m = mujoco.MjModel.from_xml_path(str(model_path("button")))
    return [(np.array(m.geom(g).pos), np.array(m.geom(g).size)) for g in TUNNEL_GEOMS]


def clearance(hand: np.ndarray, tunnel: np.ndarray, boxes) -> np.ndarray:
    """Distance from the hand sphere (centres (k, 3)) to the nearest box, tunnel poses (k, 3)."""
    out = np.full(len(hand), np.inf)
    for off, half in boxes:
        q = np.maximum(np.abs(hand - (tunnel + off)) - half, 0.0)
        out = np.minimum(out, np.linalg.norm(q, axis=1) - HAND_RADIUS)
    return out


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


def main() -> None:
    args = parse_args()
    out = args.out
    system = system_toml(args.system)
    params = unit_parameters(system, "pl_a")
    demos_file = (args.system.parent / params["demonstrations"]).resolve()
    demos = np.loadtxt(demos_file, delimiter=",", skiprows=1)
    boxes = tunnel_boxes()
    rep = Report(out, "tunnel_button: PL-field control through a moved tunnel (Sec. 3.9.2)")

    runs = {}
    for s in ("a", "b"):
        rec = load_csv(out / f"run_{s}.csv")
        hand = columns(rec, f"sim_{s}.hand_center.pos", 3)
        tunnel = columns(rec, f"sim_{s}.tunnel.pos", 3)
        button = columns(rec, f"sim_{s}.button_housing.pos", 3)
        depth = -rec[f"sim_{s}.button_depth[0]"]
        depth = depth - np.median(depth[(rec["time"] > 0.2) & (rec["time"] < 0.5)])  # from the rest (cap sags 1 mm)
        touch = rec[f"sim_{s}.button_touch[0]"]
        contacts = columns(rec, f"sim_{s}.contacts", 4)
        # from the first step on the moved tunnel is in place (events at t = 0)
        moved = np.linalg.norm(tunnel - tunnel[-1], axis=1) < 1e-9
        clear = clearance(hand[moved], tunnel[moved], boxes)
        first, last = field_rows(out / f"field_{s}.csv")
        runs[s] = dict(t=rec["time"], hand=hand, tunnel=tunnel[-1], button=button[-1], depth=depth, touch=touch,
                       wall_contact=contacts[:, :3].max(), clear=clear, in_region=rec[f"pl_{s}.in_region"],
                       kappa=rec[f"pl_{s}.kappa"], replans=rec[f"pl_{s}.replans"][-1],
                       before=as_path(first, f"pl_{s}"), after=as_path(last, f"pl_{s}"))
        r = runs[s]
        pressed = bool(r["depth"].max() >= PRESSED_DEPTH and r["touch"].max() > 0.0)
        goal = r["after"][0][-1]
        rep.metric(f"{s}_min_clearance", float(r["clear"].min()), "m", thesis="> 0 (no contact)",
                   note=f"start {s}: hand sphere to the nearest tunnel wall or roof, whole run")
        rep.metric(f"{s}_tunnel_contacts", float(r["wall_contact"]), "", thesis=0,
                   note="1 if MuJoCo reported any hand/tunnel contact")
        rep.metric(f"{s}_button_pressed", pressed, "", thesis=True,
                   note=f"cap pressed >= {PRESSED_DEPTH * 1000:.0f} mm below its rest with touch force")
        rep.metric(f"{s}_max_depth", float(r["depth"].max()), "m", note="cap travel below its rest position (range 0.009)")
        rep.metric(f"{s}_final_goal_error", float(np.linalg.norm(r["hand"][-1] - goal)), "m",
                   note="hand to the adapted end point (inside the cap: the cap stops the hand)")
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
        mt = r["t"][len(r["t"]) - len(r["clear"]):]
        axs[1].plot(mt, r["clear"] * 1000, color=c, label=f"start {s}")
        axs[2].plot(r["t"], r["depth"] * 1000, color=c, label=f"start {s}")
    axs[1].axhline(0, color="k", lw=0.8)
    axs[1].set_ylim(-5, 80)
    axs[1].set_xlabel("t [s]")
    axs[1].set_ylabel("clearance to the tunnel [mm]")
    axs[1].legend()
    axs[2].axhline(PRESSED_DEPTH * 1000, color="k", ls=":", lw=0.8)
    axs[2].set_xlabel("t [s]")
    axs[2].set_ylabel("button travel [mm]")
    fig.tight_layout()
    rep.figure(fig, "kappa_clearance_button.png", "Left: kappa along the prototype and the demonstrations' spread. "
               "Middle: clearance of the hand to the tunnel. Right: button travel.")
    rep.section("What ran", "Five demonstrations -> DTW to the medoid demonstration -> GMM (8 states) / GMR -> "
                "prototype (60 points) with covariances; kappa_i ~ 1/sqrt(det Sigma_i) in [2.5, 10] 1/s; PL field "
                "(3.26)-(3.29); tunnel and button moved; LTE with the tunnel points and the end pinned to the moved "
                "objects; the hand (velocity servos in MuJoCo) follows the field from two starts.")
    rep.write()


if __name__ == "__main__":
    main()
