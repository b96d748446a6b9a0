"""Units in other processes over Zenoh (peer mode on loopback): `mimic serve` + `mimic run`."""

import csv
import os
import signal
import subprocess
import time
from pathlib import Path

from conftest import REPO

PORT = 17481


def system_text(port, remote=True, rtf=0.0, stop=10.0):
    text = (REPO / "scenarios" / "msd_split.toml").read_text()
    # the copy lives elsewhere: its report script by absolute path
    text = text.replace('script = "reports/', f'script = "{REPO}/scenarios/reports/')
    text = text.replace("stop = 10.0", f"stop = {stop}\nreal_time_factor = {rtf}")
    if remote:
        text = text.replace('kind = "msd_mass"', 'kind = "msd_mass"\nremote = true\ntimeout_ms = 3000')
    return text + f'\n[zenoh]\nendpoint = "tcp/127.0.0.1:{port}"\n'


def start_server(mimic_bin, path, unit):
    return subprocess.Popen(
        [mimic_bin, "serve", str(path), "--unit", unit],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )


def test_remote_process_gives_the_local_results_to_the_last_bit(mimic_bin, tmp_path):
    remote = tmp_path / "remote.toml"
    remote.write_text(system_text(PORT))
    local = tmp_path / "local.toml"
    local.write_text(system_text(PORT, remote=False))
    server = start_server(mimic_bin, remote, "mass")
    try:
        run = subprocess.run([mimic_bin, "run", remote, "--out", tmp_path / "r", "-q"], capture_output=True, text=True, timeout=60)
        assert run.returncode == 0, run.stderr
        assert server.wait(timeout=10) == 0, "the server exits after terminate"
    finally:
        server.kill()
    ok = subprocess.run([mimic_bin, "run", local, "--out", tmp_path / "l", "-q"], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert (tmp_path / "r" / "msd.csv").read_bytes() == (tmp_path / "l" / "msd.csv").read_bytes()


def test_killing_the_unit_process_mid_run_names_it_and_keeps_rows(mimic_bin, tmp_path):
    path = tmp_path / "remote.toml"
    path.write_text(system_text(PORT + 1, rtf=1.0, stop=30.0))
    server = start_server(mimic_bin, path, "mass")
    master = subprocess.Popen([mimic_bin, "run", path, "--out", tmp_path / "o", "-q"], stderr=subprocess.PIPE, text=True)
    time.sleep(2.5)
    server.send_signal(signal.SIGKILL)
    server.wait()
    err = master.communicate(timeout=30)[1]
    assert master.returncode == 1, err
    assert "unit 'mass' failed" in err and "last completed communication point" in err, err
    assert "disappeared" in err or "no reply" in err, err
    rows = list(csv.reader(open(tmp_path / "o" / "msd.csv")))
    times = [float(r[0]) for r in rows[1:]]
    assert len(times) > 20, "rows recorded before the kill are on disk"
    assert all(abs(b - a - 0.01) < 1e-9 for a, b in zip(times, times[1:])), "no row lost or out of order"


def test_a_server_whose_master_is_killed_exits_naming_the_lost_master(mimic_bin, tmp_path):
    path = tmp_path / "remote.toml"
    path.write_text(system_text(PORT + 2, rtf=1.0, stop=30.0))
    server = start_server(mimic_bin, path, "mass")
    master = subprocess.Popen([mimic_bin, "run", path, "--out", tmp_path / "o", "-q"], stderr=subprocess.PIPE, text=True)
    try:
        time.sleep(2.5)
        master.send_signal(signal.SIGKILL)
        master.wait()
        start = time.monotonic()
        _, err = server.communicate(timeout=15)
        assert server.returncode == 4, err
        assert "the master of run" in err and "is gone" in err, err
        assert time.monotonic() - start < 15
    finally:
        server.kill()
        master.kill()


def test_a_server_whose_master_never_starts_exits_within_its_connect_timeout(mimic_bin, tmp_path):
    path = tmp_path / "remote.toml"
    path.write_text(system_text(PORT + 3).replace("[zenoh]\n", "[zenoh]\nconnect_timeout_ms = 2000\n"))
    start = time.monotonic()
    server = subprocess.run([mimic_bin, "serve", path, "--unit", "mass"], capture_output=True, text=True, timeout=30)
    assert server.returncode == 4, server.stderr
    assert f"cannot reach the master at tcp/127.0.0.1:{PORT + 3} within 2000 ms" in server.stderr, server.stderr
    assert time.monotonic() - start < 15
