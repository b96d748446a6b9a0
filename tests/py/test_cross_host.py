"""Cross-host: the master in one Linux network namespace, the unit server in another,
joined by a veth pair and talking Zenoh over TCP across it. Skipped, with the reason, where
namespaces cannot be made (not root, no iproute2)."""

import shutil
import subprocess
import uuid

import pytest

from conftest import REPO


def sh(*args, check=True):
    return subprocess.run(list(args), capture_output=True, text=True, check=check)


@pytest.fixture()
def two_hosts():
    if shutil.which("ip") is None:
        pytest.skip("iproute2 (`ip`) is not installed")
    tag = uuid.uuid4().hex[:6]
    master, unit = f"mimic-m-{tag}", f"mimic-u-{tag}"
    probe = sh("ip", "netns", "add", master, check=False)
    if probe.returncode != 0:
        pytest.skip(f"cannot create network namespaces here: {probe.stderr.strip()}")
    try:
        sh("ip", "netns", "add", unit)
        sh("ip", "link", "add", f"vm{tag}", "type", "veth", "peer", "name", f"vu{tag}")
        sh("ip", "link", "set", f"vm{tag}", "netns", master)
        sh("ip", "link", "set", f"vu{tag}", "netns", unit)
        for ns, dev, addr in [(master, f"vm{tag}", "10.77.0.1/24"), (unit, f"vu{tag}", "10.77.0.2/24")]:
            sh("ip", "-n", ns, "addr", "add", addr, "dev", dev)
            sh("ip", "-n", ns, "link", "set", dev, "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")
        yield master, unit
    finally:
        sh("ip", "netns", "del", master, check=False)
        sh("ip", "netns", "del", unit, check=False)


def test_master_and_unit_server_on_two_hosts(two_hosts, mimic_bin, tmp_path):
    master_ns, unit_ns = two_hosts
    text = (REPO / "scenarios" / "msd_split.toml").read_text().replace("stop = 10.0", "stop = 2.0")
    text = text.replace('script = "reports/', f'script = "{REPO}/scenarios/reports/')
    local = tmp_path / "local.toml"
    local.write_text(text)
    remote = tmp_path / "remote.toml"
    remote.write_text(
        text.replace('kind = "msd_mass"', 'kind = "msd_mass"\nremote = true')
        + '\n[zenoh]\nendpoint = "tcp/10.77.0.1:7447"\n'
    )
    server = subprocess.Popen(
        ["ip", "netns", "exec", unit_ns, mimic_bin, "serve", str(remote), "--unit", "mass"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )
    try:
        run = subprocess.run(
            ["ip", "netns", "exec", master_ns, mimic_bin, "run", str(remote), "--out", str(tmp_path / "r"), "-q"],
            capture_output=True, text=True, timeout=90,
        )
        assert run.returncode == 0, run.stderr
        assert server.wait(timeout=10) == 0
    finally:
        server.kill()
    assert subprocess.run([mimic_bin, "run", str(local), "--out", str(tmp_path / "l"), "-q"]).returncode == 0
    assert (tmp_path / "r" / "msd.csv").read_bytes() == (tmp_path / "l" / "msd.csv").read_bytes()
