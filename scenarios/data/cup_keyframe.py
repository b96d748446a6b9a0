"""Writes the keyframe `start` of `py-sims/models/scene_lift_cup.xml` (thesis Sec. 2.10.3 on the
HRP-4): the humanoid in the "stand" posture of hrp4.xml with its right arm in a pre-grasp
posture: the r_hand site 6 cm in front of the cup's grip at the grip's height, the hand
pointing forward (+x), palm down, its fingers curled to a fist that opens outward (-y), so
that the hand is 3 cm thick and reaches about 4.5 cm ahead of its site (the orientation the
scenario's IK then holds; with straight fingers the hand reached 14 cm ahead and caught the
table's underside, with the fist closed upward or downward the fingers caught the table's
underside or the shelf). Found
by damped least squares on the chest and right-arm joints (pelvis and legs as in "stand",
joint limits clamped); the residual is printed and must be below 0.1 mm / 1 mrad. The props
are at rest where the scene puts them. The controls are the joint positions.

    .venv/bin/python scenarios/data/cup_keyframe.py
"""
from __future__ import annotations

import pathlib

import mujoco
import numpy as np
from scene_keys import model_without_keyframes, write_keyframes

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE = ROOT / "py-sims" / "models" / "scene_lift_cup.xml"
PRE_GRASP = np.array([-0.06, 0.0, 0.0])  # from the cup's grip
# hand (site) to world: hand axis (-z) forward, palm normal (y) up, curl side (+x) outward (-y)
R_GRIP = np.array([[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
FIST = {"r_fingers": -1.3}
ARM = ["chest_pitch", "chest_yaw", "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
       "r_wrist_yaw", "r_wrist_pitch", "r_wrist_roll"]


def main() -> None:
    m = model_without_keyframes(SCENE)
    stand = mujoco.MjModel.from_xml_path(str(SCENE.with_name("hrp4.xml"))).key("stand")
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    d.qpos[: stand.qpos.size] = stand.qpos
    for j, v in FIST.items():
        d.qpos[m.jnt_qposadr[m.joint(j).id]] = v
    mujoco.mj_forward(m, d)
    target = d.site_xpos[m.site("cup_grasp").id] + PRE_GRASP
    jid = [m.joint(n).id for n in ARM]
    qadr, dadr = [int(m.jnt_qposadr[j]) for j in jid], [int(m.jnt_dofadr[j]) for j in jid]
    site = m.site("r_hand").id
    jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
    for _ in range(2000):
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        ep = target - d.site_xpos[site]
        R = d.site_xmat[site].reshape(3, 3)
        E = R_GRIP @ R.T
        er = 0.5 * np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
        mujoco.mj_jacSite(m, d, jp, jr, site)
        A = np.vstack([jp[:, dadr], jr[:, dadr]])
        dq = A.T @ np.linalg.solve(A @ A.T + 1e-4 * np.eye(6), np.concatenate([ep, er]))
        for k, a in enumerate(qadr):
            lo, hi = m.jnt_range[jid[k]]
            d.qpos[a] = np.clip(d.qpos[a] + 0.5 * dq[k], lo, hi)
    mujoco.mj_forward(m, d)
    print(f"start: r_hand at {np.round(d.site_xpos[site], 4)} (target {np.round(target, 4)}), "
          f"residual {np.linalg.norm(ep) * 1000:.3f} mm, {np.linalg.norm(er) * 1000:.3f} mrad, contacts {d.ncon}")
    assert np.linalg.norm(ep) < 1e-4 and np.linalg.norm(er) < 1e-3, "the pre-grasp posture is not reached"
    ctrl = [d.qpos[m.jnt_qposadr[m.actuator_trnid[a, 0]]] for a in range(m.nu)]
    fmt = lambda v: " ".join(f"{x:.6g}" for x in v)  # noqa: E731
    block = f'  <keyframe>\n    <key name="start" qpos="{fmt(d.qpos)}"\n         ctrl="{fmt(ctrl)}"/>\n  </keyframe>\n'
    write_keyframes(SCENE, block)
    print(f"wrote {SCENE}")


if __name__ == "__main__":
    main()
