"""`mimic validate` accepts every shipped scenario, with the file's own Zenoh settings (its
Python units connect to the endpoint the file names), quickly. The distributed flagship
needs its robot served first, as docs/distributed.md says to run it."""

import subprocess
import sys
import time

import pytest

from conftest import REPO

SCENARIOS = sorted((REPO / "scenarios").glob("*.toml"))
NEEDS_A_SERVER = {"bin_the_litter_distributed.toml": "robot"}


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_shipped_scenario_validates(path, mimic_bin):
    server = None
    if path.name in NEEDS_A_SERVER:
        server = subprocess.Popen(
            [sys.executable, "-m", "mimic_adapters", "serve", str(path), "--unit", NEEDS_A_SERVER[path.name]],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        )
    try:
        start = time.monotonic()
        r = subprocess.run([mimic_bin, "validate", str(path)], capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stderr
        assert f"{path}: ok: system" in r.stdout, r.stdout
        assert time.monotonic() - start < 60, "validate waited for something that never came"
    finally:
        if server is not None:
            server.kill()
            server.wait()
