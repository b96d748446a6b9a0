"""Headless rendering for the MuJoCo reports (issue 20): `mimic_sims.render` (offscreen frames
at recorded states, in a child process) and `scenarios/reports/_render.py` (contact sheet,
MP4). Frames are few and small (96 x 72) so this file runs in a few seconds."""

import sys

import numpy as np
import pytest
from conftest import REPO

sys.path.insert(0, str(REPO / "scenarios" / "reports"))

from _render import Strip, contact_sheet, pick_times, qpos_columns, render_sheet  # noqa: E402
from _report import Report, load_csv  # noqa: E402
from mimic_sims.render import RenderError, encoder_problem, render_states, write_mp4  # noqa: E402

W, H = 96, 72
TOP = {"lookat": [-0.4, 0.35, 0.0], "distance": 1.6, "elevation": -90, "azimuth": 90}


def airhockey_states():
    """Two airhockey states: the arm at rest with the puck far left, then bent with the puck near it."""
    q = np.zeros((2, 10))
    q[:, 6:] = [1, 0, 0, 0]
    q[0, :6] = [-0.1356, 1.828, 1.449, -1.0, 0.5, 0.006]
    q[1, :6] = [1.2, -1.0, 0.5, 0.1, 0.4, 0.006]
    return q


def frames_or_skip(*args, **kwargs):
    try:
        return render_states(*args, **kwargs)
    except RenderError as e:
        if str(e).startswith("offscreen rendering failed"):
            pytest.skip(f"no headless GL on this machine: {e}")
        raise


def test_a_rendered_frame_is_not_blank_and_follows_the_state():
    f = frames_or_skip("airhockey", airhockey_states(), width=W, height=H, camera=TOP)
    assert f.shape == (2, H, W, 3) and f.dtype == np.uint8
    for img in f:
        assert img.std() > 10.0, "a frame with content, not one flat colour"
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 20
    changed = np.abs(f[0].astype(int) - f[1].astype(int)).sum(axis=2) > 30
    assert changed.mean() > 0.005, "the arm and the puck moved between the two states"


def test_partial_qpos_of_a_kinematic_arm_renders():
    q = np.array([[0.3, 1.0, -0.6], [1.2, -1.4, 0.2]])
    f = frames_or_skip(REPO / "py-sims" / "models" / "planar3.xml", q[:, :2], qpos_adr=[0, 1], width=W, height=H)
    assert f.shape == (2, H, W, 3) and not np.array_equal(f[0], f[1])


def test_bad_inputs_name_the_culprit():
    with pytest.raises(RenderError, match="NaN"):
        render_states("planar3", [[0.0, np.nan, 0.0]])
    with pytest.raises(RenderError, match="backend"):
        render_states("planar3", [[0.0, 0.0, 0.0]], backend="glfw")
    with pytest.raises(RenderError, match="no camera named 'nope'"):
        frames_or_skip("planar3", [[0.0, 0.0, 0.0]], camera="nope", width=W, height=H)
    with pytest.raises(RenderError, match="qpos has 2 values, expected 3"):
        frames_or_skip("planar3", [[0.0, 0.0]], width=W, height=H)


def test_contact_sheet_has_one_tile_per_frame_and_row():
    tiles = [[np.full((H, W, 3), 40 * (r + c), np.uint8) for c in range(3)] for r in range(2)]
    sheet = contact_sheet(tiles, [[0.0, 0.5, 1.0]] * 2, ["a", "b"], gap=4)
    assert sheet.size == (3 * W + 4 * 4, 2 * H + 3 * 4)
    a = np.asarray(sheet)
    # the tile at row 1, column 2 keeps its fill away from the labels (centre pixel)
    assert tuple(a[4 + H + 4 + H // 2, 4 + 2 * (W + 4) + W // 2]) == (120, 120, 120)
    wrapped = contact_sheet([[np.zeros((H, W, 3), np.uint8)] * 6], [list(range(6))], columns=4)
    assert wrapped.size == (4 * W + 5 * 4, 2 * H + 3 * 4)
    np.testing.assert_allclose(pick_times([0.0, 10.0], count=5), [0, 2.5, 5, 7.5, 10])
    np.testing.assert_allclose(pick_times([0.0, 10.0], every=4.0), [0, 4, 8])


def test_render_sheet_writes_the_png_and_links_it(tmp_path):
    frames_or_skip("planar3", [[0.0, 0.0, 0.0]], width=W, height=H)
    t = np.linspace(0.0, 1.0, 11)
    q = np.column_stack([np.linspace(0, 1.5, 11), np.zeros(11), np.zeros(11)])
    rep = Report(tmp_path, "render test")
    strips = [Strip("planar3", t, q, label="one"), Strip("planar3", t, -q, label="two")]
    path = render_sheet(rep, strips, name="sheet.png", count=3, width=W, height=H, video="run.mp4", video_fps=10)
    rep.write()
    from PIL import Image

    assert path == tmp_path / "sheet.png"
    assert Image.open(path).size == (3 * W + 4 * 4, 2 * H + 3 * 4), "2 strips x 3 times"
    md = (tmp_path / "report.md").read_text()
    assert "](sheet.png)" in md
    if encoder_problem() is None:
        assert (tmp_path / "run.mp4").stat().st_size > 1000
        assert "run.mp4" in md
    else:
        assert "No MP4 written" in md


def test_without_a_headless_backend_the_report_is_still_written(tmp_path, monkeypatch):
    # OSMesa is not installed here; if it is, the sheet simply renders with it
    monkeypatch.setenv("MUJOCO_GL", "osmesa")
    rep = Report(tmp_path, "no gl")
    rep.metric("x", 1.0)
    path = render_sheet(rep, Strip("planar3", [0.0, 1.0], np.zeros((2, 3))), count=2, width=W, height=H)
    rep.write()
    md = (tmp_path / "report.md").read_text()
    if path is None:
        assert "Rendering skipped (frames.png)" in md and "MUJOCO_GL=osmesa" in md
        assert not (tmp_path / "frames.png").exists()
    assert (tmp_path / "metrics.json").is_file()
    with pytest.raises(RenderError, match="MUJOCO_GL=osmesa"):
        if path is not None:
            raise RenderError("MUJOCO_GL=osmesa works here (nothing to test)")
        render_states("planar3", np.zeros((1, 3)), width=W, height=H)


def test_write_mp4_or_say_why_not(tmp_path):
    frames = np.zeros((4, H + 1, W, 3), np.uint8)
    frames[:, :, :10] = 255
    p = write_mp4(frames, tmp_path / "a.mp4", fps=4)
    if encoder_problem() is None:
        assert p is not None and p.stat().st_size > 500
    else:
        assert p is None


def test_mujoco_unit_qpos_output_feeds_qpos_columns(tmp_path):
    from mimic_adapters.mujoco_unit import MujocoUnit

    u = MujocoUnit(model="airhockey", qpos=True)
    names = {v.name: v for v in u.describe()}
    assert names["qpos"].shape == (10,), "3 arm joints + the puck's free joint"
    assert "mocap_pos" not in names, "the airhockey scene has no mocap bodies"
    u.setup(0.0, 1.0)
    u.do_step(0.0, 0.001)
    np.testing.assert_array_equal(u.get("qpos"), u.d.qpos)
    with pytest.raises(ValueError, match="qpos must be true or false"):
        MujocoUnit(model="planar3", qpos="yes")
    csv = tmp_path / "r.csv"
    csv.write_text("time [s],u.qpos[0],u.qpos[1]\n0,1,2\n0.1,3,4\n")
    np.testing.assert_array_equal(qpos_columns(load_csv(csv), "u.qpos"), [[1, 2], [3, 4]])
    with pytest.raises(KeyError, match="qpos = true"):
        qpos_columns(load_csv(csv), "v.qpos")
