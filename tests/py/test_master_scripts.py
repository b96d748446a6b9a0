"""Master scripts in Python: systems built in code, stepped, read, steered, saved and
restored, hooked and swept, over the same Rust master as `mimic run` (issue #23)."""

from pathlib import Path

import numpy as np
import pytest

import mimic
import msd_units

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
SPLIT = REPO / "scenarios" / "msd_split.toml"
COLUMNS = ["mass.x", "mass.v", "coupled.x", "coupled.F"]


def split(mass=("msd_mass", {}), name="split") -> mimic.System:
    """scenarios/msd_split.toml, built in code (mass half as a kind or a Python class)."""
    kind, extra = mass
    s = mimic.System(name, stop=10.0, step="1ms", algorithm="gauss-seidel", base_dir=str(HERE))
    params = {} if isinstance(kind, mimic.Unit) else dict(m=1.0, k=10.0, c=0.1, x0=1.0)
    s.add_unit("mass", kind, **params, **extra)
    s.add_unit("coupled", "msd_coupled", m=1.5, k=20.0, c=0.2, kc=100.0, cc=1.0)
    s.connect("mass.x", "coupled.x_in").connect("mass.v", "coupled.v_in").connect("coupled.F", "mass.F")
    s.record("msd.csv", COLUMNS, every=10)
    return s


def csv_bytes(result) -> bytes:
    return (Path(result.out) / "msd.csv").read_bytes()


def same_recordings(a, b):
    ra, rb = a.recordings["msd.csv"], b.recordings["msd.csv"]
    assert ra.keys() == rb.keys()
    for k in ra:
        assert np.array_equal(ra[k], rb[k]), k


def test_coded_system_steered_mid_run_equals_the_file_with_a_timed_event(tmp_path):
    # The TOML system: scenarios/msd_split.toml plus an event that stiffens the coupling at 5 s.
    text = SPLIT.read_text().split("[report]")[0] + '\n[[events]]\ntime = 5.0\nset = "coupled.kc"\nvalue = 250.0\n'
    evented = tmp_path / "evented.toml"
    evented.write_text(text)
    reference = mimic.System.load(str(evented)).run(out=str(tmp_path / "file"))

    coded = split()
    with coded.start(out=str(tmp_path / "code")) as sim:
        assert sim.run_until(5.0) == 5.0
        assert sim.get("coupled.kc") == 100.0
        sim.set("coupled.kc", 250.0)
        assert sim.get("coupled.kc") == 250.0
        steered = sim.run()
    assert csv_bytes(steered) == csv_bytes(reference), "bit for bit, the whole CSV"
    assert steered.summary["steps"] == reference.summary["steps"] == 10_000

    # The coded system written as a file loads back to the same results.
    unsteered = split().run(out=str(tmp_path / "plain"))
    back = tmp_path / "back.toml"
    back.write_text(split().to_toml())
    reloaded = mimic.System.load(str(back)).run(out=str(tmp_path / "back"))
    assert csv_bytes(reloaded) == csv_bytes(unsteered)
    assert csv_bytes(unsteered) == csv_bytes(mimic.System.load(str(SPLIT)).run(out=str(tmp_path / "shipped")))
    assert csv_bytes(unsteered) != csv_bytes(steered)


def test_load_with_set_equals_the_command_line(tmp_path, run_mimic):
    a = mimic.System.load(str(SPLIT), set={"coupled.kc": 180.0, "system.stop": 2.0}).run(out=str(tmp_path / "py"))
    cli = run_mimic("run", SPLIT, "--out", tmp_path / "cli", "--set", "coupled.kc=180.0", "--set", "system.stop=2.0", "--no-report")
    assert cli.returncode == 0, cli.stderr
    assert csv_bytes(a) == (tmp_path / "cli" / "msd.csv").read_bytes()
    assert a.summary["end_time"] == 2.0
    with pytest.raises(mimic.SystemFileError, match="no unit named 'nobody'"):
        mimic.System.load(str(SPLIT), set={"nobody.kc": 1.0})


@pytest.mark.parametrize("mass", [("msd_mass", {}), (msd_units.Mass, {})], ids=["rust", "python-unit"])
def test_save_and_restore_replays_bit_for_bit(tmp_path, mass):
    with split(mass).start(out=str(tmp_path)) as sim:
        sim.run_until(3.0)
        saved = sim.save_state()
        assert saved.time == 3.0
        sim.run_until(6.0)
        first = (sim.get_many(["mass.x", "coupled.x", "coupled.F"]), sim.recordings(), sim.summary["steps"])
        sim.restore_state(saved)
        assert sim.time == 3.0
        sim.run_until(6.0)
        second = (sim.get_many(["mass.x", "coupled.x", "coupled.F"]), sim.recordings(), sim.summary["steps"])
        assert first[0] == second[0]
        for k in first[1]["msd.csv"]:
            assert np.array_equal(first[1]["msd.csv"][k], second[1]["msd.csv"][k]), k
        assert first[2] == second[2] == 6000
        # A what-if branch from the same state, then back to the first branch again.
        sim.restore_state(saved)
        sim.set("coupled.kc", 400.0)
        sim.run_until(6.0)
        assert sim.get("coupled.x") != first[0]["coupled.x"]
        sim.restore_state(saved)
        sim.run_until(6.0)
        assert sim.get_many(["mass.x", "coupled.x", "coupled.F"]) == first[0]
        result = sim.run()
    assert result.recordings["msd.csv"]["time"][-1] == 10.0
    assert len(result.recordings["msd.csv"]["time"]) == 1001, "the restored branch left no extra rows"


def test_hooks_see_every_step_steer_and_stop_early(tmp_path):
    seen = []
    with split().start(out=str(tmp_path / "a")) as sim:
        sim.on_step(lambda t, v: seen.append((t, v["coupled.F"])), variables=["coupled.F"])
        sim.run_until(0.01)
        assert [round(t, 9) for t, _ in seen] == [round(0.001 * k, 9) for k in range(1, 11)]
        assert seen[-1][1] == sim.get("coupled.F")

        def stop_at_half(t, v):
            return t < 0.5

        sim.clear_hooks()
        sim.on_step(stop_at_half)
        assert sim.run_until(2.0) == 0.5, "a hook returning False ends run_until at that step"
        sim.clear_hooks()
        assert sim.run_until(2.0) == 2.0

    # A hook that steers (sets kc when t reaches 5 s) equals the timed event.
    def steer(t, v):
        if t == 5.0:
            sim.set("coupled.kc", 250.0)

    with split().start(out=str(tmp_path / "hook")) as sim:
        sim.on_step(steer)
        hooked = sim.run()
    with split().start(out=str(tmp_path / "event")) as sim2:
        sim2.run_until(5.0)
        sim2.set("coupled.kc", 250.0)
        direct = sim2.run()
    assert csv_bytes(hooked) == csv_bytes(direct)


def test_errors_name_the_call_and_the_variable(tmp_path):
    with split().start(out=str(tmp_path)) as sim:
        with pytest.raises(mimic.SimulationError, match=r"sim.get\(\"mass.nope\"\): 'mass.nope': unit 'mass' has no variable 'nope'; its variables: m, k, c, F, x, v"):
            sim.get("mass.nope")
        with pytest.raises(mimic.SimulationError, match="no unit named 'nobody'"):
            sim.set("nobody.x", 1.0)
        with pytest.raises(mimic.SimulationError, match=r"sim.set\(\"coupled.kc\", True\): 'coupled.kc' is a f64 scalar; got bool"):
            sim.set("coupled.kc", True)
        with pytest.raises(mimic.SimulationError, match=r"'coupled.kc' is a f64 scalar; got str"):
            sim.set("coupled.kc", "stiff")
        with pytest.raises(mimic.SimulationError, match=r"'mass.F' cannot be set: it is connected from 'coupled.F'"):
            sim.set("mass.F", 1.0)
        with pytest.raises(mimic.SimulationError, match=r"'mass.x' cannot be set: it is an output"):
            sim.set("mass.x", 1.0)
        with pytest.raises(mimic.SimulationError, match=r"'mass.k' cannot be set: it is a fixed parameter"):
            sim.set("mass.k", 1.0)
        with pytest.raises(mimic.SimulationError, match="not a finite number"):
            sim.set("coupled.kc", float("nan"))
        with pytest.raises(mimic.SimulationError, match="after the stop time"):
            sim.run_until(11.0)
        assert sim.get("coupled.kc") == 100.0, "refused sets change nothing"
    with pytest.raises(mimic.SimulationError, match=r"sim.step\(\): the simulation is closed"):
        sim.step()
    with pytest.raises(mimic.SimulationError, match=r"sim.set.*the simulation is closed"):
        sim.set("coupled.kc", 1.0)
    with pytest.raises(mimic.SimulationError, match=r"sim.save_state\(\): the simulation is closed"):
        sim.save_state()
    assert sim.get("coupled.kc") == 100.0, "final values stay readable after terminate (FMI 3.0)"

    # Validation problems name the Python call that caused them.
    bad = mimic.System("bad", stop=1.0, step=0.1)
    bad.add_unit("m", "msd_mass", mm=3)
    with pytest.raises(mimic.SystemFileError, match=r"system 'bad' built in Python: add_unit\('m', 'msd_mass', mm=3\): unit 'm': unknown parameter 'mm'"):
        bad.validate()
    bad = split()
    bad.connect("mass.x", "coupled.flag")
    with pytest.raises(mimic.SystemFileError, match=r"connect\('mass.x', 'coupled.flag'\): 'coupled.flag': unit 'coupled' has no variable 'flag'"):
        bad.start()
    bad = split()
    bad.event(2.0, "mass.k", 3.0)
    with pytest.raises(mimic.SystemFileError, match=r"event\(2.0, 'mass.k', 3.0\): event at 2 s sets 'mass.k': it is a fixed parameter"):
        bad.run()
    with pytest.raises(TypeError, match="kind must be a kind name"):
        mimic.System("x", stop=1, step=1).add_unit("u", 42)


def test_python_objects_in_process_and_their_limits(tmp_path):
    obj = msd_units.Mass(m=1.0, k=10.0, c=0.1, x0=1.0)
    coded = split(mass=(obj, {}))
    with pytest.raises(mimic.SystemFileError, match="already exists"):
        mimic.System("x", stop=1, step=1).add_unit("m", obj, m=2.0)
    with pytest.raises(mimic.SystemFileError, match="unit 'mass' is a Python object"):
        coded.to_toml()
    with coded.start(out=str(tmp_path)) as sim:
        sim.run_until(1.0)
        assert sim.get("mass.x") == obj.x, "the object itself steps"
    # The Python class and the Rust kind agree to the last bit (msd_units.py is a twin).
    a = split(mass=(msd_units.Mass, {})).run(out=str(tmp_path / "py"))
    b = split().run(out=str(tmp_path / "rs"))
    same_recordings(a, b)


def test_result_to_pandas_and_progress(tmp_path, capfd):
    pandas = pytest.importorskip("pandas")
    result = split().run(out=str(tmp_path), progress=True)
    df = result.to_pandas()
    assert isinstance(df, pandas.DataFrame)
    assert list(df.columns) == COLUMNS and df.index.name == "time" and len(df) == 1001
    assert np.array_equal(df["mass.x"].to_numpy(), result.recordings["msd.csv"]["mass.x"])
    err = capfd.readouterr().err
    assert "split [" in err and "100.0%" in err


def test_arrays_come_back_as_numpy(tmp_path):
    s = mimic.System("vec", stop=0.3, step=0.1, base_dir=str(HERE))
    s.add_unit("v", msd_units.Vector)
    with s.start(out=str(tmp_path)) as sim:
        sim.run()
        q = sim.get("v.q")
        assert isinstance(q, np.ndarray) and q.shape == (3,)
        assert np.allclose(q, [0.3, 0.6, 0.9])
        assert sim.get("v.q[2]") == pytest.approx(0.9)


def metrics_of(result):
    """A module-level metrics function (sent to the sweep's workers by name)."""
    x = result.recordings["msd.csv"]["coupled.x"]
    return {"peak": float(np.max(np.abs(x))), "final": float(x[-1])}


def test_sweep_in_parallel_equals_separate_runs_and_reports_a_failure(tmp_path):
    system = split()
    system.set("system.stop", 1.0)
    grid = {"coupled.kc": [50.0, 100.0, 200.0, 400.0], "coupled.cc": [0.5, 1.0, 2.0, 4.0]}
    table = mimic.sweep(system, grid, metrics=["coupled.x", "mass.v"], workers=2)
    assert len(table) == 16 and not table.errors
    for row in table:
        one = mimic.System.from_toml(system.to_toml(), base_dir=str(HERE), set={"coupled.kc": row["coupled.kc"], "coupled.cc": row["coupled.cc"]})
        with one.start(out=str(tmp_path / f"{row['coupled.kc']}-{row['coupled.cc']}")) as sim:
            sim.run()
            assert (row["coupled.x"], row["mass.v"]) == (sim.get("coupled.x"), sim.get("mass.v"))

    # One combination that cannot run (a negative mass) is reported; the other 15 finish.
    combos = [{"coupled.kc": kc, "mass.m": 1.0} for kc in [50.0, 100.0, 200.0, 400.0] * 4]
    combos[7] = {"coupled.kc": 100.0, "mass.m": -1.0}
    table = mimic.sweep(system, combos, metrics=metrics_of, workers=2)
    assert [r["error"] is None for r in table].count(True) == 15
    (failed,) = table.errors
    assert failed["mass.m"] == -1.0 and "SystemFileError" in failed["error"] and "'m'" in failed["error"]
    assert all(r["peak"] > 0 for r in table if r["error"] is None)
    df = table.to_pandas() if _has_pandas() else None
    if df is not None:
        assert len(df) == 16 and df["error"].notna().sum() == 1


def _has_pandas():
    try:
        import pandas  # noqa: F401

        return True
    except ImportError:
        return False


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    import subprocess
    import sys

    out = tmp_path_factory.mktemp("fmus")
    subprocess.run([sys.executable, str(REPO / "tests" / "fmus" / "build.py"), str(out)], check=True, capture_output=True)
    return out


def test_an_fmu_in_a_coded_system_steps_saves_and_follows_fmi_rules(fmus, tmp_path):
    def with_fmu():
        s = mimic.System("split", stop=10.0, step="1ms", algorithm="gauss-seidel")
        s.add_unit("mass", "msd_mass", m=1.0, k=10.0, c=0.1, x0=1.0)
        s.add_unit("coupled", "fmu", fmu=str(fmus / "MsdCoupled3.fmu"), m=1.5, k=20.0, c=0.2, kc=100.0, cc=1.0)
        s.connect("mass.x", "coupled.x_in").connect("mass.v", "coupled.v_in").connect("coupled.F", "mass.F")
        s.record("msd.csv", COLUMNS, every=10)
        return s

    with with_fmu().start(out=str(tmp_path / "fmu")) as sim:
        sim.run_until(3.0)
        saved = sim.save_state()  # fmi3GetFMUState on the FMU, the store on the Rust unit
        sim.run_until(6.0)
        x6 = sim.get("coupled.x")
        sim.restore_state(saved)
        sim.run_until(6.0)
        assert sim.get("coupled.x") == x6
        with pytest.raises(mimic.SimulationError, match="'coupled.kc' cannot be set: it is a fixed parameter"):
            sim.set("coupled.kc", 250.0)  # the FMU declares kc fixed: FMI forbids it mid-run
        result = sim.run()
    # The C FMU is a twin of msd_coupled: the whole run equals the built-in one.
    assert csv_bytes(result) == csv_bytes(split().run(out=str(tmp_path / "rust")))


def test_a_remote_unit_in_a_coded_system_equals_the_local_run(mimic_bin, tmp_path):
    import subprocess

    def remote_split():
        s = split()
        s.set("system.stop", 2.0)
        return s

    local = remote_split().run(out=str(tmp_path / "local"))
    coded = mimic.System("split", stop=2.0, step="1ms", algorithm="gauss-seidel", zenoh={"endpoint": "tcp/127.0.0.1:17493"}, base_dir=str(HERE))
    coded.add_unit("mass", "msd_mass", remote=True, timeout_ms=3000, m=1.0, k=10.0, c=0.1, x0=1.0)
    coded.add_unit("coupled", "msd_coupled", m=1.5, k=20.0, c=0.2, kc=100.0, cc=1.0)
    coded.connect("mass.x", "coupled.x_in").connect("mass.v", "coupled.v_in").connect("coupled.F", "mass.F")
    coded.record("msd.csv", COLUMNS, every=10)
    served = tmp_path / "served.toml"
    served.write_text(coded.to_toml())  # the server reads the same system from the written file
    server = subprocess.Popen([mimic_bin, "serve", str(served), "--unit", "mass"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        with coded.start(out=str(tmp_path / "remote")) as sim:
            sim.run_until(1.0)
            assert sim.get("mass.x") == pytest.approx(sim.get_many(["mass.x"])["mass.x"])
            result = sim.run()
        assert server.wait(timeout=15) == 0, server.stderr.read()
    finally:
        server.kill()
    assert csv_bytes(result) == csv_bytes(local)


def test_the_gil_is_released_while_rust_steps(tmp_path):
    import threading

    count, done = [0], threading.Event()

    def spin():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        s = split()
        s.set("system.stop", 10.0)
        before = count[0]
        s.run(out=str(tmp_path))
        during = count[0] - before
    finally:
        done.set()
        t.join()
    # With the GIL held for the whole run the thread could not count at all.
    assert during > 1000, during
