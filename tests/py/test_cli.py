"""The `mimic` command as scripts use it: outputs, messages and exit codes."""

import csv
import json
import textwrap

EXIT_OK, EXIT_RUN_FAILED, EXIT_USAGE, EXIT_INVALID = 0, 1, 2, 3


def test_run_writes_the_recorder_and_a_summary(run_mimic, tmp_path):
    out = run_mimic("run", "scenarios/msd_split.toml", "--out", tmp_path, "--json")
    assert out.returncode == EXIT_OK, out.stderr
    summary = json.loads(out.stdout)
    assert summary["steps"] == 10000 and summary["rejected_steps"] == 0
    rows = list(csv.reader(open(tmp_path / "msd.csv")))
    assert rows[0] == ["time [s]", "mass.x [m]", "mass.v [m/s]", "coupled.x [m]", "coupled.F [N]"]
    assert len(rows) == 1 + 1001  # every 10th of 10000 steps, plus t = 0 and the last
    assert rows[1][0] == "0" and rows[-1][0] == "10"


def test_validate_ok_and_invalid(run_mimic, tmp_path):
    ok = run_mimic("validate", "scenarios/stiff_variable.toml")
    assert ok.returncode == EXIT_OK and "algorithm variable" in ok.stdout
    bad = tmp_path / "bad.toml"
    bad.write_text(textwrap.dedent("""
        [system]
        stop = 1.0
        step = 0.01
        [[units]]
        name = "a"
        kind = "delay"
        [[connections]]
        from = "a.u"
        to = "a.y"
    """))
    out = run_mimic("validate", bad)
    assert out.returncode == EXIT_INVALID
    assert "bad.toml:9:" in out.stderr
    assert "the source 'a.u' is an input" in out.stderr
    assert "the target 'a.y' is an output" in out.stderr


def test_missing_file_and_unknown_kind(run_mimic):
    out = run_mimic("run", "no/such/file.toml")
    assert out.returncode == EXIT_INVALID and "no/such/file.toml: cannot read the system file" in out.stderr
    out = run_mimic("describe", "nonesuch")
    assert out.returncode == EXIT_INVALID and "unknown unit kind 'nonesuch'" in out.stderr
    assert "bouncing_ball" in out.stderr


def test_unit_failure_exit_code_keeps_rows(run_mimic, tmp_path):
    system = tmp_path / "faulty.toml"
    system.write_text(textwrap.dedent("""
        [system]
        stop = 1.0
        step = 0.01
        [[units]]
        name = "flaky"
        kind = "fault"
        parameters = { fail_at = 0.5 }
        [[recorders]]
        file = "rows.csv"
        variables = ["flaky.y"]
    """))
    out = run_mimic("run", system, "--out", tmp_path / "o")
    assert out.returncode == EXIT_RUN_FAILED
    assert "unit 'flaky' failed in do_step at t = 0.5 s" in out.stderr
    rows = list(csv.reader(open(tmp_path / "o" / "rows.csv")))
    assert len(rows) == 1 + 51 and rows[-1][0] == "0.5"


def test_usage_errors_and_help(run_mimic):
    assert run_mimic("run").returncode == EXIT_USAGE
    assert run_mimic("frobnicate").returncode == EXIT_USAGE
    for sub in ["run", "validate", "describe", "list"]:
        out = run_mimic(sub, "--help")
        assert out.returncode == EXIT_OK and "Usage" in out.stdout


def test_describe_rejects_unknown_parameters(run_mimic):
    out = run_mimic("describe", "msd_mass", "--param", "mass=3")
    assert out.returncode == EXIT_INVALID
    assert "unknown parameter 'mass'" in out.stderr and "m, " in out.stderr
