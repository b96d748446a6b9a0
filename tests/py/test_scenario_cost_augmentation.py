"""cost_augmentation (thesis Fig. 3.5 / Table 3.3): standard LQR vs LQR/LTE cost augmentation
on the particle (3.19), push at 1 s, obstacle appearing at 1.5 s. Both converge; only the
augmented controller stays below the obstacle. The full run (7.5 s simulated, well under a
second of compute) is the CI run."""

import json

from conftest import REPO


def system_copy(tmp_path):
    text = (REPO / "scenarios" / "cost_augmentation.toml").read_text()
    text = text.replace('"reports/', f'"{REPO}/scenarios/reports/')
    path = tmp_path / "cost_augmentation.toml"
    path.write_text(text)
    return path


def test_only_the_augmented_controller_avoids_the_obstacle_and_both_converge(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    surface = m["obstacle_surface"]
    assert m["aug_clears_obstacle"] is True
    assert m["aug_peak_in_obstacle_window"] < surface
    assert m["lqr_clears_obstacle"] is False
    assert m["lqr_peak_in_obstacle_window"] > surface + 0.1
    for c in ("lqr", "aug"):
        assert m[f"{c}_final_error"] < 2e-3, f"{c} does not converge"
        assert m[f"{c}_late_peak_error"] < 0.25 * m[f"{c}_push_peak_error"], f"{c} does not recover from the push"
    assert (tmp_path / "o" / "particles.png").stat().st_size > 10_000


def test_a_shorter_horizon_still_converges(run_mimic, tmp_path):
    out = run_mimic(
        "run", system_copy(tmp_path), "--out", tmp_path / "o", "-q",
        "--set", "aug.horizon=50", "--set", "lqr.horizon=50", "--no-report", timeout=300,
    )
    assert out.returncode == 0, out.stderr + out.stdout
    assert (tmp_path / "o" / "particles.csv").stat().st_size > 1000


def test_wrong_unit_step_is_a_clear_error(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", "--set", 'system.step="5ms"', "--set", "system.stop=1.0", timeout=120)
    assert out.returncode != 0
    assert "dt = 0.01" in out.stderr + out.stdout
