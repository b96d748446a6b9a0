"""bin_the_litter (thesis Sec. 2.10.2): both full runs (17.5 s simulated, some 10 s of wall time
each, so CI runs them whole), every metric from the MuJoCo recording.

The adaptation run must grasp the bin and the bag for real (welds closed by MuJoCo with the hand
within 5 mm of the grip, at the planned instants, the robot feeling the load at its wrists),
carry the bin over the book without touching it, set it down on the table, empty the bag into
it and stay standing with the COM of robot plus load inside the support polygon. The imitation
run, whose plan ignores the book that still lies on the table, must hit it."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO

PORT = 17620
G = 9.81
M_BIN, M_BAG = 0.41, 0.25  # scene_bin_litter.xml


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


def run_and_report(mimic_bin, tmp_path, port, *sets):
    system = system_copy(tmp_path, port)
    out = tmp_path / "o"
    run = subprocess.run([mimic_bin, "run", str(system), "--out", str(out), "-q", *sets], capture_output=True, text=True, timeout=300, cwd=REPO)
    assert run.returncode == 0, run.stderr + run.stdout
    python = REPO / ".venv" / "bin" / "python"
    rep = subprocess.run([str(python if python.exists() else sys.executable), str(REPO / "scenarios" / "reports" / "bin_the_litter.py"),
                          "--out", str(out), "--system", str(system)], capture_output=True, text=True, timeout=180)
    assert rep.returncode == 0, rep.stderr
    metrics = {k: v["value"] for k, v in json.loads((out / "metrics.json").read_text())["metrics"].items()}
    rows = list(csv.DictReader(open(out / "bin_litter.csv")))
    return metrics, rows, out


@pytest.fixture(scope="module")
def adaptation(mimic_bin, tmp_path_factory):
    return run_and_report(mimic_bin, tmp_path_factory.mktemp("adaptation"), PORT)


@pytest.fixture(scope="module")
def imitation(mimic_bin, tmp_path_factory):
    return run_and_report(mimic_bin, tmp_path_factory.mktemp("imitation"), PORT + 1,
                          "--set", 'planner.mode="imitation"', "--set", 'robot.keyframe="imitation"')


def column(rows, name):
    key = next(k for k in rows[0] if k == name or k.startswith(name + " "))
    return np.array([float(r[key]) for r in rows])


def test_the_table_mujoco_planned_thesis(adaptation):
    """The page's table (docs/scenarios/bin_the_litter.md): MuJoCo beside the plan and the
    thesis, each row asserted."""
    m, _, out = adaptation
    rows = [
        ("grasp achieved", m["grasp_achieved"], True, "yes"),
        ("bin grasp time [s]", m["bin_grasp_time"], 4.2, "-"),
        ("bin grasp hand-grip distance [m]", m["bin_grasp_distance"], 0.0, "-"),
        ("bag grasp time l / r [s]", (m["bag_grasp_l_time"], m["bag_grasp_r_time"]), 10.5, "-"),
        ("wrist load bin [N]", m["bin_load_wrist"], M_BIN * G, "-"),
        ("fell", m["fell"], False, "no"),
        ("COM margin robot + load [m]", m["com_margin_min_loaded"], "-", "inside"),
        ("bin-book clearance [m]", m["bin_book_clearance"], m["bin_book_clearance_planned"], "avoided"),
        ("bin-book contact samples", m["bin_book_contact_samples"], 0, 0),
        ("bin on the table", m["bin_on_table"], True, "yes"),
        ("bag in the bin", m["bag_in_bin"], True, "yes"),
        ("hand offset while holding, planned [m]", m["hand_offset_dev_planned"], 0.0, "identical"),
        ("peak planned EE acceleration left [m/s^2]", m["peak_acceleration_left"], "-", "continuous"),
    ]
    print("\n| metric | MuJoCo | planned | thesis |")
    for r in rows:
        print("| " + " | ".join(map(str, r)) + " |")
    assert "MuJoCo, plan, thesis" in (out / "report.md").read_text()
    assert m["grasp_achieved"] is True
    assert m["fell"] is False and m["min_base_height"] > 0.65
    assert m["com_margin_min_loaded"] > 0.01, "COM of robot + load inside the support polygon"
    assert m["com_inside_fraction"] == 1.0
    assert m["feet_drift_max"] < 0.01
    assert m["bin_book_clearance"] > 0.005, "MuJoCo: the carried bin clears the book"
    assert m["bin_book_contact_samples"] == 0
    assert m["book_moved"] < 1e-3
    assert m["bin_on_table"] is True and m["bin_final_offset"] < 0.10
    assert m["bag_in_bin"] is True
    assert m["hand_offset_dev_planned"] < 1e-3
    assert m["tracking_rms"] < 0.06
    # the smoothing pass: continuous planned acceleration (3.5 m/s^2 spikes before this change)
    assert m["plan_peak_acceleration_smoothed"] < 0.5 * m["plan_peak_acceleration_unsmoothed"]
    assert m["peak_acceleration_left"] < 3.3
    for png in ("hand_distance.png", "ee_velocity_acceleration.png", "balance.png", "clearance.png"):
        assert (out / png).stat().st_size > 10_000


def test_grasps_are_physical_not_faked(adaptation):
    """Fails if a grasp were faked: each weld closes with the hand at the grip (MuJoCo's
    distance at the last sample before closing), near the planned instant, and only then;
    the robot's wrists carry the objects' weight."""
    m, rows, _ = adaptation
    t = column(rows, "time")
    for weld, planned in (("bin_grasp", 4.2), ("bag_grasp_l", 10.5), ("bag_grasp_r", 10.5)):
        active = column(rows, f"robot.{weld}.active[0]")
        dist = column(rows, f"robot.{weld}.distance[0]")
        on = np.nonzero(active > 0.5)[0]
        assert len(on), f"{weld} never closed"
        i = on[0]
        print(f"{weld}: closed at {t[i]:.2f} s (planned {planned} s), {dist[i - 1] * 1e3:.1f} mm before, {dist[i] * 1e3:.1f} mm after")
        assert planned - 0.25 <= t[i] <= planned + 0.3, f"{weld} closed at {t[i]} s"
        assert dist[i - 1] < 0.008, "the hand was at the grip when the weld closed"
        assert (dist[:i] > 0.004).sum() > 0.9 * i, "and not there (held) long before: the object was on its support"
        assert np.all(np.diff(on) == 1), f"{weld} closed once and stayed closed until released"
    # the load: the left wrist carries the bin's weight, both wrists the bag's
    assert 0.6 * M_BIN * G < m["bin_load_wrist"] < 1.6 * M_BIN * G, m["bin_load_wrist"]
    assert m["bag_load_wrists"] > 0.6 * M_BAG * G, m["bag_load_wrists"]


def test_objects_have_mass_and_fall(adaptation):
    """Fails if an object were massless: released, the bag falls into the bin under gravity;
    the bin lifted off its stand is held by the weld, not by a kinematic mocap."""
    m, rows, _ = adaptation
    t = column(rows, "time")
    bag_z = column(rows, "robot.garbage_bag.pos[2]")
    bag_on = column(rows, "robot.bag_grasp_l.active[0]") > 0.5
    release = np.nonzero(bag_on)[0][-1] + 1
    fall = bag_z[release] - bag_z[-1]
    print(f"bag released at {t[release]:.2f} s, fell {fall:.3f} m into the bin")
    assert fall > 0.05
    bin_z = column(rows, "robot.bin.pos[2]")
    assert bin_z.max() > 0.52 + 0.15, "the bin was lifted"
    assert abs(bin_z[-1] - 0.72) < 0.005, "and rests on the table top"


def test_imitation_ignores_the_book_and_hits_it(imitation):
    """The imitation run's plan does not know the book; in MuJoCo the bin touches it."""
    m, _, _ = imitation
    print({k: m[k] for k in ("bin_book_clearance", "bin_book_contact_samples", "book_moved", "bin_final_tilt")})
    assert m["bin_book_clearance_planned"] < 0.005
    assert m["bin_book_contact_samples"] > 0
    assert m["bin_book_clearance"] < 0.0
