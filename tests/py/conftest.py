"""Shared fixtures: the `mimic` binary built by `make setup`."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def mimic_bin() -> str:
    """Path of the release `mimic` binary (built by scripts/setup.sh)."""
    built = REPO / "target" / "release" / "mimic"
    path = str(built) if built.exists() else shutil.which("mimic")
    if path is None:
        pytest.fail("the mimic binary is missing: run `make setup` first")
    return path


@pytest.fixture()
def run_mimic(mimic_bin):
    """Runs `mimic ARGS...` and returns the completed process (text mode)."""

    def run(*args, cwd=None, timeout=120):
        return subprocess.run(
            [mimic_bin, *map(str, args)],
            cwd=cwd or REPO,
            capture_output=True,
            text=True,
            timeout=timeout,
            env={**os.environ, "NO_COLOR": "1"},
        )

    return run
