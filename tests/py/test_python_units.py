"""Python units in-process through the `mimic` module (PyO3), against the Rust reference."""

import textwrap

import mimic
import numpy as np
import pytest

from conftest import REPO

HEAD = """
[system]
stop = 2.0
step = 0.001
algorithm = "ALGO"
"""

RUST_MASS = """
[[units]]
name = "mass"
kind = "msd_mass"
parameters = { m = 1.0, k = 10.0, c = 0.1, x0 = 1.0, substeps = 10 }
"""

PY_MASS = """
[[units]]
name = "mass"
kind = "python"
module = "msd_units:Mass"
parameters = { m = 1.0, k = 10.0, c = 0.1, x0 = 1.0, substeps = 10 }
"""

REST = """
[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = { m = 1.5, k = 20.0, c = 0.2, kc = 100.0, cc = 1.0 }
[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
[[recorders]]
file = "msd.csv"
variables = ["mass.x", "mass.v", "coupled.x", "coupled.F"]
"""


def run(tmp_path, text, name):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    return mimic.System.load(str(path)).run(out=str(tmp_path / name))


@pytest.mark.parametrize("algorithm", ["jacobi", "gauss-seidel", "variable"])
def test_python_plant_reproduces_rust_to_the_last_bit(tmp_path, algorithm):
    head = HEAD.replace("ALGO", algorithm)
    if algorithm == "variable":
        head = head.replace("stop = 2.0", "stop = 0.5") + "[system.variable]\nrtol = 1e-2\n"
    rust = run(tmp_path, head + RUST_MASS + REST, "rust")
    py = run(tmp_path, head + PY_MASS + REST, "py")
    r, p = rust["recordings"]["msd.csv"], py["recordings"]["msd.csv"]
    assert set(r) == {"time", "mass.x", "mass.v", "coupled.x", "coupled.F"}
    assert len(r["time"]) > 2000 if algorithm != "variable" else len(r["time"]) > 10
    for col in r:
        assert np.array_equal(r[col], p[col]), f"{col} differs between the Rust and the Python plant"
    assert rust["summary"]["steps"] == py["summary"]["steps"]
    assert rust["summary"]["rejected_steps"] == py["summary"]["rejected_steps"]


def test_system_api(tmp_path):
    s = mimic.System.load(str(REPO / "scenarios" / "msd_split.toml"))
    assert s.name == "msd_split" and s.units == ["mass", "coupled"] and s.algorithm == "gauss-seidel"
    res = s.run()
    rec = res["recordings"]["msd.csv"]
    assert rec["time"].dtype == np.float64 and rec["time"][-1] == 10.0
    assert res["summary"]["steps"] == 10000
    again = s.run()  # a second run reloads the system and gives the same numbers
    assert np.array_equal(again["recordings"]["msd.csv"]["mass.x"], rec["mass.x"])


def test_invalid_system_raises_system_file_error(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(HEAD.replace("ALGO", "jacobi") + PY_MASS.replace("msd_units:Mass", "msd_units:Nope"))
    with pytest.raises(mimic.SystemFileError, match="module 'msd_units' has no attribute 'Nope'"):
        mimic.System.load(str(bad))
    bad.write_text(HEAD.replace("ALGO", "jacobi") + "[[units]]\nname = \"p\"\nkind = \"python\"\n")
    with pytest.raises(mimic.SystemFileError, match="parameter 'module' is required"):
        mimic.System.load(str(bad))
    assert issubclass(mimic.SystemFileError, mimic.MimicError)


def exploding(tmp_path, nan):
    text = textwrap.dedent(f"""
        [system]
        stop = 1.0
        step = 0.01
        [[units]]
        name = "boom"
        kind = "python"
        module = "msd_units:Exploding"
        parameters = {{ after = 0.5, nan = {str(nan).lower()} }}
        [[recorders]]
        file = "rows.csv"
        variables = ["boom.y"]
    """)
    path = tmp_path / "boom.toml"
    path.write_text(text)
    return mimic.System.load(str(path))


def test_python_exception_names_the_unit_and_keeps_rows(tmp_path):
    with pytest.raises(mimic.RunError) as e:
        exploding(tmp_path, nan=False).run(out=str(tmp_path / "o"))
    msg = str(e.value)
    assert "unit 'boom' failed in do_step at t = 0.5 s" in msg
    assert "ZeroDivisionError: the unit divided by zero on purpose" in msg
    rows = (tmp_path / "o" / "rows.csv").read_text().splitlines()
    assert len(rows) == 1 + 51 and rows[-1].startswith("0.5,")


def test_python_nan_output_is_refused(tmp_path):
    with pytest.raises(mimic.RunError, match="unit 'boom': output 'y' is NaN"):
        exploding(tmp_path, nan=True).run(out=str(tmp_path / "o"))


def test_array_outputs_come_through_numpy(tmp_path):
    text = textwrap.dedent("""
        [system]
        stop = 0.3
        step = 0.1
        [[units]]
        name = "vec"
        kind = "python"
        module = "msd_units:Vector"
        [[recorders]]
        file = "q.csv"
        variables = ["vec.q"]
    """)
    path = tmp_path / "v.toml"
    path.write_text(text)
    rec = mimic.System.load(str(path)).run(out=str(tmp_path / "o"))["recordings"]["q.csv"]
    assert np.allclose(rec["vec.q[2]"], 3.0 * rec["time"])


def test_describe_and_kinds():
    assert "python" in [k for k, _ in mimic.kinds()]
    assert 'modelName="msd_mass"' in mimic.describe("msd_mass")


def three_way_system(tmp_path, port, where):
    """The split oscillator with the Python plant `where` = in-process | zenoh | process."""
    import shutil

    shutil.copy(REPO / "tests" / "py" / "msd_units.py", tmp_path / "msd_units.py")
    remote = "remote = true\n" if where == "zenoh" else ""
    text = HEAD.replace("ALGO", "jacobi") + PY_MASS.replace('module = "msd_units:Mass"', f'module = "msd_units:Mass"\n{remote}') + REST
    text += f'\n[zenoh]\nendpoint = "tcp/127.0.0.1:{port}"\n'
    path = tmp_path / f"{where}.toml"
    path.write_text(text)
    return path


def test_python_plant_is_bitwise_equal_in_process_over_zenoh_and_across_processes(tmp_path, mimic_bin):
    import subprocess
    import threading

    inproc = mimic.System.load(str(three_way_system(tmp_path, 17491, "in-process"))).run(out=str(tmp_path / "a"))

    # Over Zenoh in one process: the plant is served from a thread of this interpreter.
    path = three_way_system(tmp_path, 17492, "zenoh")
    server = threading.Thread(target=mimic._native.serve_system_unit, args=(str(path), "mass"), daemon=True)
    server.start()
    zen = mimic.System.load(str(path)).run(out=str(tmp_path / "b"))
    server.join(timeout=10)
    assert not server.is_alive(), "the served unit ends when the master terminates it"

    # Across processes: `mimic run` starts `python -m mimic_adapters serve` for the plant.
    path = three_way_system(tmp_path, 17493, "process")
    run = subprocess.run([mimic_bin, "run", str(path), "--out", str(tmp_path / "c"), "-q"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    a = (tmp_path / "a" / "msd.csv").read_bytes()
    assert a == (tmp_path / "b" / "msd.csv").read_bytes(), "in one process over Zenoh"
    assert a == (tmp_path / "c" / "msd.csv").read_bytes(), "across processes"
    assert inproc["summary"]["steps"] == zen["summary"]["steps"] == 2000


def test_a_failing_master_leaves_no_python_child_behind(tmp_path, mimic_bin):
    """The launched Python unit dies with the master, even when the master fails."""
    import shutil
    import subprocess
    import time

    shutil.copy(REPO / "tests" / "py" / "msd_units.py", tmp_path / "msd_units.py")
    text = textwrap.dedent("""
        [system]
        name = "orphans"
        stop = 1.0
        step = 0.01
        [zenoh]
        endpoint = "tcp/127.0.0.1:17494"
        [[units]]
        name = "boom"
        kind = "python"
        module = "msd_units:Exploding"
        parameters = { after = 0.2 }
    """)
    path = tmp_path / "orphans.toml"
    path.write_text(text)
    run = subprocess.run([mimic_bin, "run", str(path), "--out", str(tmp_path / "o"), "-q"], capture_output=True, text=True, timeout=120)
    assert run.returncode == 1 and "ZeroDivisionError" in run.stderr, run.stderr
    time.sleep(0.5)
    ps = subprocess.run(["ps", "-eo", "args"], capture_output=True, text=True).stdout
    assert str(path) not in ps, "a mimic_adapters child outlived its master"
