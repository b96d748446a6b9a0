"""`mimic validate` accepts every shipped scenario quickly and starts nothing: Python units
(whose import runs code) and remote units (which need a server) are checked as far as their
own keys go and listed as not started; report scripts are not run."""

import subprocess
import sys
import textwrap
import time

import pytest

from conftest import REPO

SCENARIOS = sorted((REPO / "scenarios").glob("*.toml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_shipped_scenario_validates(path, mimic_bin):
    if path.name == "fmu_pair.toml":  # its FMUs are built first, as the file says
        subprocess.run([sys.executable, str(REPO / "tests" / "fmus" / "build.py"), str(REPO / "out" / "fmus")], check=True, capture_output=True)
    start = time.monotonic()
    r = subprocess.run([mimic_bin, "validate", str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert f"{path}: ok: system" in r.stdout, r.stdout
    assert time.monotonic() - start < 15, "validate waited for something"
    text = path.read_text()
    if 'kind = "python"' in text or "remote = true" in text:
        assert "not started" in r.stdout, r.stdout


def test_validate_runs_no_code_of_the_system_file(mimic_bin, tmp_path):
    (tmp_path / "loud.py").write_text(
        "import pathlib\npathlib.Path(__file__).with_name('imported').write_text('yes')\n"
        "import mimic\nclass Loud(mimic.Unit):\n    def describe(self):\n        return [mimic.output('y', 0.0)]\n"
        "    def do_step(self, t, dt):\n        pass\n"
    )
    (tmp_path / "report.py").write_text("import pathlib\npathlib.Path(__file__).with_name('reported').write_text('yes')\n")
    system = tmp_path / "loud.toml"
    system.write_text(textwrap.dedent("""
        [system]
        name = "loud"
        stop = 0.1
        step = 0.01
        [[units]]
        name = "loud"
        kind = "python"
        module = "loud:Loud"
        timeout_ms = 2000
        [[units]]
        name = "far"
        kind = "msd_mass"
        remote = true
        [[recorders]]
        file = "y.csv"
        variables = ["loud.y", "far.x"]
        [report]
        script = "report.py"
        [zenoh]
        endpoint = "tcp/127.0.0.1:17613"
    """))
    r = subprocess.run([mimic_bin, "validate", str(system)], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr
    assert "'loud': a Python unit (loud:Loud), run in a child process" in r.stdout, r.stdout
    assert "'far': a remote unit, served by `mimic serve --unit far`" in r.stdout, r.stdout
    assert not (tmp_path / "imported").exists(), "validate imported the Python unit's module"
    assert not (tmp_path / "reported").exists(), "validate ran the report script"
    # The keys it can check without starting anything are still checked, with the line.
    bad = system.read_text().replace('module = "loud:Loud"', 'module = "loud"').replace("timeout_ms = 2000", 'timeout_ms = "soon"')
    system.write_text(bad)
    r = subprocess.run([mimic_bin, "validate", str(system)], capture_output=True, text=True, timeout=30)
    assert r.returncode == 3, r.stdout
    assert "loud.toml:" in r.stderr and "timeout_ms" in r.stderr, r.stderr
    system.write_text(bad.replace('timeout_ms = "soon"', "timeout_ms = 2000"))
    r = subprocess.run([mimic_bin, "validate", str(system)], capture_output=True, text=True, timeout=30)
    assert r.returncode == 3 and 'expected "package.module:Class"' in r.stderr, r.stderr
