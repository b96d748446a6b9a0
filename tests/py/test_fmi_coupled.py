"""A coupled system of third-party FMUs: a Van der Pol oscillator feeding a gain FMU
through a connection with gain and offset. Under Jacobi and Gauss-Seidel, mimic's run
must equal an independent master written here on FMPy's low-level API, call for call, to
1e-12. The same system with the gain FMU served by another process (`mimic serve`) must
give a byte-identical CSV.
"""

import shutil
import subprocess
import sys
import tempfile

import fmpy
import numpy as np
import pytest
from fmpy.fmi3 import FMU3Slave

from conftest import REPO
from test_fmi_import import read_csv

GAIN, OFFSET = 3.0, 0.25
STOP, H = 2.0, 0.01


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([sys.executable, str(REPO / "tests/fmus/build.py"), str(out)], check=True, capture_output=True)
    return out


def system(fmus, algorithm, remote=False, port=17611):
    remote_lines = "remote = true\ntimeout_ms = 5000\n" if remote else ""
    zenoh = f'\n[zenoh]\nendpoint = "tcp/127.0.0.1:{port}"\n' if remote else ""
    return f"""[system]
name = "fmu_pair"
stop = {STOP}
step = "10ms"
algorithm = "{algorithm}"

[[units]]
name = "osc"
kind = "fmu"
fmu = "{fmus / 'VanDerPol3.fmu'}"

[[units]]
name = "gain"
kind = "fmu"
fmu = "{fmus / 'Gain3.fmu'}"
{remote_lines}
[[connections]]
from = "osc.x0"
to = "gain.u"
gain = {GAIN}
offset = {OFFSET}

[[recorders]]
file = "pair.csv"
variables = ["osc.x0", "osc.x1", "gain.y"]
""" + zenoh


class Slave:
    """One FMU instance on FMPy's low-level FMI 3.0 API."""

    def __init__(self, path, name):
        md = fmpy.read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.dir = tempfile.mkdtemp(prefix="mimic-fmpy-slave-")
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path), unzipdir=self.dir),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()

    def get(self, name):
        return self.fmu.getFloat64([self.vr[name]])[0]

    def set(self, name, value):
        self.fmu.setFloat64([self.vr[name]], [value])


def independent_master(fmus, gauss_seidel):
    """The call sequence mimic's master makes (docs/fmi.md, 'call sequence'), written out."""
    osc, gain = Slave(fmus / "VanDerPol3.fmu", "osc"), Slave(fmus / "Gain3.fmu", "gain")
    for s in (osc, gain):
        s.fmu.enterInitializationMode(startTime=0.0, stopTime=STOP)
    x0 = osc.get("x0")
    gain.set("u", GAIN * x0 + OFFSET)
    rows = [(0.0, x0, osc.get("x1"), gain.get("y"))]
    for s in (osc, gain):
        s.fmu.exitInitializationMode()
    n = round(STOP / H)
    for i in range(n):
        t = (i * 10_000_000) / 1e9  # mimic's time: integer nanoseconds / 1e9
        h = 10_000_000 / 1e9
        if gauss_seidel:
            osc.fmu.doStep(t, h)
            x0, x1 = osc.get("x0"), osc.get("x1")
            gain.set("u", GAIN * x0 + OFFSET)
            gain.fmu.doStep(t, h)
            y = gain.get("y")
        else:
            gain.set("u", GAIN * x0 + OFFSET)
            osc.fmu.doStep(t, h)
            gain.fmu.doStep(t, h)
            x0, x1, y = osc.get("x0"), osc.get("x1"), gain.get("y")
        rows.append(((i + 1) * H, x0, x1, y))
    for s in (osc, gain):
        s.fmu.terminate()
        s.fmu.freeInstance()
        shutil.rmtree(s.dir, ignore_errors=True)
    return np.array(rows)


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel"])
def test_coupled_fmus_equal_an_independent_fmpy_master_step_by_step(fmus, run_mimic, tmp_path, algorithm):
    path = tmp_path / "pair.toml"
    path.write_text(system(fmus, algorithm))
    r = run_mimic("run", path, "--out", tmp_path / "out", "-q")
    assert r.returncode == 0, r.stderr
    header, rows = read_csv(tmp_path / "out" / "pair.csv")
    got = np.array([[float(x) for x in row] for row in rows])
    ref = independent_master(fmus, algorithm == "gauss-seidel")
    assert got.shape == ref.shape, (got.shape, ref.shape)
    assert header == ["time [s]", "osc.x0", "osc.x1", "gain.y"]
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)
    # the coupling is live: y follows the oscillator through gain, offset, k and c
    assert np.ptp(got[:, 3]) > 1.0


def test_coupled_fmus_with_one_served_remotely_give_a_byte_identical_csv(fmus, mimic_bin, run_mimic, tmp_path):
    local = tmp_path / "local.toml"
    local.write_text(system(fmus, "gauss-seidel"))
    remote = tmp_path / "remote.toml"
    remote.write_text(system(fmus, "gauss-seidel", remote=True))
    server = subprocess.Popen([mimic_bin, "serve", str(remote), "--unit", "gain"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        r = run_mimic("run", remote, "--out", tmp_path / "r", "-q", timeout=60)
        assert r.returncode == 0, r.stderr
        assert server.wait(timeout=15) == 0, server.stderr.read()
    finally:
        server.kill()
    ok = run_mimic("run", local, "--out", tmp_path / "l", "-q")
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "r" / "pair.csv").read_bytes() == (tmp_path / "l" / "pair.csv").read_bytes()
