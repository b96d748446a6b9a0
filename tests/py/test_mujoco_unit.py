"""The MuJoCo adapter (adapters/mimic_adapters/mujoco_unit.py): in-process and across
processes (bitwise equal), step tracking, rollback, contacts, mocap, rendering skip, errors."""

import logging
import os
import subprocess
import sys
import textwrap

import mimic
import numpy as np
import pytest

from conftest import REPO

from mimic_adapters.mujoco_unit import MujocoUnit, MujocoUnitError

EXAMPLE = REPO / "adapters" / "examples" / "planar3_hold.toml"
MODULE = "mimic_adapters.mujoco_unit:MujocoUnit"


def example(tmp_path, port):
    text = EXAMPLE.read_text().replace("tcp/127.0.0.1:17560", f"tcp/127.0.0.1:{port}")
    path = tmp_path / f"planar3_{port}.toml"
    path.write_text(text)
    return path


def cli(mimic_bin, path, out, **env):
    return subprocess.run(
        [mimic_bin, "run", str(path), "--out", str(out), "-q"],
        capture_output=True, text=True, timeout=60,
        env={**os.environ, "MIMIC_PYTHON": sys.executable, **env},
    )


def system(tmp_path, name, step="0.01", params='model = "planar3", keyframe = "home", substeps = 10', stop="1.5", extra=""):
    text = textwrap.dedent(f"""
        [system]
        stop = {stop}
        step = {step}
        [[units]]
        name = "target"
        kind = "signal"
        parameters = {{ shape = "step", offset = 1.2, amplitude = -0.7, t0 = 0.1 }}
        [[units]]
        name = "arm"
        kind = "python"
        module = "{MODULE}"
        parameters = {{ {params} }}
        [[connections]]
        from = "target.y"
        to = "arm.ctrl[0]"
        [[recorders]]
        file = "arm.csv"
        variables = ["target.y", "arm.q", "arm.qd"]
    """) + extra
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


def test_example_is_bitwise_equal_in_process_and_across_processes(tmp_path, mimic_bin):
    inproc = mimic.System.load(str(example(tmp_path, 17561))).run(out=str(tmp_path / "a"))
    rec = inproc["recordings"]["planar3.csv"]
    assert {"arm.q[0]", "arm.q[2]", "arm.qd[1]", "arm.p3_ee.pos[0]", "arm.com[2]"} <= set(rec)
    assert len(rec["time"]) == 101 and inproc["summary"]["steps"] == 100
    run = cli(mimic_bin, example(tmp_path, 17562), tmp_path / "b")
    assert run.returncode == 0, run.stderr
    a = (tmp_path / "a" / "planar3.csv").read_bytes()
    assert a == (tmp_path / "b" / "planar3.csv").read_bytes(), "the MuJoCo unit differs across processes"


def test_arm_tracks_a_step_target(tmp_path):
    rec = mimic.System.load(str(system(tmp_path, "track"))).run(out=str(tmp_path / "o"))["recordings"]["arm.csv"]
    t, q0 = rec["time"], rec["arm.q[0]"]
    assert rec["target.y"][-1] == 0.5
    assert np.all(np.abs(q0[t <= 0.1] - 1.2) < 0.02), "holds the home posture before the step"
    late = t >= 1.0
    assert np.max(np.abs(q0[late] - 0.5)) < 5e-3, "settles on the new target"
    assert np.max(np.abs(rec["arm.q[1]"][late] + 1.4)) < 5e-3 and np.max(np.abs(rec["arm.q[2]"][late] - 0.2)) < 5e-3
    assert np.max(np.abs(rec["arm.qd[0]"][late])) < 0.05
    # the outputs at t are the state at t: q(0) is the keyframe
    assert rec["arm.q[0]"][0] == 1.2 and rec["arm.q[1]"][0] == -1.4


def test_save_step_restore_step_is_identical():
    u = MujocoUnit(model="planar3", keyframe="home", substeps=10, sites=["p3_ee"], orientation="both",
                   sensors=["p3_ee_linvel"], com=True)
    u.setup(0.0, None)
    u.set("ctrl", np.array([0.3, -1.0, 0.5]))
    for k in range(5):
        u.do_step(0.01 * k, 0.01)
    saved = u.save_state()
    names = [v.name for v in u.describe() if v.causality == "output"]

    def run():
        u.set("ctrl", np.array([0.1, -0.8, 0.0]))  # changed inside the replayed interval
        for k in range(5, 25):
            u.do_step(0.01 * k, 0.01)
        return {n: u.get(n).copy() for n in names}

    first = run()
    u.restore_state(saved)
    assert np.array_equal(u.get("ctrl"), [0.3, -1.0, 0.5]), "controls are part of the state"
    again = run()
    for n in names:
        assert np.array_equal(first[n], again[n]), n
    assert u.can_get_and_set_state and not u.can_handle_variable_step_size


def test_variables_and_defaults():
    u = MujocoUnit(model="planar3", keyframe="home", sites=["p3_ee"], bodies=["p3_link3"], orientation="rot",
                   sensors=["p3_ee_pos"], com=True, contacts=[["p3_plate", "p3_base_geom"]])
    desc = {v.name: v for v in u.describe()}
    assert list(desc) == ["q", "qd", "ctrl", "force", "p3_ee.pos", "p3_ee.rot", "p3_link3.pos", "p3_link3.quat",
                          "p3_ee_pos", "com", "contacts"]
    assert desc["q"].shape == (3,) and desc["ctrl"].causality == "input" and desc["p3_ee.rot"].shape == (9,)
    assert np.array_equal(desc["ctrl"].start, [1.2, -1.4, 0.2]) and np.array_equal(desc["q"].start, [1.2, -1.4, 0.2])
    assert np.allclose(u.get("p3_ee.pos"), u.get("p3_ee_pos"))
    sub = MujocoUnit(model="planar3", joints=["p3_j3", "p3_j1"], actuators=["p3_a2"])
    assert [v.name for v in sub.describe()] == ["q", "qd", "ctrl", "force"]
    assert sub.describe()[0].shape == (2,) and sub.describe()[2].shape == (1,)
    u.setup(0.0, None)
    u.do_step(0.0, 0.005)  # no substeps given: derived from the first step
    assert u.substeps == 5
    held = MujocoUnit(model="hrp4", keyframe="stand", hold=True)  # position servos target the present pose
    assert held.get("q").shape == (34,), "the free joint of the base is not in q"
    assert np.array_equal(held.get("ctrl"), held.get("q")) and held.get("q")[3] == 0.5


def test_contacts_and_mocap():
    u = MujocoUnit(model="airhockey", contacts=[["puck_geom", "table_surface"], ["puck_geom", "net"]])
    u.setup(0.0, None)
    for k in range(20):
        u.do_step(0.002 * k, 0.002)
    assert list(u.get("contacts")) == [1.0, 0.0]
    cup = MujocoUnit(model="cup", mocap=["tcp_target"], bodies=["tcp_target"])
    names = [v.name for v in cup.describe() if v.causality == "input"]
    assert names == ["ctrl", "tcp_target.mocap_pos", "tcp_target.mocap_quat"]
    cup.setup(0.0, None)
    cup.set("tcp_target.mocap_pos", np.array([0.5, 0.1, 0.3]))
    cup.set("tcp_target.mocap_quat", np.array([2.0, 0.0, 0.0, 0.0]))
    cup.do_step(0.0, 0.002)
    assert np.allclose(cup.get("tcp_target.pos"), [0.5, 0.1, 0.3]) and np.allclose(cup.get("tcp_target.quat"), [1, 0, 0, 0])
    with pytest.raises(MujocoUnitError, match=r"body 'cup' is not a mocap body \(mocap bodies: tcp_target\)"):
        MujocoUnit(model="cup", mocap=["cup"])


@pytest.mark.parametrize("kind,params", [("joint", {"joints": ["p3_j9"]}), ("site", {"sites": ["tip"]}),
                                         ("actuator", {"actuators": ["a1"]}), ("sensor", {"sensors": ["imu"]}),
                                         ("geom", {"contacts": [["p3_plate", "floor"]]})])
def test_unknown_names_list_the_valid_ones(kind, params):
    with pytest.raises(MujocoUnitError, match=f"no {kind} named '.*' \\(valid: .*p3_") as e:
        MujocoUnit(model="planar3", **params)
    assert "planar3.xml" in str(e.value)


def test_unknown_name_in_a_system_file(tmp_path):
    path = system(tmp_path, "badjoint", params='model = "planar3", joints = ["p3_j1", "elbow"]')
    with pytest.raises(mimic.SystemFileError, match=r"no joint named 'elbow' \(valid: p3_j1, p3_j2, p3_j3\)"):
        mimic.System.load(str(path))
    path = system(tmp_path, "badmodel", params='model = "no_such_arm.xml"')
    with pytest.raises(mimic.SystemFileError, match="shipped: airhockey, .*planar3"):
        mimic.System.load(str(path))


def test_model_file_relative_to_the_system_file(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "models" / "my_arm.xml").write_text((REPO / "py-sims" / "models" / "planar3.xml").read_text())
    path = system(tmp_path, "relative", params='model = "models/my_arm.xml", keyframe = "home", substeps = 10', stop="0.1")
    rec = mimic.System.load(str(path)).run(out=str(tmp_path / "o"))["recordings"]["arm.csv"]
    assert len(rec["time"]) == 11


def test_wrong_ctrl_length_and_unknown_input():
    u = MujocoUnit(model="planar3")
    with pytest.raises(MujocoUnitError, match=r"ctrl \(actuators p3_a1, p3_a2, p3_a3\) has 2 element\(s\), expected 3"):
        u.set("ctrl", [0.1, 0.2])
    with pytest.raises(MujocoUnitError, match="not finite"):
        u.set("ctrl", [0.1, np.nan, 0.0])
    with pytest.raises(MujocoUnitError, match=r"no input named 'q' \(inputs: ctrl\)"):
        u.set("q", [0.0, 0.0, 0.0])


def test_substeps_mismatch_is_a_clear_error(tmp_path):
    path = system(tmp_path, "mismatch", step="0.005")
    with pytest.raises(mimic.RunError, match=r"dt = 0.005 s must equal substeps \* timestep = 10 \* 0.001 s = 0.01 s"):
        mimic.System.load(str(path)).run(out=str(tmp_path / "o"))
    u = MujocoUnit(model="hrp4")
    with pytest.raises(MujocoUnitError, match=r"dt = 0.003 s is not a whole multiple of the model timestep 0.002 s"):
        u.do_step(0.0, 0.003)


def test_render_is_skipped_with_a_logged_reason_without_headless_gl(tmp_path, monkeypatch, caplog):
    monkeypatch.delenv("MUJOCO_GL", raising=False)
    u = MujocoUnit(model="planar3", render=str(tmp_path / "frames"), render_every=2)
    u.setup(0.0, None)
    with caplog.at_level(logging.WARNING, logger="mimic_adapters.mujoco_unit"):
        for k in range(4):
            u.do_step(0.001 * k, 0.001)
    assert "MUJOCO_GL=unset" in u.render_skipped
    assert sum("rendering skipped" in r.getMessage() for r in caplog.records) == 1, "logged once"
    assert not (tmp_path / "frames").exists()
    u.terminate()


def test_render_skip_across_processes_keeps_the_run(tmp_path, mimic_bin):
    """A GL backend that cannot start (osmesa is not installed here) only skips rendering."""
    path = example(tmp_path, 17563)
    path.write_text(path.read_text().replace("com = true }", f'com = true, render = "{tmp_path / "frames"}" }}'))
    run = cli(mimic_bin, path, tmp_path / "o", MUJOCO_GL="osmesa" if os.environ.get("MUJOCO_GL") != "osmesa" else "glx")
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "o" / "planar3.csv").exists()
    if not (tmp_path / "frames").exists():
        assert "rendering skipped" in run.stderr, run.stderr


def test_render_frames_with_egl(tmp_path):
    """Offscreen frames where EGL works (a subprocess: MuJoCo picks its GL backend at import)."""
    code = textwrap.dedent(f"""
        from mimic_adapters.mujoco_unit import MujocoUnit
        u = MujocoUnit(model="planar3", keyframe="home", substeps=10, render=r"{tmp_path / 'frames'}",
                       render_every=2, render_width=64, render_height=48)
        u.setup(0.0, None)
        for k in range(4):
            u.do_step(0.01 * k, 0.01)
        u.terminate()
        print("SKIPPED" if u.render_skipped else "RENDERED", u.render_skipped)
    """)
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         env={**os.environ, "MUJOCO_GL": "egl"})
    assert run.returncode == 0, run.stderr
    if run.stdout.startswith("SKIPPED"):
        pytest.skip(f"no EGL here: {run.stdout}")
    frames = sorted(p.name for p in (tmp_path / "frames").iterdir())
    assert frames == ["frame_000000.png", "frame_000001.png"]


LIFT_CUP = str(REPO / "py-sims" / "models" / "scene_lift_cup.xml")


def test_grasp_weld_closes_only_within_reach_holds_the_pose_and_opens_on_release():
    """`grasps`: the weld closes only when the sites are within `within` and it is requested,
    keeps the relative pose of its closing, survives a save/restore, and opens on release (the
    cup then falls); `com = "pelvis"` is the robot's COM without the props."""
    u = MujocoUnit(model=LIFT_CUP, keyframe="start", hold=True, substeps=5, sites=["r_hand", "cup_grasp"],
                   bodies=["cup"], grasps=[["grasp", "r_hand", "cup_grasp", 0.005]], com="pelvis")
    u.setup(0.0, None)
    whole = u.d.subtree_com[0].copy()
    assert np.linalg.norm(u.get("com") - whole) > 1e-3, "the props move the whole model's COM"
    u.set("grasp.request", [1.0])
    u.do_step(0.0, 0.01)
    assert u.get("grasp.distance")[0] > 0.05 and u.get("grasp.active")[0] == 0.0, "6 cm away: never closes"
    # bring the cup's grip 2 mm off the hand site (a test move, not a scenario's)
    m, d = u.m, u.d
    adr = m.jnt_qposadr[m.joint("cup_free").id]
    grip = d.site_xpos[m.site("cup_grasp").id] - d.xpos[m.body("cup").id]
    d.qpos[adr:adr + 3] = d.site_xpos[m.site("r_hand").id] - grip + [0.002, 0.0, 0.0]
    d.qvel[:] = 0.0
    import mujoco
    mujoco.mj_forward(m, d)
    u.do_step(0.01, 0.01)
    assert u.get("grasp.active")[0] == 1.0
    rel = lambda: u.get("grasp.distance")[0]  # noqa: E731
    rel0 = rel()
    assert rel0 <= 0.005
    state = u.save_state()
    for k in range(20):
        u.do_step(0.02 + 0.01 * k, 0.01)
    assert abs(rel() - rel0) < 5e-4, "the weld holds the relative pose of its closing"
    after = u.get("cup.pos")
    u.restore_state(state)
    for k in range(20):
        u.do_step(0.02 + 0.01 * k, 0.01)
    np.testing.assert_array_equal(u.get("cup.pos"), after)
    u.set("grasp.request", [0.0])
    z = u.get("cup.pos")[2]
    for k in range(20):
        u.do_step(0.3 + 0.01 * k, 0.01)
    assert u.get("grasp.active")[0] == 0.0 and u.get("cup.pos")[2] < z - 0.05, "released, the cup falls"
    with pytest.raises(MujocoUnitError, match="each entry is"):
        MujocoUnit(model=LIFT_CUP, grasps=[["grasp", "r_hand"]])
    with pytest.raises(MujocoUnitError, match="no equality named 'grip'"):
        MujocoUnit(model=LIFT_CUP, grasps=[["grip", "r_hand", "cup_grasp", 0.005]])
    with pytest.raises(MujocoUnitError, match="within must be > 0"):
        MujocoUnit(model=LIFT_CUP, grasps=[["grasp", "r_hand", "cup_grasp", 0.0]])


def test_distances_between_bodies_and_their_contacts():
    """`distances`: MuJoCo's signed distance (mj_geomDistance) and the contact count between two
    bodies' colliding geoms; a book lying on the table touches it, the bin on its stand does
    not touch the book; a name that is neither a body nor a geom is refused."""
    model = str(REPO / "py-sims" / "models" / "scene_bin_litter.xml")
    u = MujocoUnit(model, substeps=5, keyframe="adaptation", hold=True,
                   distances=[["bin", "book"], ["book", "table_top"]])
    u.setup(0.0, None)
    u.do_step(0.0, 0.01)
    d, c = u.get("distances"), u.get("distance_contacts")
    assert d[0] > 0.02 and c[0] == 0, (d, c)
    assert abs(d[1]) < 1e-3 and c[1] >= 1, (d, c)
    with pytest.raises(MujocoUnitError, match="'nothing' is neither a body nor a geom"):
        MujocoUnit(model, distances=[["bin", "nothing"]])
    with pytest.raises(MujocoUnitError, match="each entry is"):
        MujocoUnit(model, distances=[["bin"]])
