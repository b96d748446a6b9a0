"""pool_duel (thesis Sec. 4.7): the robot's MAXPROB strategist plays a full game of 8-ball
against the modelled human, the referee applying the rules, on either table simulator (one
line swapped). The game must end legally: a winner by the 8 ball, shots and fouls counted."""

import json

import pytest
from conftest import REPO


def system_copy(tmp_path, name):
    text = (REPO / "scenarios" / f"{name}.toml").read_text()
    text = text.replace('"reports/', f'"{REPO}/scenarios/reports/')
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("name", ["pool_duel", "pool_duel_pymunk"])
def test_a_full_game_ends_legally(run_mimic, tmp_path, name):
    out = run_mimic("run", system_copy(tmp_path, name), "--out", tmp_path / "o", "-q", timeout=600)
    assert out.returncode == 0, out.stderr + out.stdout
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    assert m["game_finished"] == 1.0, "a winner within the run"
    assert m["winner"] in (0, 1)
    assert m["robot_strokes"] > 0 and m["human_strokes"] > 0
    assert m["shots"] >= m["robot_strokes"] + m["human_strokes"]
    # A winner cleared a group of 7 before the 8, unless the loser pocketed the 8 early.
    assert m["robot_pots"] + m["human_pots"] >= 1
    assert (tmp_path / "o" / "pots.png").stat().st_size > 5_000


def test_bad_strategist_parameter_is_a_clear_error(run_mimic, tmp_path):
    path = system_copy(tmp_path, "pool_duel")
    path.write_text(path.read_text().replace('constraints = "with_repositioning"', 'constraints = "sometimes"'))
    out = run_mimic("run", path, "--out", tmp_path / "o", "-q", timeout=120)
    assert out.returncode != 0
    assert "constraints" in out.stderr + out.stdout
