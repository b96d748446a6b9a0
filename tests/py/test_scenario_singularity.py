"""singularity (thesis Fig. 3.2 / Table 3.2): WDLS vs LQR-IK vs ILQR through the stretched
singularity of the planar arm, elbow kick at 0.3 s. LQR and ILQR leave the singular region
before WDLS and track again; WDLS keeps an offset; ILQR costs far more per step. The full run
(2 s simulated) is the CI run."""

import json

from conftest import REPO


def system_copy(tmp_path):
    text = (REPO / "scenarios" / "singularity.toml").read_text()
    text = text.replace('"reports/', f'"{REPO}/scenarios/reports/')
    text = text.replace('"../py-sims/', f'"{REPO}/py-sims/')
    path = tmp_path / "singularity.toml"
    path.write_text(text)
    return path


def test_lqr_and_ilqr_leave_the_singular_region_before_wdls(run_mimic, tmp_path):
    out = run_mimic("run", system_copy(tmp_path), "--out", tmp_path / "o", "-q", timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    assert m["lqr_singular_time"] > 0 and m["ilqr_singular_time"] > 0, "the arms pass the singular region"
    assert m["lqr_leave_time"] < m["wdls_leave_time"]
    assert m["ilqr_leave_time"] < m["wdls_leave_time"]
    assert m["lqr_final_offset"] < 1e-3 and m["ilqr_final_offset"] < 1e-3
    assert m["wdls_final_offset"] > 10 * m["lqr_final_offset"]
    assert m["lqr_peak_joint_speed"] < 6.0 and m["ilqr_peak_joint_speed"] < 6.0
    assert m["ilqr_over_lqr_time"] > 5.0, "ILQR is the heavier reference"
    assert (tmp_path / "o" / "singularity.png").stat().st_size > 10_000


def test_missing_model_is_a_clear_error(run_mimic, tmp_path):
    path = system_copy(tmp_path)
    path.write_text(path.read_text().replace('planar3.xml", method = "wdls"', 'nope.xml", method = "wdls"'))
    out = run_mimic("run", path, "--out", tmp_path / "o", "-q", timeout=120)
    assert out.returncode != 0
    assert "nope.xml" in out.stderr + out.stdout
