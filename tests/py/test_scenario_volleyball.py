"""volleyball (thesis Sec. 2.10.1, App. A), short CI variant: 10 throws (the 10th a deliberate
smash) through the full co-simulation (MuJoCo table over Zenoh, Rust tracker at 250 Hz, Rust
planner at 1 kHz). The reachable throws must come back over the net into the far field, the
smash must be a counted "no hit", and the replanning inside the unit must stay under 1 ms at
p99."""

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


def test_ten_throws_are_returned_over_the_net_and_the_smash_is_refused(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", "--set", "system.stop=16.0", timeout=600)
    assert out.returncode == 0, out.stderr + out.stdout
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    assert m["throws"] == 10
    assert m["return_rate_reachable"] >= 0.75, "the reachable throws come back over the net"
    assert m["smashes_refused"] == 1, "the smash is answered with no hit"
    assert m["no_hits"] <= 3
    assert m["replans"] > 100, "refined at every tracker frame"
    assert m["replan_p99_under_1ms"] is True
    assert m["ik_failures"] == 0
    for png in ("ee_paths.png", "ee_speed.png", "acc_torque.png", "replan_times.png"):
        assert (tmp_path / "o" / png).stat().st_size > 10_000
