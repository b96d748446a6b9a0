"""lift_the_cup (thesis Sec. 2.10.3, Figs. 2.27-2.28): both planners executed on the humanoid
(8 s simulated each, a few seconds of wall time, so CI runs them whole). Laplacian-RRT* must
clear the books, end on the goal and keep d_sum far below the potential-field baseline; on both
runs the humanoid must stay standing with the COM inside the support polygon."""

import json
import os
import subprocess
import sys

import pytest

from conftest import REPO

PORTS = {"laplacian_rrt": 17640, "potential_field": 17641}


def system_copy(tmp_path, method):
    """The scenario with absolute paths, the method set and its own Zenoh endpoint."""
    text = (REPO / "scenarios" / "lift_the_cup.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/')
    text = text.replace('"../py-sims/', f'"{REPO}/py-sims/')
    text = text.replace('method = "laplacian_rrt"', f'method = "{method}"')
    text = text.replace('[report]\nscript = "reports/lift_the_cup.py"\n', "")
    path = tmp_path / f"lift_the_cup_{method}.toml"
    path.write_text(text + f'\n[zenoh]\nendpoint = "tcp/127.0.0.1:{PORTS[method]}"\n')
    return path


def run(mimic_bin, tmp_path, method):
    system = system_copy(tmp_path, method)
    out = tmp_path / method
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


def test_both_runs_stand_with_the_com_inside_the_support_polygon(runs):
    for method, m in runs.items():
        print(method, m)
        assert m["fell"] is False, method
        assert m["min_base_height"] > 0.65, method
        assert m["com_margin_min"] > 0.01, method
        assert m["com_inside_fraction"] == 1.0, method
        assert m["feet_drift_max"] < 0.01, method


def test_laplacian_rrt_clears_the_books_and_reaches_the_goal(runs):
    m = runs["laplacian_rrt"]
    assert m["demo_book_clearance"] == 0.0, "the demonstration runs through the books"
    assert m["book_clearance_planned"] >= 0.02 - 1e-9, "planner margin (cup radius + 5 mm)"
    assert m["book_clearance_hand"] > 0.005
    assert m["table_clearance_planned"] >= 0.02 - 1e-9
    assert m["end_error"] == 0.0
    assert m["hand_goal_error"] < 0.04
    assert m["tracking_rms"] < 0.03
    # every tree segment passed the IK feasibility check (feet held, COM over them)
    assert m["ik_checks"] > m["tree_nodes"] > 0


def test_laplacian_rrt_keeps_d_sum_far_below_the_potential_field(runs):
    lap, pf = runs["laplacian_rrt"], runs["potential_field"]
    print(f"d_sum ratio {pf['d_sum'] / lap['d_sum']:.1f}")
    assert pf["d_sum"] > 3.0 * lap["d_sum"]
    assert pf["book_clearance_planned"] > 0.0, "the baseline also avoids the books"
