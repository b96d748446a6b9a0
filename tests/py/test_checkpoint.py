"""Checkpoint and resume, and Ctrl-C, with real processes: a master with a remote Rust unit
(`mimic serve`), a Python unit and a MuJoCo unit (both child processes) is SIGKILLed after
its third checkpoint and resumed with `mimic run --resume`; its recordings equal an
uninterrupted run's byte for byte."""

import os
import shutil
import signal
import subprocess
import time

import pytest

from conftest import REPO

PORT = 17611


def system_text(port, stop=3.0, rtf=1.0):
    return f"""
[system]
name = "ckpt"
stop = {stop}
step = 0.01
algorithm = "gauss-seidel"
real_time_factor = {rtf}

[zenoh]
endpoint = "tcp/127.0.0.1:{port}"

[[units]]
name = "pymass"
kind = "python"
module = "msd_units:Mass"
parameters = {{ m = 1.0, k = 10.0, c = 0.1, x0 = 1.0 }}

[[units]]
name = "coupled"
kind = "msd_coupled"
remote = true
timeout_ms = 5000
parameters = {{ m = 1.5, k = 20.0, c = 0.2, kc = 100.0, cc = 1.0 }}

[[units]]
name = "j1"
kind = "signal"
parameters = {{ shape = "step", offset = 1.2, amplitude = -0.8, t0 = 0.2 }}

[[units]]
name = "arm"
kind = "python"
module = "mimic_adapters.mujoco_unit:MujocoUnit"
parameters = {{ model = "planar3", keyframe = "home", substeps = 10, sites = ["p3_ee"] }}

[[connections]]
from = "pymass.x"
to = "coupled.x_in"

[[connections]]
from = "pymass.v"
to = "coupled.v_in"

[[connections]]
from = "coupled.F"
to = "pymass.F"

[[connections]]
from = "j1.y"
to = "arm.ctrl[0]"

[[connections]]
from = "coupled.x"
to = "arm.ctrl[1]"

[[recorders]]
file = "msd.csv"
variables = ["pymass.x", "pymass.v", "coupled.x", "coupled.F"]

[[recorders]]
file = "arm.csv"
variables = ["j1.y", "arm.q", "arm.qd", "arm.p3_ee.pos"]
every = 2
"""


@pytest.fixture()
def system(tmp_path):
    shutil.copy(REPO / "tests" / "py" / "msd_units.py", tmp_path / "msd_units.py")
    path = tmp_path / "ckpt.toml"
    path.write_text(system_text(PORT))
    return path


def serve(mimic_bin, path, unit="coupled"):
    return subprocess.Popen([mimic_bin, "serve", str(path), "--unit", unit], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def children_of_marker(marker):
    """Processes whose command line contains `marker` (the test's temp dir)."""
    found = []
    for pid in os.listdir("/proc"):
        if pid.isdigit():
            try:
                cmd = open(f"/proc/{pid}/cmdline", "rb").read().replace(b"\0", b" ").decode(errors="replace")
            except OSError:
                continue
            if marker in cmd and "pytest" not in cmd:
                found.append((int(pid), cmd))
    return found


def wait_gone(marker, timeout=20.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and children_of_marker(marker):
        time.sleep(0.2)
    return children_of_marker(marker)


def uninterrupted(mimic_bin, path, out):
    server = serve(mimic_bin, path)
    try:
        run = subprocess.run([mimic_bin, "run", path, "--out", out, "-q"], capture_output=True, text=True, timeout=90)
        assert run.returncode == 0, run.stderr
        assert server.wait(timeout=15) == 0
    finally:
        server.kill()


def test_a_run_killed_after_its_third_checkpoint_resumes_to_the_same_bytes(mimic_bin, system, tmp_path):
    uninterrupted(mimic_bin, system, tmp_path / "whole")

    out = tmp_path / "cut"
    server = serve(mimic_bin, system)
    master = subprocess.Popen([mimic_bin, "run", system, "--out", out, "--checkpoint-every", "0.5s"], stderr=subprocess.PIPE, text=True)
    seen = []
    try:
        for line in master.stderr:
            seen.append(line)
            if line.startswith("checkpoint 3 at"):
                time.sleep(0.3)  # rows past the checkpoint reach the files
                master.send_signal(signal.SIGKILL)
                break
        master.wait(timeout=10)
        assert master.returncode == -signal.SIGKILL, "".join(seen)
        assert any("checkpoint 3 at t = 1.5 s" in s for s in seen), "".join(seen)
        # The server sees its master gone and exits 4 (run identity, #18): never reused.
        assert server.wait(timeout=20) == 4
    finally:
        master.kill()
        server.kill()
    cut = (out / "msd.csv").read_bytes()
    whole = (tmp_path / "whole" / "msd.csv").read_bytes()
    assert len(cut) < len(whole), "the run was killed before its end"

    server = serve(mimic_bin, system)
    try:
        resumed = subprocess.run([mimic_bin, "run", "--resume", out], capture_output=True, text=True, timeout=90)
        assert resumed.returncode == 0, resumed.stderr
        assert "resumed from checkpoint 3 at t = 1.5 s" in resumed.stderr, resumed.stderr
        assert server.wait(timeout=15) == 0
    finally:
        server.kill()
    for f in ["msd.csv", "arm.csv"]:
        assert (out / f).read_bytes() == (tmp_path / "whole" / f).read_bytes(), f"{f} differs after resume"
    assert not wait_gone(str(tmp_path)), "no unit process is left behind"


def test_resume_refuses_an_edited_system_file(mimic_bin, tmp_path):
    path = tmp_path / "local.toml"
    text = (REPO / "scenarios" / "msd_split.toml").read_text().replace('[report]\nscript = "reports/msd_split.py"\n', "")
    path.write_text(text)
    run = subprocess.run([mimic_bin, "run", path, "--out", tmp_path / "o", "-q", "--checkpoint-every", "2s"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "o" / "checkpoint.mimic").exists()
    path.write_text(text.replace("kc = 100.0", "kc = 101.0"))
    again = subprocess.run([mimic_bin, "run", "--resume", tmp_path / "o"], capture_output=True, text=True, timeout=60)
    assert again.returncode == 3
    assert "changed since the checkpoint" in again.stderr and "local.toml" in again.stderr, again.stderr
    (tmp_path / "o" / "checkpoint.mimic").write_bytes(b"MIMICCK\0garbage")
    garbled = subprocess.run([mimic_bin, "run", "--resume", tmp_path / "o"], capture_output=True, text=True, timeout=60)
    assert garbled.returncode == 3 and "checkpoint.mimic" in garbled.stderr and "unreadable" in garbled.stderr, garbled.stderr


def test_checkpoints_need_units_that_serialize_their_state(mimic_bin, tmp_path):
    path = tmp_path / "fault.toml"
    path.write_text('[system]\nstop = 1.0\nstep = 0.01\n[[units]]\nname = "boom"\nkind = "fault"\n')
    run = subprocess.run([mimic_bin, "run", path, "--out", tmp_path / "o", "--checkpoint-every", "0.1"], capture_output=True, text=True, timeout=60)
    assert run.returncode == 3
    assert "--checkpoint-every" in run.stderr and "'boom' cannot" in run.stderr, run.stderr
    bad = subprocess.run([mimic_bin, "run", path, "--checkpoint-every", "soon"], capture_output=True, text=True, timeout=60)
    assert bad.returncode == 3 and "expected a positive simulated time" in bad.stderr, bad.stderr


def test_ctrl_c_ends_the_run_cleanly(mimic_bin, tmp_path):
    shutil.copy(REPO / "tests" / "py" / "msd_units.py", tmp_path / "msd_units.py")
    path = tmp_path / "ckpt.toml"
    path.write_text(system_text(PORT + 1, stop=30.0))
    server = serve(mimic_bin, path)
    # A terminal's Ctrl-C goes to the foreground process group: the master's.
    master = subprocess.Popen([mimic_bin, "run", path, "--out", tmp_path / "o"], stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        time.sleep(4.0)
        os.killpg(master.pid, signal.SIGINT)
        err = master.communicate(timeout=30)[1]
        assert master.returncode == 130, err
        assert "interrupted at t = " in err and "complete up to there" in err, err
        assert server.wait(timeout=15) == 0, "the served unit was terminated by its master"
    finally:
        master.kill()
        server.kill()
    for f, fields in [("msd.csv", 5), ("arm.csv", None)]:
        text = (tmp_path / "o" / f).read_text()
        assert text.endswith("\n")
        rows = text.splitlines()
        width = len(rows[0].split(","))
        assert fields is None or width == fields
        assert len(rows) > 50 and all(len(r.split(",")) == width for r in rows), f"{f}: a half row"
    assert not wait_gone(str(tmp_path)), "no unit process is left behind"
