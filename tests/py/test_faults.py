"""Isolation and faults (issue 18) through the `mimic` binary: a hung Python unit, a disk
that fills up while recording. Each run ends with exit 1 and an error naming the culprit,
and leaves a CSV of complete rows only. Zenoh ports 7860-7899."""

import os
import signal
import subprocess
import textwrap
import time
from pathlib import Path

import pytest

from conftest import REPO

HUNG_PORT = 7861


def run_mimic(mimic_bin, *args, timeout=90):
    """Runs `mimic ARGS` in its own process group; on a timeout the whole group is killed
    (so that a hung run leaves nothing behind) and the test fails."""
    proc = subprocess.Popen(
        [mimic_bin, *map(str, args)],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "NO_COLOR": "1", "MIMIC_PYTHON": str(REPO / ".venv" / "bin" / "python")},
        start_new_session=True,
    )
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        pytest.fail(f"mimic {' '.join(map(str, args))} did not end within {timeout} s:\n{err[-3000:]}")
    return proc.returncode, out, err


def processes_with(marker: str) -> list[int]:
    """Live processes whose command line contains `marker` (zombies have none)."""
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if marker in cmdline:
            pids.append(int(entry.name))
    return pids


def is_alive(pid: int) -> bool:
    """Whether process `pid` exists and is not a zombie."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


def csv_rows(path: Path) -> tuple[list[str], list[list[float]], str]:
    """The header, the rows (every one complete: as many numbers as the header has columns)
    and the raw text of a recorder's CSV."""
    text = path.read_text()
    assert text.endswith("\n"), f"{path} ends in half a row: {text[-80:]!r}"
    lines = text.splitlines()
    header = lines[0].split(",")
    rows = []
    for n, line in enumerate(lines[1:], start=2):
        fields = line.split(",")
        assert len(fields) == len(header), f"{path}:{n} is not a complete row: {line!r}"
        rows.append([float(x) for x in fields])
    return header, rows, text


HUNG_UNIT = '''
import time

import mimic


class Hung(mimic.Unit):
    """y = t until `hang_at`, then do_step never returns"""

    def __init__(self, hang_at=0.5, pid_file=""):
        self.hang_at, self.y = float(hang_at), 0.0
        if pid_file:
            with open(pid_file, "w") as f:
                f.write(str(__import__("os").getpid()))

    def describe(self):
        return [mimic.output("y", 0.0)]

    def do_step(self, t, dt):
        if t >= self.hang_at - 1e-12:
            while True:
                time.sleep(3600)
        self.y = t + dt
'''


def test_a_hung_python_unit_times_out_names_itself_is_killed_and_keeps_the_rows(mimic_bin, tmp_path):
    # A marker only this test's child has on its command line: the system file's path.
    marker = f"hung_marker_{os.getpid()}_{time.monotonic_ns()}"
    (tmp_path / "hung_units.py").write_text(HUNG_UNIT)
    pid_file = tmp_path / "child.pid"
    system = tmp_path / f"{marker}.toml"
    system.write_text(
        textwrap.dedent(
            f"""
            [system]
            name = "hung"
            stop = 2.0
            step = 0.01

            [[units]]
            name = "stuck"
            kind = "python"
            module = "hung_units:Hung"
            timeout_ms = 1500
            parameters = {{ hang_at = 0.5, pid_file = "{pid_file}" }}

            [[recorders]]
            file = "hung.csv"
            variables = ["stuck.y"]

            [zenoh]
            endpoint = "tcp/127.0.0.1:{HUNG_PORT}"
            """
        )
    )
    out = tmp_path / "out"
    started = time.monotonic()
    code, _, err = run_mimic(mimic_bin, "run", system, "--out", out, "--no-report", timeout=60)
    elapsed = time.monotonic() - started
    assert code == 1, f"exit {code}:\n{err}"
    assert "unit 'stuck' failed in do_step at t = 0.5" in err, err
    assert "no reply within 1500 ms to 'do_step'" in err, err
    assert elapsed < 30, f"the run took {elapsed:.1f} s to give up on a unit with timeout_ms = 1500"

    # The child is gone: neither its command line nor its pid is left.
    child = int(pid_file.read_text())
    deadline = time.monotonic() + 5
    while (processes_with(marker) or is_alive(child)) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not processes_with(marker), f"the hung unit's process survived the master: {processes_with(marker)}"
    assert not is_alive(child), f"the hung unit's process {child} survived the master"

    # Every communication point before the hang is recorded, in complete rows.
    header, rows, _ = csv_rows(out / "hung.csv")
    assert header == ["time [s]", "stuck.y"]
    times = [r[0] for r in rows]
    assert times == [round(0.01 * k, 2) for k in range(51)], times[-5:]
    assert all(abs(y - t) < 1e-12 for t, y in rows)


DISK_SYSTEM = """
[system]
name = "disk_full"
stop = 20.0
step = 0.001

[[units]]
name = "mass"
kind = "msd_mass"
parameters = { m = 1.0, k = 10.0, c = 0.1, x0 = 1.0 }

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


@pytest.fixture()
def small_disk(tmp_path):
    """A 64 KiB tmpfs, unmounted afterwards; skipped where mounting is not allowed."""
    mnt = tmp_path / "small"
    mnt.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(mnt)], capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a small tmpfs to fill up (needs root): {mounted.stderr.strip()}")
    try:
        yield mnt
    finally:
        subprocess.run(["umount", "-l", str(mnt)], check=False)


def capacity(disk: Path) -> int:
    """How many bytes one more file can take on `disk` now (found by filling it)."""
    probe = disk / "probe"
    size = 0
    with open(probe, "wb", buffering=0) as f:
        try:
            while True:
                size += f.write(b"\0" * 1000)
        except OSError:
            pass
    probe.unlink()
    return size


def test_a_full_disk_fails_the_run_naming_the_file_and_leaves_complete_rows(mimic_bin, tmp_path, small_disk):
    system = tmp_path / "disk_full.toml"
    system.write_text(DISK_SYSTEM)
    full = tmp_path / "full"
    code, _, err = run_mimic(mimic_bin, "run", system, "--out", full, "--no-report")
    assert code == 0, err
    reference = (full / "msd.csv").read_text()

    # The disk ends half way through a row: a recorder that wrote what fits would leave
    # half a row (if the space ends on a row's end by chance, take a page more).
    room = capacity(small_disk)
    for n in range(8):
        if reference[room - 1] != "\n":
            break
        (small_disk / f"filler{n}").write_bytes(b"\0")
        room = capacity(small_disk)
    assert reference[room - 1] != "\n" and len(reference) > 4 * room, "the case needs a recording that ends mid-row on the disk"

    code, _, err = run_mimic(mimic_bin, "run", system, "--out", small_disk, "--no-report")
    csv = small_disk / "msd.csv"
    assert code == 1, f"exit {code}: a run whose recording did not fit must fail\n{err}"
    assert f"recorder '{csv}'" in err and "No space left on device" in err, err
    assert err.count("No space left on device") <= 2, f"one failure, reported once:\n{err}"

    header, rows, text = csv_rows(csv)
    assert header[0] == "time [s]" and len(header) == 5
    # Every row that fit completely is kept, and nothing else: the undisturbed run's rows up
    # to the last one that ends on the disk.
    assert text == reference[: reference.rindex("\n", 0, room) + 1], (len(text), room)
    assert f"{csv}: {len(rows)} rows" in err, err


def test_a_disk_that_is_full_from_the_start_fails_before_any_step(mimic_bin, tmp_path, small_disk):
    # Fill the disk first: the header itself does not fit.
    with open(small_disk / "filler", "wb", buffering=0) as f:
        try:
            while True:
                f.write(b"\0" * 4096)
        except OSError:
            pass
    system = tmp_path / "disk_full.toml"
    system.write_text(DISK_SYSTEM)
    code, _, err = run_mimic(mimic_bin, "run", system, "--out", small_disk, "--no-report")
    assert code == 1, err
    assert "msd.csv" in err and "No space left on device" in err, err
