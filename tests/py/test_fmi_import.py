"""Third-party FMUs under mimic, against FMPy as the independent oracle.

Every FMU here is built from C by tests/fmus/build.py. Each one runs twice: alone under
`fmpy.simulate_fmu` (pinned in requirements.txt) and as a one-unit mimic system through
the `mimic` binary. The outputs must agree to 1e-12 in floats, and exactly in integers,
booleans and strings. Both runs must have the same number of rows.
"""

import csv
import json
import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
import pytest

from conftest import REPO

BUILD = REPO / "tests" / "fmus" / "build.py"


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([sys.executable, str(BUILD), str(out)], check=True, capture_output=True)
    return out


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def one_unit_system(path, fmu, params, stop, step, early_return=False, algorithm="jacobi"):
    ps = ", ".join(f'"{k}" = {toml_value(v)}' for k, v in params.items())
    path.write_text(
        f"""[system]
name = "one"
stop = {stop}
step = "{step}"
algorithm = "{algorithm}"
early_return = {toml_value(early_return)}

[[units]]
name = "f"
kind = "fmu"
fmu = "{fmu}"
parameters = {{ {ps} }}

[[recorders]]
file = "f.csv"
variables = ["f.*"]
"""
    )
    return path


def read_csv(path):
    with open(path) as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def mimic_run(run_mimic, system, out):
    r = run_mimic("run", system, "--out", out, "-q")
    assert r.returncode == 0, r.stderr
    return read_csv(out / "f.csv")


def outputs(fmu_path):
    md = fmpy.read_model_description(str(fmu_path))
    return [v.name for v in md.modelVariables if v.causality == "output"]


CASES = [
    # (fmu, start values, stop, step in seconds, early return)
    ("Dahlquist3", {"k": 2.0}, 1.0, 0.01, False),
    ("Dahlquist2", {"k": 2.0, "x0": 0.5}, 1.0, 0.01, False),
    ("VanDerPol3", {"mu": 1.5}, 5.0, 0.01, False),
    ("VanDerPol2", {"mu": 1.5}, 5.0, 0.01, False),
    ("BouncingBall3", {"e": 0.8}, 3.0, 0.01, False),
    ("BouncingBall3", {"e": 0.8}, 3.0, 0.01, True),
    ("Gain3", {"k": 3.0, "c": -0.25, "u": 2.0}, 0.5, 0.1, False),
    ("Terminator3", {"t_end": 0.35}, 1.0, 0.05, False),
    ("Terminator2", {"t_end": 0.35}, 1.0, 0.05, False),
]


@pytest.mark.parametrize("name,params,stop,step,early", CASES, ids=[f"{c[0]}{'-early' if c[4] else ''}" for c in CASES])
def test_float_outputs_equal_fmpy_to_1e_12_with_the_same_rows(fmus, run_mimic, tmp_path, name, params, stop, step, early):
    fmu = fmus / f"{name}.fmu"
    names = outputs(fmu)
    ref = fmpy.simulate_fmu(
        str(fmu), stop_time=stop, output_interval=step, start_values=params, output=names, early_return_allowed=early
    )
    system = one_unit_system(tmp_path / "s.toml", fmu, params, stop, f"{round(step * 1000)}ms", early_return=early)
    header, rows = mimic_run(run_mimic, system, tmp_path / "out")
    assert len(rows) == len(ref), f"{len(rows)} rows under mimic, {len(ref)} under FMPy"
    t = np.array([float(r[0]) for r in rows])
    # mimic's time is integer nanoseconds: an early-return time (the FMU's exact impact
    # time) is carried to the nearest nanosecond, every other time is exact
    assert np.max(np.abs(t - ref["time"])) <= (0.5e-9 + 1e-15 if early else 1e-12)
    for n in names:
        got = np.array([float(r[header.index(f"f.{n}")]) for r in rows])
        np.testing.assert_allclose(got, ref[n], rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(ref[n]))), err_msg=n)
    if early:
        # early returns happened and sit at the FMU's own impact times
        off_grid = [x for x in t if abs(x / step - round(x / step)) > 1e-6]
        assert len(off_grid) >= 3, off_grid


FEED3 = {
    "Float32_in": 1.5,
    "Float64_in": -2.0000000000000004,
    "Int8_in": -128,
    "UInt8_in": 255,
    "Int16_in": -32768,
    "UInt16_in": 65535,
    "Int32_in": -2147483648,
    "UInt32_in": 4294967295,
    "Int64_in": -9007199254740993,
    "UInt64_in": 9223372036854775807,
    "Boolean_in": True,
    "String_in": "naïve, \"quoted\"",
    "Enumeration_in": 2,
}


def test_every_fmi3_type_passes_through_exactly(fmus, run_mimic, tmp_path):
    fmu = fmus / "Feedthrough3.fmu"
    params = dict(FEED3, Float64_array_in=[0.1, -2.5, 1e300], Binary_in="00ff10")
    system = one_unit_system(tmp_path / "s.toml", fmu, params, 0.3, "100ms")
    header, rows = mimic_run(run_mimic, system, tmp_path / "out")
    ref_params = {k: v for k, v in FEED3.items()}
    ref = fmpy.simulate_fmu(str(fmu), stop_time=0.3, output_interval=0.1, start_values=ref_params,
                            output=[k.replace("_in", "_out") for k in FEED3 if k != "String_in"])
    assert len(rows) == len(ref) == 4
    last = rows[-1]
    col = lambda n: last[header.index(f"f.{n}")]
    for k, v in FEED3.items():
        out = k.replace("_in", "_out")
        if isinstance(v, bool):
            assert col(out) == "1"
        elif isinstance(v, int):
            assert int(col(out)) == v, out  # exact, beyond 2^53 too
            assert int(ref[out][-1]) == v, out
        elif isinstance(v, float):
            assert float(col(out)) == v, out
            assert float(ref[out][-1]) == v, out
    assert col("String_out") == FEED3["String_in"]
    assert col("Binary_out") == "00ff10"
    assert [float(col(f"Float64_array_out[{i}]")) for i in range(3)] == [0.1, -2.5, 1e300]


def test_fmi2_types_pass_through_exactly(fmus, run_mimic, tmp_path):
    fmu = fmus / "Feedthrough2.fmu"
    params = {"Real_in": 0.1, "Integer_in": -2147483648, "Boolean_in": False, "String_in": "abc", "Enumeration_in": 1}
    system = one_unit_system(tmp_path / "s.toml", fmu, params, 0.2, "100ms")
    header, rows = mimic_run(run_mimic, system, tmp_path / "out")
    ref = fmpy.simulate_fmu(str(fmu), stop_time=0.2, output_interval=0.1, start_values=params,
                            output=["Real_out", "Integer_out", "Boolean_out", "Enumeration_out"])
    assert len(rows) == len(ref)
    last = rows[-1]
    col = lambda n: last[header.index(f"f.{n}")]
    assert float(col("Real_out")) == 0.1 == ref["Real_out"][-1]
    assert int(col("Integer_out")) == -2147483648 == ref["Integer_out"][-1]
    assert col("Boolean_out") == "0"
    assert col("String_out") == "abc"
    assert int(col("Enumeration_out")) == 1 == ref["Enumeration_out"][-1]


def test_terminate_request_ends_the_run_cleanly_and_keeps_every_row(fmus, run_mimic, tmp_path):
    system = one_unit_system(tmp_path / "s.toml", fmus / "Terminator3.fmu", {"t_end": 0.35}, 10.0, "50ms")
    r = run_mimic("run", system, "--out", tmp_path / "out", "--json")
    assert r.returncode == 0, r.stderr
    assert '"terminated_by": "f"' in r.stdout
    _, rows = read_csv(tmp_path / "out" / "f.csv")
    assert [round(float(x[0]), 9) for x in rows][-1] == 0.35
    assert len(rows) == 8


def test_uint64_beyond_the_i64_lane_is_an_error_naming_the_variable(fmus, run_mimic, tmp_path):
    # Feedthrough3's UInt64_in starts at 2^64 - 1: never wrapped into the i64 lane
    system = one_unit_system(tmp_path / "s.toml", fmus / "Feedthrough3.fmu", {}, 0.1, "100ms")
    r = run_mimic("run", system, "--out", tmp_path / "out", "-q")
    assert r.returncode == 3
    assert "UInt64_in" in r.stderr and "18446744073709551615" in r.stderr and "beyond mimic's integer lane" in r.stderr, r.stderr


def test_describe_fmu_and_python_inspect_show_the_variables(fmus, run_mimic):
    r = run_mimic("describe", "--fmu", fmus / "Feedthrough3.fmu")
    assert r.returncode == 0, r.stderr
    assert "FMI 3.0" in r.stdout and "UInt64_in" in r.stdout and "18446744073709551615" in r.stdout
    import mimic

    info = mimic.fmu.inspect(fmus / "VanDerPol3.fmu")
    assert info["fmi_version"] == "3.0" and info["model_identifier"] == "VanDerPol3"
    names = {v["name"]: v for v in info["variables"]}
    assert names["mu"]["causality"] == "parameter" and names["mu"]["start"] == 1.0
    assert names["x0"]["fmu_vr"] == 1 and names["x0"]["lane"] == "f64"
    arr = {v["name"]: v for v in mimic.fmu.inspect(fmus / "Feedthrough3.fmu")["variables"]}["Float64_array_in"]
    assert arr["dims"] == [3] and arr["start"] == [0.1, -2.5, 1e300]


def test_python_system_runs_an_fmu_system(fmus, tmp_path):
    import mimic

    system = one_unit_system(tmp_path / "s.toml", fmus / "Dahlquist3.fmu", {"k": 2.0}, 1.0, "10ms")
    result = mimic.System.load(str(system)).run(out=str(tmp_path / "out"))
    x = result["recordings"]["f.csv"]["f.x"]
    np.testing.assert_allclose(x, 0.98 ** np.arange(101), rtol=1e-13)


@pytest.fixture(scope="session")
def pythonfmu3_fmu(tmp_path_factory):
    """Oscillator.fmu, built by the third-party tool pythonfmu3 (pinned in requirements.txt)."""
    out = tmp_path_factory.mktemp("pythonfmu3")
    src = REPO / "tests" / "fmus" / "pythonfmu3" / "Oscillator.py"
    subprocess.run([sys.executable, "-m", "pythonfmu3", "build", "-f", str(src), "-d", str(out)], check=True, capture_output=True)
    return out / "Oscillator.fmu"


def test_a_pythonfmu3_fmu_equals_fmpy(pythonfmu3_fmu, run_mimic, tmp_path):
    params = {"k": 9.0, "d": 0.3, "u": 0.5}
    names = ["x", "v", "n", "moving", "phase"]
    ref = fmpy.simulate_fmu(str(pythonfmu3_fmu), stop_time=2.0, output_interval=0.01, start_values=params, output=names)
    system = one_unit_system(tmp_path / "s.toml", pythonfmu3_fmu, params, 2.0, "10ms")
    header, rows = mimic_run(run_mimic, system, tmp_path / "out")
    assert len(rows) == len(ref) == 201
    col = lambda n: [r[header.index(f"f.{n}")] for r in rows]
    for n in ("x", "v"):
        np.testing.assert_allclose([float(x) for x in col(n)], ref[n], rtol=0, atol=1e-12, err_msg=n)
    assert [int(x) for x in col("n")] == list(ref["n"]) == list(range(201))
    assert [x == "1" for x in col("moving")] == [bool(b) for b in ref["moving"]]
    phases = col("phase")
    assert set(phases) == {"positive", "negative"}
    # FMPy's recorder keeps no strings: the phase is checked against the recorded x
    assert all((p == "positive") == (float(x) >= 0) for p, x in zip(phases[1:], col("x")[1:]))


BAD = [
    ("corrupt", {}, "not a valid FMU/SSP archive"),
    ("no_model_description", {}, "the archive has no 'modelDescription.xml'"),
    ("no_linux_binary", {}, "no Linux x86_64 binary"),
    ("missing_function", {}, "does not export 'fmi3DoStep'"),
    ("model_exchange_only", {}, "no Co-Simulation interface"),
    ("Dahlquist3", {"kk": 1.0}, "unknown parameter 'kk'"),
]


@pytest.mark.parametrize("name,params,message", BAD, ids=[b[0] if not b[1] else "unknown_variable" for b in BAD])
def test_bad_fmus_are_refused_before_the_run_with_exit_code_3(fmus, run_mimic, tmp_path, name, params, message):
    system = one_unit_system(tmp_path / "s.toml", fmus / f"{name}.fmu", params, 1.0, "10ms")
    for command in ("validate", "run"):
        r = run_mimic(command, system, *(["--out", tmp_path / "out", "-q"] if command == "run" else []))
        assert r.returncode == 3, (command, r.stderr)
        assert message in r.stderr and "unit 'f'" in r.stderr, r.stderr
        assert f"{name}.fmu" in r.stderr or "kk" in r.stderr, r.stderr


def test_an_fmu_error_mid_run_shows_its_log_line_and_keeps_the_rows(fmus, run_mimic, tmp_path):
    system = one_unit_system(tmp_path / "s.toml", fmus / "Failer3.fmu", {"t_fail": 0.5}, 1.0, "10ms")
    r = run_mimic("run", system, "--out", tmp_path / "out", "-q")
    assert r.returncode == 1, r.stderr  # a run that failed mid-way (exit 3 is for input refused before the run)
    assert "f [logStatusError]: Failer3: simulated failure" in r.stderr, "the FMU's log line, with the instance name"
    assert "fmi3DoStep returned Error: Failer3: simulated failure" in r.stderr, r.stderr
    _, rows = read_csv(tmp_path / "out" / "f.csv")
    assert len(rows) == 50 and float(rows[-1][0]) == pytest.approx(0.49)


def test_the_readme_fmu_tour_runs(run_mimic):
    subprocess.run([sys.executable, str(BUILD), str(REPO / "out" / "fmus")], check=True, capture_output=True)
    r = run_mimic("run", "scenarios/fmu_pair.toml", "-q")
    assert r.returncode == 0, r.stderr
    _, rows = read_csv(REPO / "out" / "fmu_pair" / "pair.csv")
    assert len(rows) == 2001
    y, x0 = [float(r[3]) for r in rows], [float(r[1]) for r in rows]
    assert all(abs(yy - (2.0 * (3.0 * xx + 0.25) + 0.5)) < 1e-12 for yy, xx in zip(y, x0))


def test_a_python_host_fmu_without_a_usable_python_is_refused_naming_it(pythonfmu3_fmu, run_mimic, tmp_path, monkeypatch):
    monkeypatch.setenv("MIMIC_PYTHON", "/nonexistent/python3")
    system = one_unit_system(tmp_path / "s.toml", pythonfmu3_fmu, {}, 0.1, "10ms")
    r = run_mimic("run", system, "--out", tmp_path / "out", "-q")
    assert r.returncode == 3, r.stderr
    assert "Oscillator.fmu" in r.stderr and "needs a Python host" in r.stderr and "/nonexistent/python3" in r.stderr, r.stderr
