"""bin_the_litter (thesis Sec. 2.10.2): the full adaptation run (17.5 s simulated, a few
seconds of wall time, so CI runs it whole). The humanoid must stay standing with the COM
inside the support polygon, the carried bin must clear the book, the hands' offset must be
kept while the bag is held, and the simulated hands must follow the plan."""

import json
import subprocess
import sys

from conftest import REPO

PORT = 17620


def system_copy(tmp_path, port=PORT, extra=""):
    """The scenario with absolute paths and its own Zenoh endpoint (parallel runs)."""
    text = (REPO / "scenarios" / "bin_the_litter.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/')
    text = text.replace('"../py-sims/', f'"{REPO}/py-sims/')
    # the report runs below, explicitly (the Python unit's process parses this file too)
    text = text.replace('[report]\nscript = "reports/bin_the_litter.py"\n', "")
    path = tmp_path / "bin_the_litter.toml"
    path.write_text(text + extra + f'\n[zenoh]\nendpoint = "tcp/127.0.0.1:{port}"\n')
    return path


def test_adaptation_run_stands_clears_the_book_and_keeps_the_hand_offset(run_mimic, tmp_path):
    system = system_copy(tmp_path)
    out = run_mimic("run", system, "--out", tmp_path / "o", "-q", timeout=300)
    assert out.returncode == 0, out.stderr + out.stdout
    python = REPO / ".venv" / "bin" / "python"
    rep = subprocess.run([str(python if python.exists() else sys.executable), str(REPO / "scenarios" / "reports" / "bin_the_litter.py"),
                          "--out", str(tmp_path / "o"), "--system", str(system)], capture_output=True, text=True, timeout=120)
    assert rep.returncode == 0, rep.stderr
    m = {k: v["value"] for k, v in json.loads((tmp_path / "o" / "metrics.json").read_text())["metrics"].items()}
    print(m)
    assert m["fell"] is False
    assert m["min_base_height"] > 0.65
    assert m["com_margin_min"] > 0.01, "COM must stay inside the support polygon"
    assert m["com_inside_fraction"] == 1.0
    assert m["feet_drift_max"] < 0.01
    assert m["bin_book_clearance"] > 0.01
    assert m["hand_offset_dev_planned"] < 1e-3
    assert m["bin_book_clearance"] >= 0.025, "the field keeps the bin a margin (0.03 m planned) from the book"
    assert m["tracking_rms"] < 0.035, "simulated hands follow the plan (IK lag + servo sag)"
    for png in ("hand_distance.png", "ee_velocity_acceleration.png", "balance.png"):
        assert (tmp_path / "o" / png).stat().st_size > 10_000
