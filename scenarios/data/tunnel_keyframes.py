"""Writes the keyframes `start_a`, `start_b`, `start_demo` of `py-sims/models/scene_button.xml`
(thesis Sec. 3.9.2 on the HRP-4): the humanoid standing in the "stand" posture of hrp4.xml at
(x, y) = BASE,
its left hand open and placed at one of the
scenario's start positions by damped least squares on the chest and left-arm joints (pelvis
and legs as in "stand", joint limits clamped; the residual is printed and must be below
0.1 mm). The controls are the joint positions (position servos hold the pose).

    .venv/bin/python scenarios/data/tunnel_keyframes.py
"""
from __future__ import annotations

import pathlib

import mujoco
import numpy as np
from scene_keys import model_without_keyframes, write_keyframes

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENE = ROOT / "py-sims" / "models" / "scene_button.xml"
# the robot stands 13 cm to the right of the scene's origin, so that its left shoulder
# (y = +0.17 in its own frame) lies behind the moved tunnel's axis (y = 0.04): standing at the
# origin, the forearm crossed the tunnel diagonally and wedged between its walls (measured)
BASE = (0.0, -0.13)
STARTS = {"start_a": (0.17, 0.00, 0.97), "start_b": (0.23, 0.33, 0.88), "start_demo": (0.20, 0.05, 0.95)}
ARM = ["chest_pitch", "chest_yaw", "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",
       "l_wrist_yaw", "l_wrist_pitch", "l_wrist_roll"]
# the hand's orientation (site to world), held by the scenario's IK below the hand's position:
# hand axis (-z) forward (+x), palm normal (y) sideways, thumb (+x) up: the open hand passes the
# tunnel on edge (3 cm wide) and presses the cap with its lower edge (uncontrolled, the fingers
# caught the table and the walls; flat, palm down, the 7 cm wide hand caught the walls)
R_HAND = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
FIST: dict[str, float] = {}  # the hand open: a fist (fingers bent sideways) wedged in the 12 cm tunnel


def main() -> None:
    m = model_without_keyframes(SCENE)
    stand = mujoco.MjModel.from_xml_path(str(SCENE.with_name("hrp4.xml"))).key("stand")
    d = mujoco.MjData(m)
    jid = [m.joint(n).id for n in ARM]
    qadr, dadr = [int(m.jnt_qposadr[j]) for j in jid], [int(m.jnt_dofadr[j]) for j in jid]
    site = m.site("l_hand").id
    keys = []
    for name, target in STARTS.items():
        d.qpos[:] = m.qpos0
        d.qpos[: stand.qpos.size] = stand.qpos
        d.qpos[0:2] = BASE
        for j, v in FIST.items():
            d.qpos[m.jnt_qposadr[m.joint(j).id]] = v
        jp, jr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        for _ in range(2000):
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            e = np.asarray(target) - d.site_xpos[site]
            E = R_HAND @ d.site_xmat[site].reshape(3, 3).T
            er = 0.5 * np.array([E[2, 1] - E[1, 2], E[0, 2] - E[2, 0], E[1, 0] - E[0, 1]])
            mujoco.mj_jacSite(m, d, jp, jr, site)
            A = np.vstack([jp[:, dadr], jr[:, dadr]])
            dq = A.T @ np.linalg.solve(A @ A.T + 1e-4 * np.eye(6), np.concatenate([e, er]))
            for k, a in enumerate(qadr):
                lo, hi = m.jnt_range[jid[k]]
                d.qpos[a] = np.clip(d.qpos[a] + 0.5 * dq[k], lo, hi)
        mujoco.mj_forward(m, d)
        err = float(np.linalg.norm(np.asarray(target) - d.site_xpos[site]))
        print(f"{name}: l_hand at {np.round(d.site_xpos[site], 4)}, residual {err * 1000:.3f} mm, "
              f"{np.linalg.norm(er) * 1000:.2f} mrad, contacts {d.ncon}")
        assert err < 1e-4 and np.linalg.norm(er) < 1e-2, f"{name}: the left hand does not reach {target} ({err} m)"
        ctrl = [d.qpos[m.jnt_qposadr[m.actuator_trnid[a, 0]]] for a in range(m.nu)]
        fmt = lambda v: " ".join(f"{x:.6g}" for x in v)  # noqa: E731
        keys.append(f'    <key name="{name}" qpos="{fmt(d.qpos)}"\n         ctrl="{fmt(ctrl)}"/>')
    block = "  <keyframe>\n" + "\n".join(keys) + "\n  </keyframe>\n"
    write_keyframes(SCENE, block)
    print(f"wrote {SCENE}")


if __name__ == "__main__":
    main()
