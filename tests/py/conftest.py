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


@pytest.fixture(scope="session", autouse=True)
def fmu_cache(tmp_path_factory):
    """FMUs unzip into a cache of this test session (not ~/.cache/mimic/fmu), so exported
    FMUs, which carry the whole unit library, do not pile up across runs."""
    cache = tmp_path_factory.mktemp("fmu-cache")
    old = os.environ.get("MIMIC_FMU_CACHE")
    os.environ["MIMIC_FMU_CACHE"] = str(cache)
    yield cache
    if old is None:
        os.environ.pop("MIMIC_FMU_CACHE", None)
    else:
        os.environ["MIMIC_FMU_CACHE"] = old
    shutil.rmtree(cache, ignore_errors=True)
