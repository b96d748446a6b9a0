"""The MJCF models in py-sims/models against the numbers they were built from.

Sources: the thesis (Sec. 2.10.1 volleyball robot and 1.60 x 0.80 m table, Sec. 2.10.2 HRP-4:
1.51 m, about 39 kg, 34 articulated joints, Sec. 3.9.2 button and tunnel), KUKA LBR iiwa 14
data-sheet figures (link offsets, ranges, torques) and HRP-4 published proportions. Each robot
also has to stand still under its hold controller (position servos targeting the posture).
"""
from __future__ import annotations

import math
import pathlib
import sys

import mujoco
import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
try:
    from mimic_sims import MujocoSim, model_path
except ImportError:  # not installed: use the source tree
    sys.path.insert(0, str(REPO / "py-sims"))
    from mimic_sims import MujocoSim, model_path


def load(name: str) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(model_path(name)))


def deg_range(m: mujoco.MjModel, joint: str) -> tuple[float, float]:
    lo, hi = np.degrees(m.joint(joint).range)
    return float(lo), float(hi)


def subtree_mass(m: mujoco.MjModel, body: str) -> float:
    return float(m.body_subtreemass[m.body(body).id])


def anchors_at_qpos0(m: mujoco.MjModel) -> mujoco.MjData:
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    return d


def run(sim: MujocoSim, seconds: float) -> None:
    sim.step(int(round(seconds / sim.control_dt)))


def hold_and_run(sim: MujocoSim, seconds: float) -> None:
    """Targets := the present posture (once), then simulate."""
    sim.hold()
    run(sim, seconds)


# ----- planar 3-DOF arm ------------------------------------------------------------------
def test_planar3_structure():
    m = load("planar3")
    assert (m.nq, m.nv, m.nu) == (3, 3, 3)
    assert all(m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE for j in range(3))
    np.testing.assert_allclose(m.jnt_axis, np.tile([0, 0, 1], (3, 1)))  # planar: parallel axes
    assert subtree_mass(m, "world") == pytest.approx(7.0)
    d = anchors_at_qpos0(m)
    np.testing.assert_allclose(np.diff(d.xanchor[:, 0]), [0.35, 0.30])
    assert d.site("p3_ee").xpos[0] == pytest.approx(0.76)  # reach 0.35 + 0.30 + 0.11
    for j, lim in zip(["p3_j1", "p3_j2", "p3_j3"], [150, 150, 120]):
        assert deg_range(m, j) == pytest.approx((-lim, lim), abs=1e-4)
    np.testing.assert_allclose(m.actuator_forcerange[:, 1], [30, 20, 8])
    plate = m.geom("p3_plate")
    assert plate.size[1] * 2 == pytest.approx(0.16)  # flat plate, 16 cm wide


def test_planar3_holds_still():
    sim = MujocoSim.from_name("planar3", keyframe="home", substeps=10)
    q0 = sim.qpos
    hold_and_run(sim, 2.0)
    assert np.abs(sim.qpos - q0).max() < 1e-6
    assert np.abs(sim.qvel).max() < 1e-6


# ----- 7-DOF arm -------------------------------------------------------------------------
def test_iiwa7_structure():
    m = load("iiwa7")
    assert (m.nq, m.nv, m.nu) == (7, 7, 7)
    assert 25.0 < subtree_mass(m, "world") < 32.0
    d = anchors_at_qpos0(m)
    z = d.xanchor[:, 2]
    flange = d.site("iiwa_flange").xpos[2]
    # link offsets d = 0.36 (base to axis 2), 0.42 (2 to 4), 0.40 (4 to 6), 0.126 (6 to flange)
    assert z[1] == pytest.approx(0.36)
    assert z[3] - z[1] == pytest.approx(0.42)
    assert z[5] - z[3] == pytest.approx(0.40)
    assert flange - z[5] == pytest.approx(0.126)
    axes = np.abs(m.jnt_axis)
    np.testing.assert_allclose(axes[0::2], np.tile([0, 0, 1], (4, 1)))  # 1, 3, 5, 7 about z
    np.testing.assert_allclose(axes[1::2], np.tile([0, 1, 0], (3, 1)))  # 2, 4, 6 about y
    for j, lim in enumerate([170, 120, 170, 120, 170, 120, 175]):
        assert deg_range(m, f"iiwa_j{j + 1}") == pytest.approx((-lim, lim))
    np.testing.assert_allclose(m.actuator_forcerange[:, 1], [320, 320, 176, 176, 110, 40, 40])


def test_iiwa7_holds_still():
    sim = MujocoSim.from_name("iiwa7", keyframe="home", substeps=5)
    q_key = sim.qpos
    hold_and_run(sim, 1.0)  # settles against gravity (finite servo stiffness)
    q1 = sim.qpos
    run(sim, 2.0)
    assert np.abs(sim.qpos - q_key).max() < 0.03
    assert np.abs(sim.qpos - q1).max() < 1e-4
    assert np.abs(sim.qvel).max() < 1e-4


# ----- HRP-4-class humanoid ----------------------------------------------------------------
HRP4_JOINTS = (
    [f"{s}_{j}" for s in "lr" for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")]
    + ["chest_pitch", "chest_yaw", "neck_yaw", "neck_pitch"]
    + [f"{s}_{j}" for s in "lr" for j in ("shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
                                          "wrist_yaw", "wrist_pitch", "wrist_roll", "thumb", "fingers")]
)


def test_hrp4_dofs_and_actuators():
    m = load("hrp4")
    assert len(HRP4_JOINTS) == 34
    assert m.jnt_type[0] == mujoco.mjtJoint.mjJNT_FREE  # free-floating base
    assert (m.nq, m.nv, m.nu) == (7 + 34, 6 + 34, 34)
    assert [m.joint(j).name for j in range(1, m.njnt)] == HRP4_JOINTS
    for a in range(m.nu):  # one position servo per joint, torque-limited, targets within range
        assert m.actuator_gainprm[a, 0] > 0 and m.actuator_biasprm[a, 1] < 0
        assert m.actuator_forcelimited[a]
        j = m.actuator_trnid[a, 0]
        np.testing.assert_allclose(m.actuator_ctrlrange[a], m.jnt_range[j])


def test_hrp4_masses():
    m = load("hrp4")
    total = subtree_mass(m, "world")
    assert total == pytest.approx(37.64)
    assert abs(total - 39.0) < 2.5  # "about 39 kg"
    assert m.body("pelvis").mass[0] == pytest.approx(6.9)
    for s in "lr":
        assert subtree_mass(m, f"{s}_hip_yaw_link") == pytest.approx(7.4)
        assert subtree_mass(m, f"{s}_shoulder_pitch_link") == pytest.approx(3.7)
    assert subtree_mass(m, "neck_link") == pytest.approx(0.64)
    torso = subtree_mass(m, "waist") - subtree_mass(m, "neck_link") - 2 * 3.7
    assert torso == pytest.approx(7.9)


def test_hrp4_proportions_and_height():
    m = load("hrp4")
    d = anchors_at_qpos0(m)
    a = {m.joint(j).name: d.xanchor[j] for j in range(m.njnt)}
    sole = d.site("l_sole").xpos
    assert a["l_hip_yaw"][1] - a["r_hip_yaw"][1] == pytest.approx(0.175)
    assert a["l_hip_pitch"][2] - a["l_knee"][2] == pytest.approx(0.358)
    assert a["l_knee"][2] - a["l_ankle_pitch"][2] == pytest.approx(0.341)
    assert a["l_ankle_pitch"][2] - sole[2] == pytest.approx(0.093)
    sole_geom = m.geom("l_sole_geom")
    np.testing.assert_allclose(2 * sole_geom.size[:2], [0.224, 0.130])
    assert a["chest_pitch"][2] - d.body("pelvis").xpos[2] == pytest.approx(0.197)
    assert a["l_shoulder_pitch"][1] - a["r_shoulder_pitch"][1] == pytest.approx(0.34)
    assert a["l_shoulder_pitch"][2] - a["chest_pitch"][2] == pytest.approx(0.285)
    assert a["l_shoulder_pitch"][2] - a["l_elbow"][2] == pytest.approx(0.283)
    assert a["l_elbow"][2] - a["l_wrist_yaw"][2] == pytest.approx(0.234)
    # height: lowest point of the soles to the top of the head, standing straight at qpos0
    head = m.geom("head_geom")
    top = d.geom_xpos[head.id][2] + head.size[0]
    bottom = d.geom_xpos[sole_geom.id][2] - sole_geom.size[2]
    assert bottom == pytest.approx(0.0, abs=1e-9)
    assert top - bottom == pytest.approx(1.51, abs=0.005)
    for name in ("l_hand", "r_hand", "l_sole", "r_sole", "head"):
        assert m.site(name).id >= 0


@pytest.mark.parametrize("joint, lo, hi", [
    ("l_knee", 0.7, 124.7), ("r_knee", 0.7, 124.7),
    ("l_shoulder_pitch", -147, 60), ("r_shoulder_pitch", -147, 60),
    ("l_elbow", -123, 2), ("r_elbow", -123, 2),
    ("l_shoulder_roll", -10, 95), ("r_shoulder_roll", -95, 10),
    ("l_hip_pitch", -110, 30), ("chest_pitch", -10, 60),
])
def test_hrp4_joint_ranges(joint, lo, hi):
    assert deg_range(load("hrp4"), joint) == pytest.approx((lo, hi), abs=1e-9)


def test_hrp4_no_self_collision_when_standing():
    sim = MujocoSim.from_name("hrp4", keyframe="stand")
    robot_geoms = {"floor"}
    touching = [(a, b) for a, b, _ in sim.contacts() if a not in robot_geoms and b not in robot_geoms]
    assert touching == []


def test_hrp4_stands_still_for_5_s():
    sim = MujocoSim.from_name("hrp4", keyframe="stand", substeps=5)
    pelvis0, _ = sim.body_pose("pelvis")
    sim.hold()
    for _ in range(10):  # 10 x 0.5 s
        sim.step(int(0.5 / sim.control_dt))
        pelvis, quat = sim.body_pose("pelvis")
        assert pelvis[2] > pelvis0[2] - 0.02, "fell"
        up = sim.data.xmat[sim.model.body("pelvis").id].reshape(3, 3)[:, 2]
        assert up[2] > math.cos(math.radians(3)), "pelvis tilted"
    assert sim.time == pytest.approx(5.0)
    for side in "lr":
        _, rot = sim.site_pose(f"{side}_sole")
        assert rot[2, 2] > math.cos(math.radians(1)), "foot not flat"
        assert sim.contact_flags([f"{side}_sole_geom"], other="floor")[0]
    com = sim.com("pelvis")
    soles = sim.site_positions(["l_sole", "r_sole"])
    assert soles[:, 0].min() - 0.092 < com[0] < soles[:, 0].max() + 0.132  # over the feet
    assert abs(com[1]) < 0.0875
    assert np.abs(sim.qvel).max() < 1e-3


# ----- scenes ----------------------------------------------------------------------------
def test_airhockey_scene():
    m = load("airhockey")
    surface = m.geom("table_surface")
    np.testing.assert_allclose(2 * surface.size[:2], [1.60, 0.80])
    table = m.body("airhockey_table").pos
    assert m.geom("net").pos[0] + table[0] == pytest.approx(table[0])  # net at the middle
    g = m.opt.gravity
    assert math.degrees(math.atan2(-g[1], -g[2])) == pytest.approx(15.0, abs=0.01)
    assert np.linalg.norm(g) == pytest.approx(9.81, abs=1e-3)
    assert m.body("puck").mass[0] == pytest.approx(0.02)
    assert m.joint("puck_free").type == mujoco.mjtJoint.mjJNT_FREE
    # the plate can hit the puck, the links cannot touch the table
    plate, puck = m.geom("p3_plate"), m.geom("puck_geom")
    assert (plate.contype & puck.conaffinity) or (puck.contype & plate.conaffinity)
    assert not (plate.contype & surface.conaffinity) and not (surface.contype & plate.conaffinity)
    sim = MujocoSim.from_name("airhockey", keyframe="home", substeps=10)
    q_arm = sim.qpos[:3]
    hold_and_run(sim, 1.0)  # settles against the in-plane gravity 9.81 sin 15 m/s^2
    q1 = sim.qpos[:3]
    run(sim, 1.0)
    assert np.abs(sim.qpos[:3] - q_arm).max() < 0.01
    assert np.abs(sim.qpos[:3] - q1).max() < 1e-5
    puck_pos, _ = sim.body_pose("puck")
    assert puck_pos[1] < 0.5  # slid down the tilted table


def test_bin_litter_scene():
    m = load("bin_litter")
    for body in ("table", "bin", "garbage_bag", "book"):
        assert m.body(body).id > 0
    # the props are dynamic bodies with mass (free joints), grasped by inactive welds
    for body, mass in (("bin", 0.41), ("garbage_bag", 0.25), ("book", 0.5)):
        assert m.body(body).mocapid[0] < 0
        assert m.body(body).subtreemass[0] == pytest.approx(mass)
    for eq in ("bin_grasp", "bag_grasp_l", "bag_grasp_r"):
        assert m.equality(eq).active0[0] == 0
    for key in ("adaptation", "imitation"):
        sim = MujocoSim.from_name("bin_litter", keyframe=key, substeps=5)
        grips = sim.site_positions(["bag_grip_l", "bag_grip_r"])
        assert np.linalg.norm(grips[0] - grips[1]) == pytest.approx(0.20)  # the grips 0.20 m apart
        start = {b: sim.body_pose(b)[0] for b in ("bin", "garbage_bag", "book")}
        hold_and_run(sim, 1.0)
        assert sim.body_pose("pelvis")[0][2] > 0.74  # the humanoid stands beside the table
        for b, p0 in start.items():  # the props rest on their supports
            assert np.linalg.norm(sim.body_pose(b)[0] - p0) < 1e-3, b


def test_button_scene_and_mocap():
    sim = MujocoSim.from_name("button", keyframe="stand", substeps=5)
    walls = sim.model.geom("tunnel_box_l"), sim.model.geom("tunnel_box_r")
    gap = (walls[0].pos[1] - walls[0].size[1]) - (walls[1].pos[1] + walls[1].size[1])
    assert gap == pytest.approx(0.12)
    assert sim.model.joint("button_press").type == mujoco.mjtJoint.mjJNT_SLIDE
    sim.set_mocap_pose("hand_target", [0.5, 0.1, 0.9])
    np.testing.assert_allclose(sim.body_pose("hand_target")[0], [0.5, 0.1, 0.9])
    hold_and_run(sim, 0.5)
    assert sim.sensor("button_depth")[0] == pytest.approx(0.0, abs=2e-3)


def test_cup_scene():
    sim = MujocoSim.from_name("cup", keyframe="home", substeps=5)
    assert sim.model.body("cup").mass[0] == pytest.approx(0.25)
    hold_and_run(sim, 1.0)
    cup, _ = sim.body_pose("cup")
    assert cup[2] == pytest.approx(0.25, abs=0.01)  # resting on the table
    assert not any("iiwa" in a and "iiwa" in b for a, b, _ in sim.contacts())


# ----- servo tracking ----------------------------------------------------------------------
@pytest.mark.parametrize("name, key, joints, step, seconds, tol", [
    ("planar3", "home", ["p3_j1", "p3_j2", "p3_j3"], 0.2, 0.5, 0.01),
    ("iiwa7", "home", [f"iiwa_j{i}" for i in range(1, 8)], 0.1, 0.5, 0.02),
    ("hrp4", "stand", ["l_shoulder_pitch", "r_shoulder_pitch", "l_elbow", "r_elbow",
                       "chest_yaw", "neck_yaw", "l_wrist_roll"], -0.2, 0.5, 0.02),
])
def test_position_servos_track_a_step(name, key, joints, step, seconds, tol):
    """A 0.1-0.2 rad step in the targets is reached within `tol` after `seconds`."""
    sim = MujocoSim.from_name(name, keyframe=key, substeps=5)
    sim.hold()
    run(sim, 0.5)
    start = sim.joint_positions(joints)
    target = start + step
    sim.set_actuator_targets([f"{j}_act" if name == "hrp4" else j.replace("_j", "_a") for j in joints],
                             target)
    run(sim, seconds)
    assert np.abs(sim.joint_positions(joints) - target).max() < tol
    if name == "hrp4":
        assert sim.body_pose("pelvis")[0][2] > 0.74  # still standing
