"""volleyball (thesis Sec. 2.10.1, App. A), short CI variant: 10 throws over the whole human
half (not aimed at the robot) through the full co-simulation (MuJoCo table over Zenoh, Rust
tracker at 250 Hz, Rust planner at 1 kHz). The reachability of each throw is judged from the
arm's model and timing (ArmReach), independently of the planner, and checked here again from
the recorded launches; the return rate is reported against both; every headline metric
measured in MuJoCo has its planned value beside it; the replanning inside the unit stays
under 1 ms at p99; the report has its rendered frames."""

import json

from conftest import REPO

PORT = 17601


def system_copy(tmp_path, port=PORT):
    """The scenario with absolute paths and its own Zenoh endpoint (parallel runs)."""
    text = (REPO / "scenarios" / "volleyball.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/').replace('"reports/', f'"{REPO}/scenarios/reports/')
    text = text.replace('endpoint = "tcp/127.0.0.1:17600"', f'endpoint = "tcp/127.0.0.1:{port}"')
    path = tmp_path / "volleyball.toml"
    path.write_text(text)
    return path


def test_ten_throws_reachability_return_rates_and_mujoco_beside_the_plan(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", "--set", "system.stop=24.0", timeout=600)
    assert out.returncode == 0, out.stderr + out.stdout
    o = tmp_path / "o"
    full = json.loads((o / "metrics.json").read_text())["metrics"]
    m = {k: v["value"] for k, v in full.items()}
    print(m)
    assert m["throws"] == 10

    # reachability, recomputed from the recorded launches (table.throw) with the arm's model
    import sys

    import numpy as np
    from mimic_sims.airhockey_throws import ArmReach, Throw

    sys.path.insert(0, str(REPO / "scenarios" / "reports"))
    from _report import load_csv

    table = load_csv(o / "table.csv")
    tid = table["table.throw[0]"]
    starts = np.flatnonzero(np.diff(tid, prepend=0.0) > 0)
    reach = ArmReach(q_rest=(-0.1356, 1.828, 1.449))
    flags = [reach.judge(Throw(*(table[f"table.throw[{j}]"][i] for j in (1, 2, 3, 4))))[0] for i in starts]
    assert [bool(table["table.throw[5]"][i]) for i in starts] == flags
    assert m["reachable"] == sum(flags) >= 8

    # return rates against all and against the reachable throws; what the planner planned came back
    assert m["return_rate"] <= m["return_rate_reachable"] + 1e-12
    assert m["return_rate"] >= 0.2, "the planner returns some throws from the whole half"
    assert m["returned_of_planned"] >= 0.66, "a planned hit comes back over the net into the far field"
    assert m["no_hits"] == 10 - round(m["planned_rate"] * 10)

    # MuJoCo beside the plan (and the thesis where it gives a number)
    for key in ("hit_time", "reach_time", "plate_speed_hit", "net_height", "landing_x", "max_acceleration", "peak_joint_speed"):
        assert m[key] is not None and m[f"{key}_plan"] is not None, key
    for key in ("return_rate", "reach_time", "reach_time_plan", "peak_joint_speed", "peak_joint_speed_plan", "replan_p99_us"):
        assert full[key]["thesis"], f"{key}: the thesis' value beside ours"
    assert m["hit_time_error"] < 0.005, "the plate meets the puck within 5 ms of the planned time"
    assert m["hit_point_error"] < 0.01, "and within 1 cm of the planned point"
    assert m["net_height_min"] > 0.232, "over the net top + puck radius"
    assert abs(m["net_height"] - m["net_height_plan"]) < 0.05
    assert m["landing_x"] < -0.44, "in the far field"
    assert 0.2 <= m["reach_time"] <= 0.45 and abs(m["reach_time"] - m["reach_time_plan"]) < 0.01
    assert m["replans"] > 30, "refined at every tracker frame"
    assert m["replan_p99_under_1ms"] is True
    assert m["ik_failures"] == 0
    for png in ("ee_paths.png", "ee_speed.png", "acc_torque.png", "replan_times.png"):
        assert (o / png).stat().st_size > 10_000
    md = (o / "report.md").read_text()
    assert "| quantity | MuJoCo (recorded) | planned | thesis |" in md
    assert "](frames.png)" in md or "Rendering skipped" in md, "rendered frames, or why not"
