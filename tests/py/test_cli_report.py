"""`mimic run` with `--set` overrides and `[report]` scripts: outputs and exit codes."""

import json
import textwrap

EXIT_OK, EXIT_RUN_FAILED, EXIT_INVALID = 0, 1, 3

SIGNAL = textwrap.dedent("""
    [system]
    stop = 1.0
    step = 0.1
    [[units]]
    name = "s"
    kind = "signal"
    parameters = { shape = "constant", offset = 2.0, amplitude = 0.0 }
    [[recorders]]
    file = "s.csv"
    variables = ["s.y"]
""")


def test_flagship_report_has_metrics_and_figure(run_mimic, tmp_path):
    out = run_mimic("run", "scenarios/msd_split.toml", "--out", tmp_path, "-q")
    assert out.returncode == EXIT_OK, out.stderr
    assert f"report: {tmp_path / 'report.md'}" in out.stdout
    metrics = json.loads((tmp_path / "metrics.json").read_text())["metrics"]
    # Gauss-Seidel at 1 ms: first-order coupling error of a few centimetres at most.
    assert 1e-4 < metrics["max_error_x1"]["value"] < 0.05
    assert (tmp_path / "positions.png").stat().st_size > 10_000
    assert "![" in (tmp_path / "report.md").read_text()


def test_set_overrides_system_and_unit_parameters(run_mimic, tmp_path):
    system = tmp_path / "sig.toml"
    system.write_text(SIGNAL)
    out = run_mimic("run", system, "--out", tmp_path / "o", "-q", "--json",
                    "--set", "system.stop=0.5", "--set", "s.offset=7.5")
    assert out.returncode == EXIT_OK, out.stderr
    assert json.loads(out.stdout)["steps"] == 5
    last = (tmp_path / "o" / "s.csv").read_text().strip().splitlines()[-1]
    assert last == "0.5,7.5"
    # The effective file is temporary: nothing is left beside the original.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o", "sig.toml"]


def test_set_names_the_culprit(run_mimic, tmp_path):
    system = tmp_path / "sig.toml"
    system.write_text(SIGNAL)
    out = run_mimic("run", system, "--set", "nobody.offset=1")
    assert out.returncode == EXIT_INVALID and "no unit named 'nobody'" in out.stderr
    out = run_mimic("validate", system, "--set", "stop=1")
    assert out.returncode == EXIT_INVALID and "expected SECTION.KEY=VALUE" in out.stderr


def test_missing_report_script_is_a_validation_error(run_mimic, tmp_path):
    system = tmp_path / "sig.toml"
    system.write_text(SIGNAL + '\n[report]\nscript = "nope.py"\n')
    out = run_mimic("validate", system)
    assert out.returncode == EXIT_INVALID
    assert "sig.toml:14: [report] script 'nope.py' does not exist" in out.stderr


def test_failing_report_keeps_recordings_and_no_report_skips_it(run_mimic, tmp_path):
    (tmp_path / "broken.py").write_text("import sys\nsys.exit('report broke')\n")
    system = tmp_path / "sig.toml"
    system.write_text(SIGNAL + '\n[report]\nscript = "broken.py"\n')
    out = run_mimic("run", system, "--out", tmp_path / "o", "-q")
    assert out.returncode == EXIT_RUN_FAILED
    assert "report broke" in out.stderr and "recordings in" in out.stderr
    assert len((tmp_path / "o" / "s.csv").read_text().splitlines()) == 12
    skipped = run_mimic("run", system, "--out", tmp_path / "o2", "-q", "--no-report")
    assert skipped.returncode == EXIT_OK, skipped.stderr
