"""The test FMUs of tests/fmus, checked against FMPy as an independent importer.

Builds every FMU with build.py into a temporary directory, then for each one:
fmpy.dump, fmpy.validation.validate_fmu (no problems), the exported C API
(exactly the functions FMPy resolves), fmpy.simulate_fmu, and the values the
equations predict, computed here independently. Also the error paths: wrong
token, unknown value references, calls out of order, the broken fixtures.
"""

from __future__ import annotations

import contextlib
import io
import math
import shutil
import subprocess
import sys
import zipfile
from ctypes import byref, c_size_t, c_uint8, cast, create_string_buffer
from pathlib import Path

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
from fmpy import fmi2, fmi3  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

HERE = Path(__file__).resolve().parent
FMI3_FMUS = ["Dahlquist3", "VanDerPol3", "BouncingBall3", "Feedthrough3", "Terminator3",
             "Stateless3", "Failer3", "Gain3", "MsdMass3", "MsdCoupled3"]
FMI2_FMUS = ["Dahlquist2", "VanDerPol2", "Feedthrough2", "Terminator2", "Stateless2",
             "MsdMass2", "MsdCoupled2"]
ALL_FMUS = FMI3_FMUS + FMI2_FMUS
FIXTURES = ["corrupt", "no_model_description", "no_linux_binary", "missing_function",
            "model_exchange_only"]


# ---------------------------------------------------------------- helpers


@pytest.fixture(scope="session")
def fmus(tmp_path_factory) -> Path:
    """Build everything once per session with build.py (as a user would)."""
    if shutil.which("gcc") is None:
        pytest.skip("gcc is needed to build the test FMUs")
    out = tmp_path_factory.mktemp("fmus")
    proc = subprocess.run([sys.executable, str(HERE / "build.py"), str(out)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert proc.stderr == ""
    assert proc.stdout.splitlines() == [
        f"build.py: {len(ALL_FMUS) + len(FIXTURES)} FMUs in {out} "
        f"({len(ALL_FMUS) + len(FIXTURES)} built, 0 up to date)"]
    return out


class Log(list):
    """Collects (status, category, message) from FMU log callbacks."""

    def fmi3(self, env, status, category, message):
        self.append((status, category.decode(), message.decode()))

    def fmi2(self, env, instance_name, status, category, message):
        self.append((status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m for _, _, m in self)


@contextlib.contextmanager
def opened(path: Path, log: Log | None = None, early_return=False, guid=None):
    """An instantiated FMU3Slave / FMU2Slave (freed and cleaned up afterwards)."""
    md = fmpy.read_model_description(str(path))
    unzipdir = fmpy.extract(str(path))
    args = dict(guid=guid or md.guid, unzipDirectory=unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier, instanceName="inst")
    fmu = None
    try:
        if md.fmiVersion == "2.0":
            fmu = fmi2.FMU2Slave(**args)
            callbacks = None
            if log is not None:
                callbacks = fmi2.fmi2CallbackFunctions()
                callbacks.logger = fmi2.fmi2CallbackLoggerTYPE(log.fmi2)
                callbacks.allocateMemory = fmi2.fmi2CallbackAllocateMemoryTYPE(fmi2.calloc)
                callbacks.freeMemory = fmi2.fmi2CallbackFreeMemoryTYPE(fmi2.free)
                from fmpy.logging import addLoggerProxy
                addLoggerProxy(byref(callbacks))
            fmu.instantiate(callbacks=callbacks, loggingOn=True)
        else:
            fmu = fmi3.FMU3Slave(**args)
            fmu.instantiate(loggingOn=True, earlyReturnAllowed=early_return,
                            logMessage=log.fmi3 if log is not None else None)
        yield fmu
    finally:
        if fmu is not None and fmu.component:
            fmu.freeInstance()
        elif fmu is not None:
            fmu.freeLibrary()
        shutil.rmtree(unzipdir, ignore_errors=True)


def start3(fmu, start=0.0, stop=None):
    fmu.enterInitializationMode(startTime=start, stopTime=stop)
    fmu.exitInitializationMode()


def start2(fmu, start=0.0, stop=None):
    fmu.setupExperiment(startTime=start, stopTime=stop)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()


def raises_status(status, fn, *args):
    with pytest.raises(FMICallException) as e:
        fn(*args)
    assert e.value.status == status, str(e.value)


def vr(path: Path, name: str) -> int:
    md = fmpy.read_model_description(str(path))
    return next(v.valueReference for v in md.modelVariables if v.name == name)


# ---------------------------------------------------------------- every FMU


def test_second_build_is_a_no_op(fmus):
    proc = subprocess.run([sys.executable, str(HERE / "build.py"), str(fmus)],
                          capture_output=True, text=True, check=True)
    n = len(ALL_FMUS) + len(FIXTURES)
    assert proc.stdout == f"build.py: {n} FMUs in {fmus} (0 built, {n} up to date)\n"


@pytest.mark.parametrize("name", ALL_FMUS)
def test_dump_and_validate(fmus, name):
    path = fmus / f"{name}.fmu"
    with contextlib.redirect_stdout(io.StringIO()) as out:
        fmpy.dump(str(path))
    assert name in out.getvalue()
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path), validate=True)
    assert md.coSimulation.modelIdentifier == name
    assert md.modelExchange is None
    assert md.fmiVersion == ("3.0" if name in FMI3_FMUS else "2.0")
    platform = "x86_64-linux" if name in FMI3_FMUS else "linux64"
    with zipfile.ZipFile(path) as zf:
        assert sorted(zf.namelist()) == ["binaries/%s/%s.so" % (platform, name),
                                         "modelDescription.xml"]


def _exported(so: Path) -> set[str]:
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True,
                        text=True, check=True).stdout
    return {line.split()[-1] for line in nm.splitlines() if line.strip()}


def _fmpy_api(version: int) -> set[str]:
    """Every function FMPy resolves for any interface type of that FMI version."""
    classes = ([fmi3.FMU3Model, fmi3.FMU3Slave, fmi3.FMU3ScheduledExecution] if version == 3
               else [fmi2.FMU2Model, fmi2.FMU2Slave])
    prefix = f"fmi{version}"
    return {n for c in classes for n in dir(c) if n.startswith(prefix)}


@pytest.mark.skipif(shutil.which("nm") is None, reason="needs nm (binutils)")
@pytest.mark.parametrize("name", ALL_FMUS)
def test_exports_exactly_the_c_api(fmus, name, tmp_path):
    version = 3 if name in FMI3_FMUS else 2
    with zipfile.ZipFile(fmus / f"{name}.fmu") as zf:
        zf.extractall(tmp_path)
    so = next(tmp_path.glob("binaries/*/*.so"))
    api = _fmpy_api(version)
    assert len(api) == (75 if version == 3 else 44)
    assert _exported(so) == api


@pytest.mark.parametrize("name", [n for n in ALL_FMUS if n != "Failer3"])
def test_simulate_with_defaults(fmus, name):
    result = fmpy.simulate_fmu(str(fmus / f"{name}.fmu"))
    assert len(result) > 1
    assert result["time"][0] == 0.0


# ---------------------------------------------------------------- equations


@pytest.mark.parametrize("name", ["Dahlquist3", "Dahlquist2", "Stateless3", "Stateless2"])
def test_dahlquist_is_explicit_euler(fmus, name):
    for k, x0, h in [(1.0, 1.0, 0.1), (0.5, 2.0, 0.05)]:
        r = fmpy.simulate_fmu(str(fmus / f"{name}.fmu"), stop_time=10.0, output_interval=h,
                              start_values={"k": k, "x0": x0})
        n = np.arange(len(r))
        assert np.allclose(r["time"], n * h, rtol=0, atol=1e-9)
        np.testing.assert_allclose(r["x"], x0 * (1 - k * h) ** n, rtol=0, atol=1e-12)


def _vdp_rk4(x0, x1, mu, times):
    """Reference: classic RK4, 10 substeps per communication step (scipy-free)."""
    def f(a, b):
        return b, mu * (1 - a * a) * b - a

    out = [(x0, x1)]
    for t0, t1 in zip(times[:-1], times[1:]):
        dt = (t1 - t0) / 10
        for _ in range(10):
            k1 = f(x0, x1)
            k2 = f(x0 + 0.5 * dt * k1[0], x1 + 0.5 * dt * k1[1])
            k3 = f(x0 + 0.5 * dt * k2[0], x1 + 0.5 * dt * k2[1])
            k4 = f(x0 + dt * k3[0], x1 + dt * k3[1])
            x0 += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            x1 += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        out.append((x0, x1))
    return np.array(out)


@pytest.mark.parametrize("name", ["VanDerPol3", "VanDerPol2"])
@pytest.mark.parametrize("mu", [1.0, 2.5])
def test_van_der_pol_matches_rk4(fmus, name, mu):
    r = fmpy.simulate_fmu(str(fmus / f"{name}.fmu"), stop_time=20.0, output_interval=0.1,
                          start_values={"mu": mu})
    ref = _vdp_rk4(2.0, 0.0, mu, list(r["time"]))
    np.testing.assert_allclose(r["x0"], ref[:, 0], rtol=0, atol=1e-10)
    np.testing.assert_allclose(r["x1"], ref[:, 1], rtol=0, atol=1e-10)
    assert r["x0"].max() > 1.9 and r["x0"].min() < -1.9  # it oscillates


G, E, H0, V_MIN = 9.81, 0.7, 1.0, 1e-3


def _impacts(t_stop=3.0):
    """Analytic impact times and the speed right after each bounce (0: rests)."""
    t = math.sqrt(2 * H0 / G)
    v = G * t
    out = []
    while t <= t_stop:
        v *= E
        if v < V_MIN:
            out.append((t, 0.0))
            break
        out.append((t, v))
        t += 2 * v / G
    return out


def _height(t):
    """Analytic h(t) of the bouncing ball."""
    if t < math.sqrt(2 * H0 / G):
        return H0 - G * t * t / 2
    hits = [(ti, vi) for ti, vi in _impacts(t + 1) if ti <= t]
    ti, vi = hits[-1]
    return max(0.0, vi * (t - ti) - G * (t - ti) ** 2 / 2) if vi else 0.0


def test_bouncing_ball_without_early_return(fmus):
    r = fmpy.simulate_fmu(str(fmus / "BouncingBall3.fmu"), stop_time=3.0, output_interval=0.01)
    assert len(r) == 301  # only the output grid
    assert (r["h"] >= -1e-12).all()
    expected = np.array([_height(t) for t in r["time"]])
    np.testing.assert_allclose(r["h"], expected, rtol=0, atol=1e-9)
    assert r["h"][-1] == 0.0 and r["v"][-1] == 0.0  # at rest in the end


def test_bouncing_ball_early_return_at_each_impact(fmus):
    impacts = _impacts()
    assert 20 < len(impacts) < 40 and impacts[-1][1] == 0.0

    # through simulate_fmu: every impact time appears in the result, with h = 0
    r = fmpy.simulate_fmu(str(fmus / "BouncingBall3.fmu"), stop_time=3.0, output_interval=0.01,
                          early_return_allowed=True)
    times = r["time"]
    off_grid = [t for t in times if abs(t / 0.01 - round(t / 0.01)) > 1e-6]
    assert len(off_grid) == len(impacts)
    np.testing.assert_allclose(off_grid, [t for t, _ in impacts], rtol=0, atol=1e-9)
    for t_imp, v_after in impacts:
        i = int(np.argmin(abs(times - t_imp)))
        assert r["h"][i] == 0.0
        assert r["v"][i] == pytest.approx(v_after, abs=1e-9)

    # by hand: earlyReturn = true and lastSuccessfulTime = the impact time
    early = []
    with opened(fmus / "BouncingBall3.fmu", early_return=True) as fmu:
        start3(fmu, stop=3.0)
        t, n = 0.0, 0
        while t < 3.0 - 1e-12:
            target = (n + 1) * 0.01
            event, terminate, early_return, last = fmu.doStep(t, target - t)
            assert not event and not terminate
            if early_return:
                assert t < last < target
                early.append(last)
                t = last
            else:
                assert last == pytest.approx(target, abs=1e-12)
                t, n = target, n + 1
    np.testing.assert_allclose(early, [t for t, _ in impacts], rtol=0, atol=1e-9)


def test_feedthrough3_start_values_echo_exactly(fmus):
    r = fmpy.simulate_fmu(str(fmus / "Feedthrough3.fmu"))
    last = r[-1]
    assert last["Float32_out"] == np.float32(3.4028234663852886e38)
    assert last["Float64_out"] == 1.7976931348623157e308
    assert int(last["Int8_out"]) == -128
    assert int(last["UInt8_out"]) == 255
    assert int(last["Int16_out"]) == -32768
    assert int(last["UInt16_out"]) == 65535
    assert int(last["Int32_out"]) == -2147483648
    assert int(last["UInt32_out"]) == 4294967295
    assert int(last["Int64_out"]) == -9007199254740993  # below -2^53: not a double
    assert int(last["UInt64_out"]) == 18446744073709551615
    assert bool(last["Boolean_out"]) is True
    assert int(last["Enumeration_out"]) == 3
    assert list(last["Float64_array_out"]) == [0.1, -2.5, 1e300]


FEED3 = {  # (type, value set on <type>_in in step mode)
    "Float32": [-1.5], "Float64": [-0.1], "Int8": [127], "UInt8": [0], "Int16": [32767],
    "UInt16": [1], "Int32": [2147483647], "UInt32": [0], "Int64": [-(2 ** 63)],
    "UInt64": [2 ** 63 + 1], "Boolean": [False], "String": ["wörld ✓"],
}


def test_feedthrough3_echoes_every_type(fmus):
    path = fmus / "Feedthrough3.fmu"
    with opened(path) as fmu:
        start3(fmu)
        # during initialization the outputs already equal the start values
        for t in ["String", "Binary", "Int64", "UInt64"]:
            get = getattr(fmu, f"get{t}")
            assert get([vr(path, f"{t}_out")]) == get([vr(path, f"{t}_in")])
        assert fmu.getBinary([vr(path, "Binary_out")]) == [bytes.fromhex("0a0b")]
        assert fmu.getString([vr(path, "String_out")]) == ["hello"]
        for t, value in FEED3.items():
            getattr(fmu, f"set{t}")([vr(path, f"{t}_in")], value)
            # direct feedthrough: visible before any step
            assert getattr(fmu, f"get{t}")([vr(path, f"{t}_out")]) == value, t
        fmu.setBinary([vr(path, "Binary_in")], [b"\x00\xff\x00"])
        fmu.setInt64([vr(path, "Enumeration_in")], [1])
        fmu.setFloat64([vr(path, "Float64_array_in")], [1e-300, -0.0, 9007199254740993.0])
        fmu.doStep(0.0, 0.1)
        for t, value in FEED3.items():
            assert getattr(fmu, f"get{t}")([vr(path, f"{t}_out")]) == value, t
        assert fmu.getBinary([vr(path, "Binary_out")]) == [b"\x00\xff\x00"]
        assert fmu.getInt64([vr(path, "Enumeration_out")]) == [1]
        assert fmu.getFloat64([vr(path, "Float64_array_out")], nValues=3) == \
            [1e-300, -0.0, 9007199254740993.0]
        fmu.setBinary([vr(path, "Binary_in")], [b""])
        assert fmu.getBinary([vr(path, "Binary_out")]) in ([b""], [None])

        # the FMU keeps copies: changing the caller's buffers afterwards changes nothing
        s = create_string_buffer(b"mutable")
        vrs = (fmi3.fmi3ValueReference * 1)(vr(path, "String_in"))
        fmu.fmi3SetString(fmu.component, vrs, 1, (fmi3.fmi3String * 1)(cast(s, fmi3.fmi3String)), 1)
        s.value = b"CHANGED"
        b = (c_uint8 * 3)(1, 2, 3)
        vrs = (fmi3.fmi3ValueReference * 1)(vr(path, "Binary_in"))
        fmu.fmi3SetBinary(fmu.component, vrs, 1, (c_size_t * 1)(3),
                          (fmi3.fmi3Binary * 1)(cast(b, fmi3.fmi3Binary)), 1)
        b[0] = 99
        assert fmu.getString([vr(path, "String_out")]) == ["mutable"]
        assert fmu.getBinary([vr(path, "Binary_out")]) == [b"\x01\x02\x03"]
        fmu.terminate()


def test_feedthrough2_echoes_every_type(fmus):
    path = fmus / "Feedthrough2.fmu"
    r = fmpy.simulate_fmu(str(path))
    assert r["Real_out"][-1] == 1.7976931348623157e308
    assert r["Integer_out"][-1] == -2147483648
    assert bool(r["Boolean_out"][-1]) is True
    assert r["Enumeration_out"][-1] == 3
    with opened(path) as fmu:
        start2(fmu)
        assert fmu.getString([vr(path, "String_out")]) == [b"hello"]
        fmu.setReal([vr(path, "Real_in")], [-0.1])
        fmu.setInteger([vr(path, "Integer_in")], [2147483647])
        fmu.setBoolean([vr(path, "Boolean_in")], [False])
        fmu.setString([vr(path, "String_in")], ["wörld ✓"])
        fmu.setInteger([vr(path, "Enumeration_in")], [2])
        fmu.doStep(0.0, 0.1)
        assert fmu.getReal([vr(path, "Real_out")]) == [-0.1]
        assert fmu.getInteger([vr(path, "Integer_out")]) == [2147483647]
        assert fmu.getBoolean([vr(path, "Boolean_out")]) == [False]
        assert fmu.getString([vr(path, "String_out")]) == ["wörld ✓".encode()]
        assert fmu.getInteger([vr(path, "Enumeration_out")]) == [2]
        fmu.terminate()


def test_gain3_direct_feedthrough(fmus):
    path = fmus / "Gain3.fmu"
    u, y, k, c = (vr(path, n) for n in "uykc")
    with opened(path) as fmu:
        start3(fmu)
        assert fmu.getFloat64([y]) == [0.5]  # k * 0 + c
        fmu.setFloat64([u], [3.0])
        assert fmu.getFloat64([y]) == [6.5]  # no step needed
        fmu.setFloat64([k, c], [-1.0, 0.25])  # tunable in Step Mode
        assert fmu.getFloat64([y]) == [-2.75]
        fmu.doStep(0.0, 0.1)
        assert fmu.getFloat64([y]) == [-2.75]
        fmu.terminate()
    signal = np.array([(0.0, 3.0), (1.0, 3.0)], dtype=[("time", np.float64), ("u", np.float64)])
    r = fmpy.simulate_fmu(str(path), input=signal)
    assert (r["y"] == 6.5).all()


def test_terminator3_stops_at_t_end(fmus):
    path = fmus / "Terminator3.fmu"
    log = Log()
    r = fmpy.simulate_fmu(str(path), output_interval=0.05, debug_logging=True, logger=log.fmi3)
    assert r["time"][-1] == pytest.approx(0.35, abs=1e-12)
    assert r["x"][-1] == 0.35
    assert "terminating at t_end" in log.text()
    # by hand: terminateSimulation, lastSuccessfulTime = t_end, then no more steps
    log = Log()
    with opened(path, log) as fmu:
        start3(fmu)
        for i in range(3):
            assert fmu.doStep(i * 0.1, 0.1)[1] is False
        event, terminate, early, last = fmu.doStep(0.30000000000000004, 0.1)
        assert (event, terminate, early, last) == (False, True, False, 0.35)
        assert fmu.getFloat64([vr(path, "x")]) == [0.35]
        raises_status(3, fmu.doStep, 0.35, 0.05)
        fmu.terminate()
    assert any("terminating at t_end" in m for s, c, m in log if s == 0 and c == "logEvents")


def test_terminator2_sets_terminated_status(fmus):
    path = fmus / "Terminator2.fmu"
    r = fmpy.simulate_fmu(str(path), output_interval=0.1)
    assert list(r["time"])[-1] == 0.35 and r["x"][-1] == 0.35
    log = Log()
    with opened(path, log) as fmu:
        start2(fmu)
        for i in range(3):
            fmu.doStep(i * 0.1, 0.1)
        assert fmu.getBooleanStatus(fmi2.fmi2Terminated) is False
        raises_status(fmi2.fmi2Discard, fmu.doStep, 0.30000000000000004, 0.1)
        assert fmu.getBooleanStatus(fmi2.fmi2Terminated) is True
        assert fmu.getRealStatus(fmi2.fmi2LastSuccessfulTime) == 0.35
        assert fmu.getReal([vr(path, "x")]) == [0.35]
        raises_status(fmi2.fmi2Error, fmu.doStep, 0.35, 0.05)
        fmu.terminate()
    assert "terminating at t_end" in log.text()


@pytest.mark.parametrize("fatal,status", [(False, 3), (True, 4)])
def test_failer3_fails_at_t_fail(fmus, fatal, status):
    log = Log()
    with pytest.raises(FMICallException) as e:
        fmpy.simulate_fmu(str(fmus / "Failer3.fmu"), start_values={"fatal": fatal},
                          logger=log.fmi3)
    assert e.value.function == "fmi3DoStep" and e.value.status == status
    assert (status, "logStatusError", "Failer3: simulated failure at t=0.5") in log
    with opened(fmus / "Failer3.fmu", Log()) as fmu:  # error state: no more steps
        fmu.setBoolean([vr(fmus / "Failer3.fmu", "fatal")], [fatal])
        start3(fmu)
        fmu.doStep(0.0, 0.25)
        raises_status(status, fmu.doStep, 0.25, 0.25)
        if not fatal:
            raises_status(3, fmu.doStep, 0.25, 0.25)
            fmu.reset()  # leaves the error state
            start3(fmu)
            fmu.doStep(0.0, 0.25)


# ---------------------------------------------------------------- mass-spring-damper

# MsdMass / MsdCoupled reproduce mimic's built-in units msd_mass / msd_coupled
# (engine/cosim/src/reference/msd.rs) bit for bit. Two references here: _rust_rk4 is a
# transcription of msd.rs (same operations in the same order: results must be EQUAL),
# _generic_rk4 an independent vector RK4 of the same equations (agreement to 1e-12).

MSD_MASS_DEFAULTS = dict(m=1.0, k=10.0, c=0.1, x0=1.0, v0=0.0, substeps=10)
MSD_COUPLED_DEFAULTS = dict(m=1.0, k=10.0, c=0.1, kc=100.0, cc=1.0, x0=0.0, v0=0.0, substeps=10)


def _rust_rk4(x, v, h, a):
    """fn rk4 of msd.rs, term by term."""
    k1x, k1v = v, a(x, v)
    k2x, k2v = v + 0.5 * h * k1v, a(x + 0.5 * h * k1x, v + 0.5 * h * k1v)
    k3x, k3v = v + 0.5 * h * k2v, a(x + 0.5 * h * k2x, v + 0.5 * h * k2v)
    k4x, k4v = v + h * k3v, a(x + h * k3x, v + h * k3v)
    return (x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
            v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v))


class RustMass:
    """MsdMass of msd.rs (do_step)."""

    def __init__(self, p):
        self.p, self.x, self.v, self.F = p, p["x0"], p["v0"], 0.0

    def step(self, dt):
        m, k, c = (self.p[q] for q in ("m", "k", "c"))
        f, n = self.F, max(self.p["substeps"], 1)
        h = dt / n
        for _ in range(n):
            self.x, self.v = _rust_rk4(self.x, self.v, h, lambda x, v: (-k * x - c * v + f) / m)


class RustCoupled:
    """MsdCoupled of msd.rs (do_step, update_force)."""

    def __init__(self, p):
        self.p, self.x, self.v, self.x_in, self.v_in = p, p["x0"], p["v0"], 0.0, 0.0
        self.update_force()

    def set_inputs(self, x_in, v_in):
        self.x_in, self.v_in = x_in, v_in
        self.update_force()

    def update_force(self):
        p = self.p
        self.F = p["kc"] * (self.x - self.x_in) + p["cc"] * (self.v - self.v_in)

    def step(self, dt):
        m, k, c, kc, cc = (self.p[q] for q in ("m", "k", "c", "kc", "cc"))
        x1, v1, n = self.x_in, self.v_in, max(self.p["substeps"], 1)
        h = dt / n

        def a(x, v):
            return (-k * x - c * v - kc * (x - x1) - cc * (v - v1)) / m
        for _ in range(n):
            self.x, self.v = _rust_rk4(self.x, self.v, h, a)
        self.update_force()


def _generic_rk4(f, y, h):
    """Classic RK4 for y' = f(y), y a list (an implementation independent of msd.rs)."""
    def shifted(k, s):
        return [yi + s * ki for yi, ki in zip(y, k)]
    k1 = f(y)
    k2 = f(shifted(k1, h / 2))
    k3 = f(shifted(k2, h / 2))
    k4 = f(shifted(k3, h))
    return [yi + h * (a + 2 * b + 2 * c + d) / 6 for yi, a, b, c, d in zip(y, k1, k2, k3, k4)]


def _coupling_force(p, x2, v2, x1, v1):
    return p["kc"] * (x2 - x1) + p["cc"] * (v2 - v1)


class GenericMass:
    def __init__(self, p):
        self.p, self.y, self.F = p, [p["x0"], p["v0"]], 0.0

    def rhs(self, y):
        p = self.p
        return [y[1], (self.F - p["k"] * y[0] - p["c"] * y[1]) / p["m"]]

    def step(self, dt):
        n = max(self.p["substeps"], 1)
        for _ in range(n):
            self.y = _generic_rk4(self.rhs, self.y, dt / n)


class GenericCoupled:
    def __init__(self, p):
        self.p, self.y, self.u = p, [p["x0"], p["v0"]], [0.0, 0.0]

    @property
    def F(self):
        return _coupling_force(self.p, self.y[0], self.y[1], *self.u)

    def rhs(self, y):
        p = self.p
        force = _coupling_force(p, y[0], y[1], *self.u)
        return [y[1], -(p["k"] * y[0] + p["c"] * y[1] + force) / p["m"]]

    def step(self, dt):
        n = max(self.p["substeps"], 1)
        for _ in range(n):
            self.y = _generic_rk4(self.rhs, self.y, dt / n)


def _simulate_alone(path, start_values):
    """simulate_fmu with a 10 ms output grid (its step sizes are t[i+1] - t[i]). Inputs
    keep the start values given here (an FMPy input signal would be interpolated as
    w0 v0 + w1 v1, which is not always exactly v0 for a constant signal)."""
    return fmpy.simulate_fmu(str(path), stop_time=10.0, output_interval=0.01,
                             start_values=start_values)


@pytest.mark.parametrize("version", [3, 2])
def test_msd_mass_alone_matches_msd_rs(fmus, version):
    path = fmus / f"MsdMass{version}.fmu"
    for params, force in [({}, 0.0), (dict(m=2.0, k=5.0, c=0.3, x0=-1.0, v0=3.0, substeps=3), 2.5),
                          (dict(substeps=0), -1.0)]:
        r = _simulate_alone(path, {**params, "F": force} if force else params)
        assert r["time"][0] == 0.0 and r["time"][-1] == pytest.approx(10.0, abs=1e-9)
        assert np.isfinite(r["x"]).all() and np.isfinite(r["v"]).all()
        rust = RustMass({**MSD_MASS_DEFAULTS, **params})
        generic = GenericMass({**MSD_MASS_DEFAULTS, **params})
        rust.F = generic.F = force
        ref, gen = [(rust.x, rust.v)], [tuple(generic.y)]
        for t0, t1 in zip(r["time"][:-1], r["time"][1:]):
            rust.step(float(t1 - t0))
            generic.step(float(t1 - t0))
            ref.append((rust.x, rust.v))
            gen.append(tuple(generic.y))
        ref, gen = np.array(ref), np.array(gen)
        assert np.array_equal(r["x"], ref[:, 0]) and np.array_equal(r["v"], ref[:, 1]), params
        np.testing.assert_allclose(r["x"], gen[:, 0], rtol=0, atol=1e-12)
        np.testing.assert_allclose(r["v"], gen[:, 1], rtol=0, atol=1e-12)


@pytest.mark.parametrize("version", [3, 2])
def test_msd_coupled_alone_matches_msd_rs(fmus, version):
    path = fmus / f"MsdCoupled{version}.fmu"
    r = _simulate_alone(path, {})
    assert (r["x"] == 0).all() and (r["v"] == 0).all() and (r["F"] == 0).all()  # at rest
    params = dict(x0=0.5, v0=-0.2, kc=50.0, substeps=4)
    r = _simulate_alone(path, {**params, "x_in": 0.1, "v_in": -0.3})
    p = {**MSD_COUPLED_DEFAULTS, **params}
    rust, generic = RustCoupled(p), GenericCoupled(p)
    rust.set_inputs(0.1, -0.3)
    generic.u = [0.1, -0.3]
    ref, gen = [(rust.x, rust.v, rust.F)], [(*generic.y, generic.F)]
    for t0, t1 in zip(r["time"][:-1], r["time"][1:]):
        rust.step(float(t1 - t0))
        generic.step(float(t1 - t0))
        ref.append((rust.x, rust.v, rust.F))
        gen.append((*generic.y, generic.F))
    ref, gen = np.array(ref), np.array(gen)
    for i, name in enumerate(["x", "v", "F"]):
        assert np.isfinite(r[name]).all()
        assert np.array_equal(r[name], ref[:, i]), name
        np.testing.assert_allclose(r[name], gen[:, i], rtol=0, atol=1e-12)


def test_msd_coupled_force_is_direct_feedthrough(fmus):
    path = fmus / "MsdCoupled3.fmu"
    x_in, v_in, F, x0, v0 = (vr(path, n) for n in ["x_in", "v_in", "F", "x0", "v0"])
    with opened(path) as fmu:
        fmu.setFloat64([x0, v0], [0.5, 0.25])
        fmu.enterInitializationMode(startTime=0.0)
        assert fmu.getFloat64([F]) == [100.0 * 0.5 + 1.0 * 0.25]  # at initialization
        fmu.setFloat64([x_in], [0.125])
        assert fmu.getFloat64([F]) == [100.0 * (0.5 - 0.125) + 1.0 * 0.25]  # after a set
        fmu.exitInitializationMode()
        fmu.setFloat64([v_in], [-1.0])  # in Step Mode: no step needed
        assert fmu.getFloat64([F]) == [100.0 * (0.5 - 0.125) + 1.0 * (0.25 + 1.0)]
        fmu.doStep(0.0, 0.001)  # and after a step, from the new state
        x, v = fmu.getFloat64([vr(path, "x"), vr(path, "v")])
        assert fmu.getFloat64([F]) == [100.0 * (x - 0.125) + 1.0 * (v - -1.0)]
        fmu.terminate()
    md = fmpy.read_model_description(str(path))
    deps = {md.modelVariables[md.modelVariables.index(o.variable)].name:
            sorted(d.name for d in o.dependencies) for o in md.outputs}
    assert deps == {"F": ["v_in", "x_in"], "x": [], "v": []}
    md = fmpy.read_model_description(str(fmus / "MsdMass3.fmu"))
    assert all(o.dependencies == [] for o in md.outputs)


@pytest.mark.parametrize("name", ["MsdMass3", "MsdCoupled2"])
def test_msd_rejects_what_msd_rs_rejects(fmus, name):
    path = fmus / f"{name}.fmu"
    for params in [{"m": 0.0}, {"m": -1.0}, {"substeps": -1}]:
        log = Log()
        with opened(path, log) as fmu:
            (key, value), = params.items()
            if key == "substeps":
                (fmu.setInt32 if name.endswith("3") else fmu.setInteger)([vr(path, key)], [value])
            else:
                (fmu.setFloat64 if name.endswith("3") else fmu.setReal)([vr(path, key)], [value])
            (start3 if name.endswith("3") else start2)(fmu)
            raises_status(3, fmu.doStep, 0.0, 0.001)
        assert f"{name}: m must be > 0 and substeps >= 0" in log.text()


class _Slave:
    """An FMU3Slave / FMU2Slave driven by name through FMPy's low-level API."""

    def __init__(self, fmu, path):
        self.fmu, self.path = fmu, path
        self.v3 = isinstance(fmu, fmi3.FMU3Slave)
        self.vrs = {v.name: v.valueReference for v in
                    fmpy.read_model_description(str(path)).modelVariables}

    def set(self, **values):
        for name, value in values.items():
            if isinstance(value, int):
                (self.fmu.setInt32 if self.v3 else self.fmu.setInteger)([self.vrs[name]], [value])
            else:
                (self.fmu.setFloat64 if self.v3 else self.fmu.setReal)([self.vrs[name]], [value])

    def get(self, *names):
        vrs = [self.vrs[n] for n in names]
        return self.fmu.getFloat64(vrs) if self.v3 else self.fmu.getReal(vrs)

    def enter_initialization(self, stop):
        if self.v3:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
        else:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()

    def step(self, t, h):
        result = self.fmu.doStep(t, h)
        if self.v3:
            assert result == (False, False, False, pytest.approx(t + h, abs=1e-12))


# the msd_split scenario, with substeps and v0 off their defaults
MSD_SPLIT_MASS = dict(MSD_MASS_DEFAULTS, m=1.0, k=10.0, c=0.1, x0=1.0, substeps=7)
MSD_SPLIT_COUPLED = dict(MSD_COUPLED_DEFAULTS, m=1.5, k=20.0, c=0.2, kc=100.0, cc=1.0, v0=0.25)


def _msd_split_in_python(model_mass, model_coupled, h, n):
    """The Gauss-Seidel loop of the FMU master below, with Python models."""
    mass, coupled = model_mass(MSD_SPLIT_MASS), model_coupled(MSD_SPLIT_COUPLED)

    def state():
        if isinstance(mass, RustMass):
            return (mass.x, mass.v, coupled.x, coupled.v, coupled.F)
        return (*mass.y, *coupled.y, coupled.F)

    def set_coupled_inputs(x, v):
        if isinstance(coupled, RustCoupled):
            coupled.set_inputs(x, v)
        else:
            coupled.u = [x, v]

    x1, v1 = state()[:2]
    set_coupled_inputs(x1, v1)
    rows = [(0.0, *state())]
    for i in range(n):
        mass.F = coupled.F
        mass.step(h)
        x1, v1 = state()[:2]
        set_coupled_inputs(x1, v1)
        coupled.step(h)
        rows.append(((i + 1) * h, *state()))
    return np.array(rows)


@pytest.mark.parametrize("version", [3, 2])
def test_msd_split_cosimulation_with_fmpy_master(fmus, version):
    """msd_split (10 s, h = 1 ms, Gauss-Seidel) by a master written here with FMPy's
    FMU3Slave / FMU2Slave: the mass steps with F from the coupled unit, then the coupled
    unit gets x_in, v_in from the mass and steps; F is read back."""
    h, n, stop = 0.001, 10_000, 10.0
    paths = fmus / f"MsdMass{version}.fmu", fmus / f"MsdCoupled{version}.fmu"
    with opened(paths[0]) as fmu_mass, opened(paths[1]) as fmu_coupled:
        mass, coupled = _Slave(fmu_mass, paths[0]), _Slave(fmu_coupled, paths[1])
        mass.set(**{k: v for k, v in MSD_SPLIT_MASS.items() if MSD_MASS_DEFAULTS[k] != v})
        coupled.set(**{k: v for k, v in MSD_SPLIT_COUPLED.items() if MSD_COUPLED_DEFAULTS[k] != v})
        for s in (mass, coupled):
            s.enter_initialization(stop)
        x1, v1 = mass.get("x", "v")
        coupled.set(x_in=x1, v_in=v1)
        x2, v2, F = coupled.get("x", "v", "F")
        mass.set(F=F)
        for s in (mass, coupled):
            s.fmu.exitInitializationMode()
        rows = [(0.0, x1, v1, x2, v2, F)]
        for i in range(n):
            t = i * h
            mass.set(F=F)
            mass.step(t, h)
            x1, v1 = mass.get("x", "v")
            coupled.set(x_in=x1, v_in=v1)
            coupled.step(t, h)
            x2, v2, F = coupled.get("x", "v", "F")
            rows.append(((i + 1) * h, x1, v1, x2, v2, F))
        assert mass.get("time") == [pytest.approx(stop, abs=1e-9)]
        for s in (mass, coupled):
            s.fmu.terminate()
    fmu = np.array(rows)
    print(f"\nMsdMass{version} + MsdCoupled{version}, t = {fmu[-1, 0]:g}: x1 = {fmu[-1, 1]!r}, "
          f"v1 = {fmu[-1, 2]!r}, x2 = {fmu[-1, 3]!r}, v2 = {fmu[-1, 4]!r}, F = {fmu[-1, 5]!r}")
    assert np.isfinite(fmu).all()
    assert fmu[:, 1].max() > 0.9 and fmu[:, 1].min() < -0.5  # mass 1 oscillates
    assert abs(fmu[:, 5]).max() > 10  # and the coupling carries force

    rust = _msd_split_in_python(RustMass, RustCoupled, h, n)
    assert np.array_equal(fmu, rust)  # bit for bit
    generic = _msd_split_in_python(GenericMass, GenericCoupled, h, n)
    diff = abs(fmu - generic).max(axis=0)
    print(f"max |FMU - independent RK4| (x1, v1, x2, v2, F): {diff[1:]}")
    np.testing.assert_allclose(fmu, generic, rtol=0, atol=1e-12)


# ---------------------------------------------------------------- FMU states


@pytest.mark.parametrize("name", ["Dahlquist3", "Feedthrough3", "BouncingBall3", "MsdCoupled3"])
def test_fmu_state_round_trip_fmi3(fmus, name):
    path = fmus / f"{name}.fmu"
    md = fmpy.read_model_description(str(path))
    outs = [v.valueReference for v in md.modelVariables
            if v.causality == "output" and v.type == "Float64"]
    n = sum(int(np.prod(v.shape)) if v.shape else 1 for v in md.modelVariables
            if v.valueReference in outs)
    with opened(path) as fmu:
        start3(fmu)
        fmu.doStep(0.0, 0.2)
        state = fmu.getFMUState()
        blob = fmu.serializeFMUState(state)
        if name == "Feedthrough3":
            fmu.setString([vr(path, "String_in")], ["later"])
        fmu.doStep(0.2, 0.3)
        after = fmu.getFloat64(outs, nValues=n)
        fmu.setFMUState(state)
        assert fmu.getFloat64([vr(path, "time")]) == [0.2]
        fmu.doStep(0.2, 0.3)
        assert fmu.getFloat64(outs, nValues=n) == after or name == "Feedthrough3"
        restored = fmu.deserializeFMUState(blob)
        fmu.setFMUState(restored)
        if name == "Feedthrough3":
            assert fmu.getString([vr(path, "String_out")]) == ["hello"]
            assert fmu.getBinary([vr(path, "Binary_out")]) == [bytes.fromhex("0a0b")]
        fmu.doStep(0.2, 0.3)
        assert fmu.getFloat64(outs, nValues=n) == after or name == "Feedthrough3"
        fmu.freeFMUState(state)
        fmu.freeFMUState(restored)
        raises_status(3, fmu.deserializeFMUState, blob[:-1])
        fmu.terminate()


def test_fmu_state_round_trip_fmi2(fmus):
    path = fmus / "Dahlquist2.fmu"
    with opened(path) as fmu:
        start2(fmu)
        fmu.doStep(0.0, 0.1)
        state = fmu.getFMUstate()
        blob = fmu.serializeFMUstate(state)
        fmu.doStep(0.1, 0.1)
        after = fmu.getReal([1])
        restored = fmu.deSerializeFMUstate(blob)
        fmu.setFMUstate(restored)
        fmu.doStep(0.1, 0.1)
        assert fmu.getReal([1]) == after == [0.81]
        fmu.freeFMUstate(state)
        fmu.freeFMUstate(restored)
        fmu.terminate()


def test_stateless_fmus_refuse_fmu_states(fmus):
    with opened(fmus / "Stateless3.fmu", Log()) as fmu:
        start3(fmu)
        raises_status(3, fmu.getFMUState)
    with opened(fmus / "Stateless2.fmu", Log()) as fmu:
        start2(fmu)
        raises_status(3, fmu.getFMUstate)


# ---------------------------------------------------------------- errors


def test_wrong_token_fails_instantiation(fmus):
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        with opened(fmus / "Dahlquist3.fmu", log, guid="{not-the-token}"):
            pass
    assert "instantiationToken \"{not-the-token}\" does not match" in log.text()
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        with opened(fmus / "Dahlquist2.fmu", log, guid="{not-the-guid}"):
            pass
    assert "fmuGUID \"{not-the-guid}\" does not match" in log.text()


def test_fmi3_checks_value_references_and_call_order(fmus):
    path = fmus / "Dahlquist3.fmu"
    log = Log()
    with opened(path, log) as fmu:
        raises_status(3, fmu.doStep, 0.0, 0.1)  # before initialization
        raises_status(3, fmu.getFloat64, [1])  # no get in Instantiated
        raises_status(3, fmu.setFloat64, [1], [5.0])  # x is a calculated output
        fmu.setFloat64([3], [4.0])  # x0 (a parameter) may be set now
        start3(fmu, stop=1.0)
        assert fmu.getFloat64([1]) == [4.0]
        raises_status(3, fmu.getFloat64, [42])
        assert "unknown value reference 42" in log.text()
        raises_status(3, fmu.getInt32, [1])  # wrong type
        assert "is of type Float64, not Int32" in log.text()
        raises_status(3, fmu.setFloat64, [2], [2.0])  # fixed parameter in Step Mode
        assert "cannot be set in Step Mode" in log.text()
        vals = (fmi3.fmi3Float64 * 2)()
        vrs = (fmi3.fmi3ValueReference * 1)(1)
        raises_status(3, fmu.fmi3GetFloat64, fmu.component, vrs, 1, vals, 2)  # nValues
        raises_status(3, fmu.doStep, 0.5, 0.1)  # not the FMU's time
        raises_status(3, fmu.doStep, 0.0, 2.0)  # past stopTime
        raises_status(3, fmu.enterEventMode)
        raises_status(3, fmu.enterStepMode)
        n = c_size_t()  # (fmpy's getNumberOfVariableDependencies wrapper is broken)
        raises_status(3, fmu.fmi3GetNumberOfVariableDependencies, fmu.component, 1, byref(n))
        raises_status(3, fmu.exitInitializationMode)
        fmu.doStep(0.0, 0.1)
        assert fmu.getFloat64([0, 1]) == [0.1, 4.0 * 0.9]
        fmu.terminate()
        raises_status(3, fmu.doStep, 0.1, 0.1)  # after terminate
        fmu.reset()
        start3(fmu)
        assert fmu.getFloat64([1]) == [1.0]  # start values again


def test_fmi2_checks_value_references_and_call_order(fmus):
    log = Log()
    with opened(fmus / "Dahlquist2.fmu", log) as fmu:
        raises_status(3, fmu.doStep, 0.0, 0.1)
        raises_status(3, fmu.getReal, [1])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        raises_status(3, fmu.setupExperiment)
        fmu.exitInitializationMode()
        raises_status(3, fmu.getReal, [42])
        assert "unknown value reference 42" in log.text()
        raises_status(3, fmu.getInteger, [1])
        raises_status(3, fmu.setReal, [2], [2.0])
        fmu.doStep(0.0, 0.1)
        assert fmu.getReal([1]) == [0.9]
        fmu.terminate()


def test_model_exchange_is_refused(fmus):
    log = Log()
    md = fmpy.read_model_description(str(fmus / "Dahlquist3.fmu"))
    unzipdir = fmpy.extract(str(fmus / "Dahlquist3.fmu"))
    try:
        fmu = fmi3.FMU3Model(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="Dahlquist3")
        with pytest.raises(Exception):
            fmu.instantiate(logMessage=log.fmi3)
        fmu.freeLibrary()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    assert "supports Co-Simulation only" in log.text()


def test_broken_fixtures(fmus):
    with pytest.raises(Exception):
        fmpy.read_model_description(str(fmus / "corrupt.fmu"))
    with pytest.raises(Exception, match="modelDescription.xml"):
        fmpy.read_model_description(str(fmus / "no_model_description.fmu"))

    for name in ["no_linux_binary", "missing_function", "model_exchange_only"]:
        with contextlib.redirect_stdout(io.StringIO()):
            fmpy.dump(str(fmus / f"{name}.fmu"))

    path = fmus / "no_linux_binary.fmu"
    assert validate_fmu(str(path)) == []
    with zipfile.ZipFile(path) as zf:
        assert [n for n in zf.namelist() if n.startswith("binaries/")] == \
            ["binaries/x86_64-windows/Dahlquist3.dll"]
    with pytest.raises(Exception, match="cannot be simulated on the current platform"):
        fmpy.simulate_fmu(str(path))

    path = fmus / "missing_function.fmu"
    assert validate_fmu(str(path)) == []
    with pytest.raises(Exception, match="fmi3DoStep"):
        fmpy.simulate_fmu(str(path))

    path = fmus / "model_exchange_only.fmu"
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    assert md.coSimulation is None and md.modelExchange.modelIdentifier == "Dahlquist3"
    with pytest.raises(Exception):
        fmpy.simulate_fmu(str(path), fmi_type="CoSimulation")
