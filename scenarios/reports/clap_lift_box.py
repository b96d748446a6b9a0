"""Report of the clap / lift-the-box scenario (thesis Sec. 3.9.1, Figs. 3.13-3.14).

Reads `clap_lift_box.csv`: per robot/imitator pair (clap standing and sitting, box standing;
each by the distance mesh and by the joint-angle baseline) the imitator's scores of the
*measured* MuJoCo posture (c_cf, summed joint error, hands' gap, hands to the mid-thighs,
grip error, trunk lean), the commanded posture's c_cf, and MuJoCo's pelvis, COM and box.
Writes `report.md`, `metrics.json` and figures.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import Report, load_csv, parse_args  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

PAIRS = [
    ("clap", "stand", "mesh"), ("clap", "stand", "joints"),
    ("clap", "sit", "mesh"), ("clap", "sit", "joints"),
    ("box", "stand", "mesh"), ("box", "stand", "joints"),
]
LAP = (1.0, 1.5)       # s of the demonstration with the hands on the lap
CLAPS = 2.3            # s after which the three claps come
HELD = (1.6, 4.0)      # s of the demonstration while the box is held
FALLEN = 0.55          # a standing pelvis below this height (m) has fallen


def pair_metrics(rec: dict, scene: str, posture: str, method: str) -> dict:
    u = f"{scene}_{posture}_{method}"
    r = f"robot_{u}"
    t = rec[f"{u}.motion_time"]
    moving = t > 0
    out = {
        "c_cf": float(np.mean(rec[f"{u}.c_cf"][moving])),
        "c_cf_plan": float(np.mean(rec[f"{u}.c_cf_plan"][moving])),
        "joint_error": float(np.mean(rec[f"{u}.joint_error"][moving])),
        "lean": float(np.mean(rec[f"{u}.lean"][moving])),
        "pelvis_min_z": float(np.min(rec[f"{r}.pelvis.pos[2]"])),
    }
    if scene == "clap":
        lap = (t >= LAP[0]) & (t <= LAP[1])
        out["hands_to_thighs"] = float(np.mean(rec[f"{u}.hands_to_thighs"][lap]))
        out["clap_gap"] = float(np.min(rec[f"{u}.hands_gap"][t > CLAPS]))
    else:
        held = (t >= HELD[0]) & (t <= HELD[1])
        out["grip_error"] = float(np.mean(rec[f"{u}.grip_error"][held]))
        box = np.stack([rec[f"{r}.box.pos[{i}]"] for i in range(3)], axis=1)
        out["box_lift"] = float(np.max(box[:, 2]) - box[0, 2])
        out["box_final_y"] = float(box[-1, 1])
        out["box_final_z"] = float(box[-1, 2])
        ref = np.array([rec[f"{u}.box_ref[{i}]"][-1] for i in range(3)])
        out["box_final_error"] = float(np.linalg.norm(box[-1] - ref))
    if posture == "stand":
        out["fell"] = bool(out["pelvis_min_z"] < FALLEN)
    return out


def frames(rep: Report, args) -> None:
    """The six robots re-rendered from their recorded MuJoCo state (`frames.csv`, issue 20)."""
    from _render import Strip, qpos_columns, render_sheet
    from _report import system_toml, unit_parameters

    try:
        fr = load_csv(args.out / "frames.csv")
        system = system_toml(args.system)
        strips = []
        for scene, posture, method in PAIRS:
            unit = f"robot_{scene}_{posture}_{method}"
            model = Path(unit_parameters(system, unit)["model"])
            model = model if model.is_absolute() else (Path(__file__).resolve().parents[1] / model).resolve()
            strips.append(Strip(model, fr["time"], qpos_columns(fr, f"{unit}.qpos"), label=f"{scene} {posture} {method}"))
    except (OSError, ValueError, KeyError) as e:
        rep.section("Rendered frames", f"Rendering skipped: {e}")
        return
    front = {"lookat": [0.1, 0.0, 0.75], "distance": 2.6, "azimuth": 160.0, "elevation": -12.0}
    render_sheet(rep, strips, name="frames.png", count=6, width=200, height=240, camera=front,
                 caption="The six robots in MuJoCo (rows) at six times, rendered from the recorded state",
                 video="clap_lift_box.mp4", video_fps=10)


def main() -> None:
    args = parse_args()
    rec = load_csv(args.out / "clap_lift_box.csv")
    rep = Report(args.out, "Clap / lift the box (Sec. 3.9.1)")
    m = {p: pair_metrics(rec, *p) for p in PAIRS}
    for (scene, posture, method), v in m.items():
        for key, value in v.items():
            unit = {"c_cf": "", "c_cf_plan": "", "joint_error": "rad", "lean": "rad"}.get(key, "" if key == "fell" else "m")
            rep.metric(f"{scene}_{posture}_{method}_{key}", value, unit=unit)
    for scene, posture in (("clap", "stand"), ("clap", "sit"), ("box", "stand")):
        me, jo = m[(scene, posture, "mesh")], m[(scene, posture, "joints")]
        rep.metric(f"{scene}_{posture}_c_cf_ratio", jo["c_cf"] / me["c_cf"], thesis="> 1",
                   note="joint-angle c_cf over distance-mesh c_cf (measured postures): the thesis' mesh gives the lower c_cf")
        rep.metric(f"{scene}_{posture}_joint_error_ratio", me["joint_error"] / jo["joint_error"], thesis="> 1",
                   note="distance-mesh over joint-angle summed joint error: the thesis' joint-angle approach gives the smaller")
    rep.metric("sit_lean_mesh_minus_joints", m[("clap", "sit", "mesh")]["lean"] - m[("clap", "sit", "joints")]["lean"], unit="rad",
               thesis="< 0", note="the seated mesh robot leans back (Sec. 3.9.1: 'tends to lean backwards')")

    fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex=True)
    for col, (scene, posture) in enumerate((("clap", "stand"), ("clap", "sit"), ("box", "stand"))):
        for method, label in (("mesh", "distance mesh"), ("joints", "joint angles")):
            u = f"{scene}_{posture}_{method}"
            t = rec["time"]
            axes[0][col].plot(t, rec[f"{u}.c_cf"], label=label)
            axes[1][col].plot(t, rec[f"{u}.joint_error"], label=label)
        axes[0][col].set_title(f"{scene}, {'standing' if posture == 'stand' else 'sitting'} (MuJoCo)")
        axes[0][col].set_ylabel("$c_{cf}$ (measured)")
        axes[1][col].set_ylabel(r"$\sum|\hat q_t - q_t|$ (rad)")
        axes[1][col].set_xlabel("t (s)")
    axes[0][0].legend()
    fig.tight_layout()
    rep.figure(fig, "fig3_14_mujoco.png", "Fig. 3.14 in MuJoCo: c_cf and summed joint error of the measured postures")

    fig, ax = plt.subplots(figsize=(6.5, 3.5))
    for method in ("mesh", "joints"):
        u = f"box_stand_{method}"
        ax.plot(rec["time"], rec[f"robot_{u}.box.pos[2]"], label=f"box height, {method}")
    ax.plot(rec["time"], rec["box_stand_mesh.box_ref[2]"], "k--", label="demonstrated")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("box centre z (m)")
    ax.legend()
    fig.tight_layout()
    rep.figure(fig, "box_height.png", "The box's height in MuJoCo against the demonstration")

    rows = ["| pair | c_cf | joint error (rad) | lean (rad) | hands to thighs / clap gap / grip error (m) |", "|---|---|---|---|---|"]
    for (scene, posture, method), v in m.items():
        extra = (f"{v['hands_to_thighs']:.3f} / {v['clap_gap']:.3f}" if scene == "clap" else f"grip {v['grip_error']:.3f}, box lift {v['box_lift']:.3f}")
        rows.append(f"| {scene} {posture} {method} | {v['c_cf']:.3f} | {v['joint_error']:.2f} | {v['lean']:+.3f} | {extra} |")
    rep.section("Measured in MuJoCo", "\n".join(rows))
    frames(rep, args)
    rep.write(headline=[f"{k}_c_cf_ratio" for k in ("clap_stand", "clap_sit", "box_stand")])


if __name__ == "__main__":
    main()
