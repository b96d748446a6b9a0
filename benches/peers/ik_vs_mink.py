"""Humanoid differential IK, mimic-control vs mink (MuJoCo differential IK, QP), on the same
model (py-sims/models/hrp4.xml) and tasks: both soles' pose held, COM x-y to (0.03, 0), both
hands to (0.4, +-0.3, 1.0) m, 100 steps from qpos0. Prints time per step and final task
errors of both, and the time ratio, measured in the same run.

mimic solves the tasks as strict priorities (null-space cascade, Sec. 3.4.1); mink as one
weighted QP (costs: feet 1e3, COM 1e2, hands 1), which is its documented way of expressing
priorities. Run through scripts/bench-ik-peers.sh.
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


def run_mimic() -> dict:
    prebuilt = os.environ.get("IK_HRP4_BIN")  # an already built `ik_hrp4` example
    cmd = [prebuilt] if prebuilt else ["cargo", "run", "--release", "-q", "-p", "mimic-control", "--example", "ik_hrp4", "--"]
    out = subprocess.run([*cmd, str(ITER)], cwd=REPO, check=True, capture_output=True, text=True)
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
    hands = {"l_hand": np.array([0.4, 0.3, 1.0]), "r_hand": np.array([0.4, -0.3, 1.0])}
    for s, p in hands.items():
        t = mink.FrameTask(s, "site", position_cost=1.0, orientation_cost=0.0)
        t.set_target(mink.SE3.from_translation(p))
        tasks.append(t)
    times = []
    for _ in range(ITER):
        t0 = time.perf_counter()
        vel = mink.solve_ik(cfg, tasks, 1.0, solver="daqp", damping=1e-4)
        cfg.integrate_inplace(vel, 1.0)
        times.append((time.perf_counter() - t0) * 1e6)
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
    }


def main() -> None:
    a = run_mimic()
    b = run_mink()
    print(f"{'':8} {'mean us/step':>13} {'median':>9} {'hand err m':>11} {'foot err m':>11} {'COM err m':>10}")
    for name, r in (("mimic", a), ("mink", b)):
        print(f"{name:8} {r['mean_step_us']:13.1f} {r['median_step_us']:9.1f} {r['hand_error_m']:11.2e} {r['foot_error_m']:11.2e} {r['com_error_m']:10.2e}")
    print(f"time ratio mink / mimic (median): {b['median_step_us'] / a['median_step_us']:.1f}")
    json.dump({"mimic": a, "mink": b}, sys.stdout if os.environ.get("IK_JSON") else open(os.devnull, "w"))


if __name__ == "__main__":
    main()
