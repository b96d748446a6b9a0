"""Cross-host: the master in one Linux network namespace, the unit server in another,
joined by a veth pair and talking Zenoh across it: plaintext TCP only where the file says
the network is trusted (`allow_plaintext`), otherwise refused at start; mutual TLS with a
password (certificates made in the test by scripts/make-certs.sh); an intruder in a third
namespace with certificates of its own CA gets nothing and the run is unharmed; a wrong
password fails at connect with exit 4. Skipped, with the reason, where namespaces cannot
be made (not root, no iproute2)."""

import shutil
import subprocess
import uuid

import pytest

from conftest import REPO


def sh(*args, check=True):
    return subprocess.run(list(args), capture_output=True, text=True, check=check)


@pytest.fixture()
def hosts():
    """Three namespaces on one bridge: master 10.77.0.1, unit 10.77.0.2, intruder 10.77.0.3."""
    if shutil.which("ip") is None:
        pytest.skip("iproute2 (`ip`) is not installed")
    tag = uuid.uuid4().hex[:6]
    names = [f"mimic-m-{tag}", f"mimic-u-{tag}", f"mimic-x-{tag}"]
    probe = sh("ip", "netns", "add", names[0], check=False)
    if probe.returncode != 0:
        pytest.skip(f"cannot create network namespaces here: {probe.stderr.strip()}")
    bridge = f"mb{tag}"
    try:
        for ns in names[1:]:
            sh("ip", "netns", "add", ns)
        sh("ip", "netns", "exec", names[0], "ip", "link", "add", bridge, "type", "bridge")
        sh("ip", "-n", names[0], "link", "set", bridge, "up")
        for k, ns in enumerate(names):
            inside, outside = f"v{k}{tag}", f"w{k}{tag}"
            sh("ip", "link", "add", inside, "type", "veth", "peer", "name", outside)
            sh("ip", "link", "set", inside, "netns", ns)
            sh("ip", "link", "set", outside, "netns", names[0])
            sh("ip", "-n", names[0], "link", "set", outside, "master", bridge)
            sh("ip", "-n", names[0], "link", "set", outside, "up")
            sh("ip", "-n", ns, "addr", "add", f"10.77.0.{k + 1}/24", "dev", inside)
            sh("ip", "-n", ns, "link", "set", inside, "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")
        yield names
    finally:
        for ns in names:
            sh("ip", "netns", "del", ns, check=False)


def split_system(tmp_path, zenoh):
    """msd_split (2 s) with the mass served remotely under `zenoh`, and its local twin."""
    text = (REPO / "scenarios" / "msd_split.toml").read_text().replace("stop = 10.0", "stop = 2.0")
    text = text.replace('script = "reports/', f'script = "{REPO}/scenarios/reports/')
    local = tmp_path / "local.toml"
    local.write_text(text)
    remote = text.replace('kind = "msd_mass"', 'kind = "msd_mass"\nremote = true\nwait_ms = 20000') + "\n" + zenoh
    return local, remote


def tls_zenoh(cert, password_file, endpoint="tls/10.77.0.1:7447"):
    return (
        f'[zenoh]\nendpoint = "{endpoint}"\nconnect_timeout_ms = 5000\n'
        f'[zenoh.tls]\nroot_ca = "certs/ca.pem"\ncertificate = "certs/{cert}.pem"\nprivate_key = "certs/{cert}.key"\n'
        f'[zenoh.auth]\nuser = "lab"\npassword_file = "{password_file}"\n'
    )


def make_certs(directory, *names):
    spec = [f"{n}=IP:10.77.0.{k + 1}" for k, n in enumerate(names)]
    sh(str(REPO / "scripts" / "make-certs.sh"), str(directory), *spec)


def in_ns(ns, *args):
    return ["ip", "netns", "exec", ns, *args]


def run_pair(mimic_bin, master_ns, unit_ns, master_file, unit_file, out):
    server = subprocess.Popen(in_ns(unit_ns, mimic_bin, "serve", str(unit_file), "--unit", "mass"),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        run = subprocess.run(in_ns(master_ns, mimic_bin, "run", str(master_file), "--out", str(out), "-q"),
                             capture_output=True, text=True, timeout=90)
        assert run.returncode == 0, run.stderr
        assert server.wait(timeout=10) == 0, server.stderr.read()
    finally:
        server.kill()


def test_plaintext_across_hosts_only_where_the_file_trusts_the_network(hosts, mimic_bin, tmp_path):
    master_ns, unit_ns, _ = hosts
    local, remote = split_system(tmp_path, '[zenoh]\nendpoint = "tcp/10.77.0.1:7447"\n')
    refused = tmp_path / "refused.toml"
    refused.write_text(remote)
    r = subprocess.run([mimic_bin, "run", str(refused), "--out", str(tmp_path / "x"), "-q"], capture_output=True, text=True)
    assert r.returncode == 3 and "allow_plaintext" in r.stderr and "tls/10.77.0.1:7447" in r.stderr, r.stderr
    trusted = tmp_path / "trusted.toml"
    trusted.write_text(remote.replace('endpoint = "tcp/10.77.0.1:7447"', 'endpoint = "tcp/10.77.0.1:7447"\nallow_plaintext = true'))
    run_pair(mimic_bin, master_ns, unit_ns, trusted, trusted, tmp_path / "r")
    assert subprocess.run([mimic_bin, "run", str(local), "--out", str(tmp_path / "l"), "-q"]).returncode == 0
    assert (tmp_path / "r" / "msd.csv").read_bytes() == (tmp_path / "l" / "msd.csv").read_bytes()


def test_mutual_tls_across_hosts_keeps_an_intruder_out(hosts, mimic_bin, tmp_path):
    master_ns, unit_ns, intruder_ns = hosts
    make_certs(tmp_path / "certs", "master", "unit")
    (tmp_path / "password").write_text("lab-secret\n")
    local, _ = split_system(tmp_path, "")
    _, master_text = split_system(tmp_path, tls_zenoh("master", "password"))
    _, unit_text = split_system(tmp_path, tls_zenoh("unit", "password"))
    (tmp_path / "master.toml").write_text(master_text)
    (tmp_path / "unit.toml").write_text(unit_text)
    # The intruder: its own CA and certificate, the right password, the same file.
    evil = tmp_path / "evil"
    make_certs(evil / "certs", "x", "y", "intruder")
    (evil / "password").write_text("lab-secret\n")
    _, evil_text = split_system(evil, tls_zenoh("intruder", "password").replace('endpoint = "tls/10.77.0.1:7447"', 'mode = "client"\nconnect = ["tls/10.77.0.1:7447"]'))
    (evil / "intruder.toml").write_text(evil_text)

    server = subprocess.Popen(in_ns(unit_ns, mimic_bin, "serve", str(tmp_path / "unit.toml"), "--unit", "mass"),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        master = subprocess.Popen(in_ns(master_ns, mimic_bin, "run", str(tmp_path / "master.toml"), "--out", str(tmp_path / "r"), "-q"),
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        # While the run goes on, the intruder tries to reach the unit (describe, get,
        # save-state and terminate all start with joining the network): refused at connect.
        intruder = subprocess.run(in_ns(intruder_ns, mimic_bin, "run", str(evil / "intruder.toml"), "--out", str(evil / "out"), "-q"),
                                  capture_output=True, text=True, timeout=60)
        assert intruder.returncode != 0
        assert "cannot reach the master at tls/10.77.0.1:7447" in intruder.stderr, intruder.stderr
        assert master.wait(timeout=90) == 0, master.stderr.read()
        assert server.wait(timeout=10) == 0, server.stderr.read()
    finally:
        server.kill()
    assert subprocess.run([mimic_bin, "run", str(local), "--out", str(tmp_path / "l"), "-q"]).returncode == 0
    assert (tmp_path / "r" / "msd.csv").read_bytes() == (tmp_path / "l" / "msd.csv").read_bytes()


def test_a_wrong_password_fails_at_connect_with_exit_4(hosts, mimic_bin, tmp_path):
    master_ns, unit_ns, _ = hosts
    make_certs(tmp_path / "certs", "master", "unit")
    (tmp_path / "password").write_text("lab-secret\n")
    (tmp_path / "wrong").write_text("guess\n")
    _, master_text = split_system(tmp_path, tls_zenoh("master", "password"))
    _, unit_text = split_system(tmp_path, tls_zenoh("unit", "wrong"))
    (tmp_path / "master.toml").write_text(master_text)
    (tmp_path / "unit.toml").write_text(unit_text)
    master = subprocess.Popen(in_ns(master_ns, mimic_bin, "run", str(tmp_path / "master.toml"), "--out", str(tmp_path / "r"), "-q"),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        server = subprocess.run(in_ns(unit_ns, mimic_bin, "serve", str(tmp_path / "unit.toml"), "--unit", "mass"),
                                capture_output=True, text=True, timeout=60)
        assert server.returncode == 4, server.stderr
        assert "cannot reach the master at tls/10.77.0.1:7447" in server.stderr and "password" in server.stderr, server.stderr
    finally:
        master.kill()
        master.wait()
