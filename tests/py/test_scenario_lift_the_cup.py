"""lift_the_cup (thesis Sec. 2.10.3, Figs. 2.27-2.28): both planners executed on the humanoid in
MuJoCo (8 s simulated each, a few seconds of wall time, so CI runs them whole), with the cup
(0.2 kg) and the books (0.6 kg each) as free colliding bodies and the grasp as a weld that
closes only when the measured hand is within 5 mm of the cup's grip.

Every figure is read from the MuJoCo recording (`lift_cup.csv`: robot.grasp.active,
robot.grasp.distance, robot.cup_grasp.pos, robot.book1..3.pos, robot.contacts, ...) by the
report, beside the planned value:

| metric | MuJoCo (asserted) | planned | thesis |
|---|---|---|---|
| grasp closes | t < 2 s, hand-grip <= 5 mm, hand 6 cm away at t = 0, cup still before | t in [0, 2 s] | grasped |
| cup rise (highest) | within 2 cm of the plan's | 0.27 m | under the table onto it |
| cup at the end | within 3 cm of the goal, resting on the table | 0 (pinned) | on the table |
| fall after release | > 5 mm (gravity; the plan ends 1 cm above the top) | 10 mm | - |
| books moved | < 5 mm | 0 | no collision |
| d_sum potential field / Laplacian-RRT* | - | > 3 | about 5 |

A faked grasp fails here: with the cup standing 4 cm to the left of where the plan expects it
(a copy of the scene), the same run must report no grasp and a cup that never leaves the
shelf; a massless or mocap cup would neither fall after the release nor rest on the table."""

import json
import os
import subprocess
import sys

import pytest

from conftest import REPO

PORTS = {"laplacian_rrt": 17640, "potential_field": 17641, "no_grasp": 17642}


def system_copy(tmp_path, variant):
    """The scenario with absolute paths, the variant's settings and its own Zenoh endpoint."""
    text = (REPO / "scenarios" / "lift_the_cup.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/')
    text = text.replace('"../py-sims/', f'"{REPO}/py-sims/')
    if variant == "potential_field":
        text = text.replace('method = "laplacian_rrt"', 'method = "potential_field"')
    if variant == "no_grasp":
        # the cup 4 cm to the left of the plan's start (body and keyframe)
        scene = (REPO / "py-sims" / "models" / "scene_lift_cup.xml").read_text()
        assert scene.count("0.31 -0.22 0.85") == 2
        scene = scene.replace("0.31 -0.22 0.85", "0.31 -0.18 0.85")
        scene = scene.replace('<include file="hrp4.xml"/>', f'<include file="{REPO}/py-sims/models/hrp4.xml"/>')
        (tmp_path / "scene_cup_moved.xml").write_text(scene)
        text = text.replace(f'"{REPO}/py-sims/models/scene_lift_cup.xml"', f'"{tmp_path}/scene_cup_moved.xml"')
    text = text.replace('[report]\nscript = "reports/lift_the_cup.py"\n', "")
    path = tmp_path / f"lift_the_cup_{variant}.toml"
    path.write_text(text + f'\n[zenoh]\nendpoint = "tcp/127.0.0.1:{PORTS[variant]}"\n')
    return path


def run(mimic_bin, tmp_path, variant):
    system = system_copy(tmp_path, variant)
    out = tmp_path / variant
    res = subprocess.run([mimic_bin, "run", str(system), "--out", str(out), "-q"], cwd=REPO, capture_output=True,
                         text=True, timeout=300, env={**os.environ, "NO_COLOR": "1"})
    assert res.returncode == 0, res.stderr + res.stdout
    python = REPO / ".venv" / "bin" / "python"
    rep = subprocess.run([str(python if python.exists() else sys.executable),
                          str(REPO / "scenarios" / "reports" / "lift_the_cup.py"),
                          "--out", str(out), "--system", str(system)], capture_output=True, text=True, timeout=120)
    assert rep.returncode == 0, rep.stderr
    for png in ("hand_velocity_acceleration.png", "hand_paths.png", "balance.png"):
        assert (out / png).stat().st_size > 10_000
    return {k: v["value"] for k, v in json.loads((out / "metrics.json").read_text())["metrics"].items()}


@pytest.fixture(scope="module")
def runs(mimic_bin, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("lift_the_cup")
    return {m: run(mimic_bin, tmp, m) for m in PORTS}


def test_every_run_stands_with_the_com_inside_the_support_polygon(runs):
    for method, m in runs.items():
        print(method, m)
        assert m["fell"] is False, method
        assert m["min_base_height"] > 0.65, method
        assert m["com_margin_min"] > 0.01, method
        assert m["com_inside_fraction"] == 1.0, method
    for method in ("laplacian_rrt", "no_grasp"):
        assert runs[method]["feet_drift_max"] < 0.02, method


def test_laplacian_rrt_plan_clears_the_books_the_demonstration_hits(runs):
    m = runs["laplacian_rrt"]
    assert m["demo_book_clearance"] == 0.0, "the demonstration runs through the books"
    assert m["book_clearance_planned"] >= 0.06 - 1e-9, "planner margin (cup + forearm radius)"
    assert m["table_clearance_planned"] >= 0.06 - 1e-9
    assert m["end_error"] == 0.0
    assert m["ik_checks"] > m["tree_nodes"] > 0


def test_the_cup_is_grasped_in_mujoco_when_the_measured_hand_reaches_its_grip(runs):
    m = runs["laplacian_rrt"]
    assert m["grasped"] is True
    assert m["grasp_distance_start"] > 0.05, "the hand starts 6 cm from the grip"
    assert 0.05 < m["grasp_time"] < 2.0, "closes during the hold, after the hand moved in"
    assert m["grasp_distance"] <= 0.0055, "the weld closed within 5 mm (+ its compliance over one sample)"
    assert m["cup_still_before_grasp"] < 0.002, "the cup waited on the shelf: not dragged, not placed"
    assert m["held_offset_max"] < 0.008, "the weld holds the relative pose of its closing"


def test_the_cup_is_lifted_onto_the_table_and_falls_under_gravity_when_released(runs):
    m = runs["laplacian_rrt"]
    assert m["release_time"] == pytest.approx(6.51, abs=0.011)
    assert m["cup_lift"] > 0.2
    assert m["cup_goal_error"] < 0.03
    assert m["cup_fall_after_release"] > 0.005, "a massless or kinematic cup would not fall"
    assert m["cup_on_table"] is True
    assert m["books_moved_max"] < 0.005, "the arm passes the books (free bodies) without pushing them"
    assert m["tracking_rms"] < 0.03


def test_a_grasp_out_of_reach_is_a_reported_failure_not_a_teleport(runs):
    m = runs["no_grasp"]
    assert m["grasped"] is False
    assert m["grasp_distance_min_before"] > 0.005
    assert m["cup_lift"] < 0.005, "the cup stayed on the shelf"
    assert m["cup_goal_error"] > 0.2


def test_potential_field_reaches_the_goal_in_the_plan_and_d_sum_is_far_above(runs):
    lap, pf = runs["laplacian_rrt"], runs["potential_field"]
    print(f"d_sum ratio {pf['d_sum'] / lap['d_sum']:.1f}")
    assert pf["end_error"] < 0.01, "the tuned baseline's planned path ends on the goal"
    assert pf["book_clearance_planned"] > 0.0, "its hand point avoids the books"
    assert pf["d_sum"] > 3.0 * lap["d_sum"]


def test_the_potential_field_path_is_not_executed_successfully_in_mujoco(runs):
    """The documented outcome (docs/scenarios/lift_the_cup.md): the baseline's planned path
    jumps around the books (planned peak speed ~1 m/s), the arm cannot follow it, and the cup
    is released off the table. If this changes, the page's table must change with it."""
    lap, pf = runs["laplacian_rrt"], runs["potential_field"]
    assert pf["grasped"] is True
    assert pf["peak_velocity_planned"] > 2.0 * lap["peak_velocity_planned"]
    assert pf["tracking_rms"] > 3.0 * lap["tracking_rms"]
    assert pf["cup_on_table"] is False
