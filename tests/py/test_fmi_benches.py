"""The FMU benchmarks' short variants (`--quick`): they run, and the accuracy beside each
speed holds. No time is asserted (speed belongs in docs/benchmarks.md, not in tests)."""

import re
import subprocess
import sys

from conftest import REPO


def run(script):
    r = subprocess.run([sys.executable, str(REPO / "benches" / "fmi" / script), "--quick"], capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def difference(text):
    m = re.search(r"max \|difference\|(?: of q)? ([0-9.e+-]+)", text)
    assert m, text
    return float(m.group(1))


def test_fmu_import_bench_runs_and_agrees_with_fmpy():
    out = run("fmu_overhead.py")
    assert "bare C loop" in out and "added by the FMU unit path" in out, out
    assert difference(out) < 1e-12, out


def test_fmu_export_bench_runs_and_is_bit_identical():
    out = run("fmu_export_overhead.py")
    assert "added by the FMI layer" in out, out
    assert difference(out) == 0.0, out
