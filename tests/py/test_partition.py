"""Network partitions between a master and its remote unit, in two Linux network namespaces
joined by a veth pair: the unit side's veth is taken down mid-run. Shorter than the Zenoh
lease (2 s): the run goes on and its recording equals a local run's byte for byte. Longer
(30 s, past the 10 s lease): the run ends with a "partitioned" error naming the unit, exit
1, rows kept, and the server exits 4 naming its lost master. Skipped, with the reason,
where namespaces cannot be made."""

import shutil
import subprocess
import threading
import time
import uuid

import pytest

from conftest import REPO


def sh(*args, check=True):
    return subprocess.run(list(args), capture_output=True, text=True, check=check)


@pytest.fixture()
def pair():
    """Master namespace 10.78.0.1, unit namespace 10.78.0.2, and the unit side's veth."""
    if shutil.which("ip") is None:
        pytest.skip("iproute2 (`ip`) is not installed")
    tag = uuid.uuid4().hex[:6]
    master, unit = f"mimic-pm-{tag}", f"mimic-pu-{tag}"
    probe = sh("ip", "netns", "add", master, check=False)
    if probe.returncode != 0:
        pytest.skip(f"cannot create network namespaces here: {probe.stderr.strip()}")
    veth_m, veth_u = f"pm{tag}", f"pu{tag}"
    try:
        sh("ip", "netns", "add", unit)
        sh("ip", "link", "add", veth_m, "type", "veth", "peer", "name", veth_u)
        for ns, dev, addr in [(master, veth_m, "10.78.0.1/24"), (unit, veth_u, "10.78.0.2/24")]:
            sh("ip", "link", "set", dev, "netns", ns)
            sh("ip", "-n", ns, "addr", "add", addr, "dev", dev)
            sh("ip", "-n", ns, "link", "set", dev, "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")
        yield master, unit, veth_u
    finally:
        for ns in (master, unit):
            sh("ip", "netns", "del", ns, check=False)


def systems(tmp_path, stop):
    text = (REPO / "scenarios" / "msd_split.toml").read_text().replace("stop = 10.0", f"stop = {stop}\nreal_time_factor = 1.0")
    text = text.replace('[report]\nscript = "reports/msd_split.py"\n', "")
    local = tmp_path / "local.toml"
    local.write_text(text)
    remote = tmp_path / "remote.toml"
    remote.write_text(
        text.replace('kind = "msd_mass"', 'kind = "msd_mass"\nremote = true\ntimeout_ms = 20000')
        + '\n[zenoh]\nendpoint = "tcp/10.78.0.1:7447"\nallow_plaintext = true\n'
    )
    return local, remote


def cut(ns, dev, after, seconds):
    """Takes `dev` down in `ns` `after` seconds from now, for `seconds`, in a thread."""

    def run():
        time.sleep(after)
        sh("ip", "-n", ns, "link", "set", dev, "down")
        time.sleep(seconds)
        sh("ip", "-n", ns, "link", "set", dev, "up")

    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


def start(mimic_bin, master_ns, unit_ns, remote, out):
    server = subprocess.Popen(["ip", "netns", "exec", unit_ns, mimic_bin, "serve", str(remote), "--unit", "mass"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    master = subprocess.Popen(["ip", "netns", "exec", master_ns, mimic_bin, "run", str(remote), "--out", str(out), "-q"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return server, master


def test_a_partition_shorter_than_the_lease_leaves_the_result_unchanged(pair, mimic_bin, tmp_path):
    master_ns, unit_ns, veth = pair
    local, remote = systems(tmp_path, stop=6.0)
    server, master = start(mimic_bin, master_ns, unit_ns, remote, tmp_path / "r")
    try:
        link = cut(unit_ns, veth, after=2.0, seconds=2.0)
        err = master.communicate(timeout=90)[1]
        link.join()
        assert master.returncode == 0, err
        assert server.wait(timeout=15) == 0, server.stderr.read()
    finally:
        master.kill()
        server.kill()
    assert subprocess.run([mimic_bin, "run", str(local), "--out", str(tmp_path / "l"), "-q"]).returncode == 0
    assert (tmp_path / "r" / "msd.csv").read_bytes() == (tmp_path / "l" / "msd.csv").read_bytes()


def test_a_partition_past_the_lease_ends_the_run_naming_it(pair, mimic_bin, tmp_path):
    master_ns, unit_ns, veth = pair
    _, remote = systems(tmp_path, stop=60.0)
    server, master = start(mimic_bin, master_ns, unit_ns, remote, tmp_path / "r")
    try:
        link = cut(unit_ns, veth, after=2.0, seconds=30.0)
        began = time.monotonic()
        err = master.communicate(timeout=60)[1]
        ended = time.monotonic() - began
        assert master.returncode == 1, err
        assert "unit 'mass' failed" in err and "partitioned: no word from the unit" in err, err
        assert ended < 2.0 + 25.0, f"the error took {ended:.1f} s"
        server_err = server.communicate(timeout=30)[1]
        assert server.returncode == 4 and "is gone" in server_err, server_err
        link.join()
    finally:
        master.kill()
        server.kill()
    rows = (tmp_path / "r" / "msd.csv").read_text().splitlines()
    # Paced at real time, the run has recorded (2 s - its start-up) x 100 rows when the link
    # goes down: 100-150 on this machine, fewer under load (exactly 100 once, 2026-12-22); more
    # than 50 rows, in order and intact, show that what was produced before the partition is kept.
    assert len(rows) > 50, f"rows before the partition are kept ({len(rows)})"
    times = [float(r.split(",")[0]) for r in rows[1:]]
    assert times == sorted(times) and all(len(r.split(",")) == 5 for r in rows[1:]), "rows intact"
    assert all(len(r.split(",")) == len(rows[0].split(",")) for r in rows), "no half row"
