"""The Python benchmarks' short variants (`--quick`): they run and their accuracy checks
hold. No time is asserted (speed belongs in docs/benchmarks.md, not in tests)."""

import subprocess
import sys

from conftest import REPO


def test_master_script_bench_runs_and_every_mode_agrees():
    r = subprocess.run([sys.executable, str(REPO / "benches/python/master_script_overhead.py"), "--quick"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    for mode in ["run()", "sim.step() loop", "hook, no variables", "hook, one variable"]:
        assert mode in r.stdout, r.stdout
    assert "max |difference| 0.0" in r.stdout, r.stdout
