"""Humanoid differential IK, mimic-control vs mink (MuJoCo differential IK, QP), on the same
model (py-sims/models/hrp4.xml) and tasks: both soles' pose held, COM x-y to (0.03, 0), both
hands to (0.4, +-0.3, 1.0) m, 100 steps from qpos0. Prints time per step and final task
errors of both, and the time ratio, measured in the same run.

mimic solves the tasks as strict priorities (null-space cascade, Sec. 3.4.1); mink as one
weighted QP (costs: feet 1e3, COM 1e2, hands 1), which is its documented way of expressing
priorities. Run through scripts/bench-ik-peers.sh.

`--collision`: the hands cross over (left hand to (0.30, -0.12, 1.0), right to (0.30, 0.12,
1.0) m), so that the forearms meet, and both sides get collision avoidance for the same
three capsule pairs (forearm / forearm, each upper arm / the other forearm), activation
distance 5 cm: mimic its collision level between the feet and the COM (`n^T J dq = 0.5 (0.05 -
d)`, `ik_hrp4 crossing`), mink its `CollisionAvoidanceLimit` (the velocity-damper inequality
`n^T v >= -gain (d - d_min) / dt` within `collision_detection_distance`; gain 0.5,
d_min 0) next to its default `ConfigurationLimit` and a `VelocityLimit` of 0.05 rad per step
on every hinge (mimic: `max_step` 0.05 on the whole step). Both report the smallest surface distance
of the pairs along the run (after each step, untimed).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np

import mink

REPO = Path(__file__).resolve().parents[2]
ITER = int(os.environ.get("IK_ITERATIONS", "100"))
COLLISION = "--collision" in sys.argv[1:]
PAIRS = [("l_forearm_geom", "r_forearm_geom"), ("l_upper_arm_geom", "r_forearm_geom"), ("r_upper_arm_geom", "l_forearm_geom")]


def run_mimic() -> dict:
    prebuilt = os.environ.get("IK_HRP4_BIN")  # an already built `ik_hrp4` example
    cmd = [prebuilt] if prebuilt else ["cargo", "run", "--release", "-q", "-p", "mimic-control", "--example", "ik_hrp4", "--"]
    args = [str(ITER)] + (["crossing"] if COLLISION else [])
    out = subprocess.run([*cmd, *args], cwd=REPO, check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_mink() -> dict:
    model = mujoco.MjModel.from_xml_path(str(REPO / "py-sims" / "models" / "hrp4.xml"))
    cfg = mink.Configuration(model)
    cfg.update(model.qpos0.copy())
    data = cfg.data
    feet = {}
    tasks = []
    for s in ("l_sole", "r_sole"):
        t = mink.FrameTask(s, "site", position_cost=1e3, orientation_cost=1e3)
        t.set_target(cfg.get_transform_frame_to_world(s, "site"))
        feet[s] = data.site(s).xpos.copy()
        tasks.append(t)
    com = mink.ComTask(cost=np.array([1e2, 1e2, 0.0]))
    com.set_target(np.array([0.03, 0.0, 0.0]))
    tasks.append(com)
    if COLLISION:
        hands = {"l_hand": np.array([0.30, -0.12, 1.0]), "r_hand": np.array([0.30, 0.12, 1.0])}
    else:
        hands = {"l_hand": np.array([0.4, 0.3, 1.0]), "r_hand": np.array([0.4, -0.3, 1.0])}
    for s, p in hands.items():
        t = mink.FrameTask(s, "site", position_cost=1.0, orientation_cost=0.0)
        t.set_target(mink.SE3.from_translation(p))
        tasks.append(t)
    limits = None  # mink's default: ConfigurationLimit only
    if COLLISION:
        # mimic's crossing run caps the step at 0.05 rad (`max_step`, the whole step scaled);
        # mink gets the same cap per joint (VelocityLimit at dt = 1), without which its first
        # steps jump past the activation zone and the limit never sees the pair
        hinges = {model.joint(j).name: 0.05 for j in range(model.njnt) if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE}
        limits = [
            mink.ConfigurationLimit(model),
            mink.VelocityLimit(model, hinges),
            mink.CollisionAvoidanceLimit(
                model,
                geom_pairs=[([a], [b]) for a, b in PAIRS],
                gain=0.5,
                minimum_distance_from_collisions=0.0,
                collision_detection_distance=0.05,
            ),
        ]
    ids = [(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, a), mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, b)) for a, b in PAIRS]
    fromto = np.zeros(6)
    min_gap = np.inf
    times = []
    for _ in range(ITER):
        t0 = time.perf_counter()
        vel = mink.solve_ik(cfg, tasks, 1.0, solver="daqp", damping=1e-4, limits=limits)
        cfg.integrate_inplace(vel, 1.0)
        times.append((time.perf_counter() - t0) * 1e6)
        for a, b in ids:  # untimed: the pairs' surface distance after the step
            min_gap = min(min_gap, mujoco.mj_geomDistance(model, cfg.data, a, b, 10.0, fromto))
    data = cfg.data
    mujoco.mj_comPos(model, data)
    hand_err = np.mean([np.linalg.norm(data.site(s).xpos - p) for s, p in hands.items()])
    foot_err = max(np.linalg.norm(data.site(s).xpos - p) for s, p in feet.items())
    c = data.subtree_com[0]
    com_err = float(np.hypot(c[0] - 0.03, c[1]))
    return {
        "iterations": ITER,
        "mean_step_us": float(np.mean(times)),
        "median_step_us": float(np.median(times)),
        "hand_error_m": float(hand_err),
        "foot_error_m": float(foot_err),
        "com_error_m": com_err,
        "min_gap_m": float(min_gap),
    }


def main() -> None:
    a = run_mimic()
    b = run_mink()
    print(f"{'collision' if COLLISION else 'no collision'}: {ITER} steps")
    print(f"{'':8} {'mean us/step':>13} {'median':>9} {'hand err m':>11} {'foot err m':>11} {'COM err m':>10} {'min gap m':>10}")
    for name, r in (("mimic", a), ("mink", b)):
        print(f"{name:8} {r['mean_step_us']:13.1f} {r['median_step_us']:9.1f} {r['hand_error_m']:11.2e} {r['foot_error_m']:11.2e} {r['com_error_m']:10.2e} {r['min_gap_m']:10.4f}")
    print(f"time ratio mink / mimic (median): {b['median_step_us'] / a['median_step_us']:.1f}")
    json.dump({"mimic": a, "mink": b}, sys.stdout if os.environ.get("IK_JSON") else open(os.devnull, "w"))


if __name__ == "__main__":
    main()
