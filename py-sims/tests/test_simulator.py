"""MujocoSim: shapes, names, substeps, state round trip, mocap, contacts and sensors,
checked against direct MuJoCo calls on the same model."""
from __future__ import annotations

import pathlib
import sys

import mujoco
import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from mimic_sims import MujocoSim, ShapeError, SimError, UnknownNameError, model_path  # noqa: E402


def test_substeps_match_plain_mj_step():
    sim = MujocoSim.from_name("iiwa7", keyframe="home", substeps=7)
    m = mujoco.MjModel.from_xml_path(str(model_path("iiwa7")))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    target = np.linspace(-0.3, 0.3, 7)
    sim.set_ctrl(target)
    d.ctrl[:] = target
    sim.step(3)
    for _ in range(21):
        mujoco.mj_step(m, d)
    assert sim.time == pytest.approx(21 * m.opt.timestep)
    assert sim.control_dt == pytest.approx(7 * m.opt.timestep)
    np.testing.assert_array_equal(sim.qpos, d.qpos)
    np.testing.assert_array_equal(sim.qvel, d.qvel)


def test_state_round_trip_replays_bit_for_bit():
    sim = MujocoSim.from_name("hrp4", keyframe="stand", substeps=5)
    sim.hold()
    sim.step(20)
    state = sim.get_state()
    assert state.shape == (sim.state_size,)
    sim.step(30)
    q_ref, v_ref = sim.qpos, sim.qvel
    sim.set_ctrl(np.zeros(sim.nu))  # state restore also restores the controls
    sim.set_state(state)
    sim.step(30)
    np.testing.assert_array_equal(sim.qpos, q_ref)
    np.testing.assert_array_equal(sim.qvel, v_ref)


def test_outputs_agree_with_mujoco_data():
    sim = MujocoSim.from_name("hrp4", keyframe="stand")
    d = sim.data
    pos, rot = sim.site_pose("l_hand")
    np.testing.assert_array_equal(pos, d.site("l_hand").xpos)
    np.testing.assert_array_equal(rot, d.site("l_hand").xmat.reshape(3, 3))
    assert sim.site_positions(["l_hand", "r_hand"]).shape == (2, 3)
    p, q = sim.body_pose("torso")
    np.testing.assert_array_equal(q, d.body("torso").xquat)
    np.testing.assert_array_equal(sim.com("pelvis"), d.subtree_com[sim.model.body("pelvis").id])
    knees = sim.joint_positions(["l_knee", "r_knee"])
    np.testing.assert_allclose(knees, [0.5, 0.5])
    assert sim.joint_velocities(["l_knee"]).shape == (1,)
    np.testing.assert_array_equal(sim.sensor("l_hand_pos"), pos)
    assert sim.sensor("com").shape == (3,)


def test_actuator_targets_by_name_and_hold():
    sim = MujocoSim.from_name("planar3", keyframe="home")
    sim.set_actuator_targets(["p3_a2"], [0.5])
    assert sim.ctrl[1] == 0.5
    sim.hold()
    np.testing.assert_allclose(sim.ctrl, sim.qpos)


def test_contact_flags():
    sim = MujocoSim.from_name("hrp4", keyframe="stand")
    sim.step(50)
    flags = sim.contact_flags(["l_sole_geom", "r_sole_geom", "head_geom"])
    assert flags.tolist() == [True, True, False]
    assert sim.contact_flags(["l_sole_geom"], other="floor").tolist() == [True]
    assert any({"floor", "l_sole_geom"} == {a, b} for a, b, _ in sim.contacts())


def test_mocap_pose_moves_body_at_once():
    sim = MujocoSim.from_name("cup")
    sim.set_mocap_pose("tcp_target", [0.5, 0.0, 0.5], [0.0, 0.0, 2.0, 0.0])
    p, q = sim.body_pose("tcp_target")
    np.testing.assert_allclose(p, [0.5, 0.0, 0.5])
    np.testing.assert_allclose(q, [0.0, 0.0, 1.0, 0.0])
    with pytest.raises(UnknownNameError, match="mocap body"):
        sim.set_mocap_pose("cup", [0, 0, 0])


def test_errors_are_typed_and_name_alternatives():
    sim = MujocoSim.from_name("planar3")
    with pytest.raises(UnknownNameError, match="p3_ee"):
        sim.site_pose("tool")
    with pytest.raises(UnknownNameError, match="home"):
        sim.reset("nokey")
    with pytest.raises(ShapeError, match=r"\(3,\)"):
        sim.set_ctrl([0.0, 1.0])
    with pytest.raises(ShapeError):
        sim.set_state(np.zeros(3))
    with pytest.raises(SimError):
        MujocoSim.from_name("robot9000")
    assert issubclass(UnknownNameError, KeyError) and issubclass(ShapeError, ValueError)
