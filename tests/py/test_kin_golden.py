"""mimic-kin against MuJoCo, freshly: 1000 random configurations of every model.

Regenerates the golden files with `gen_kin_golden.py --count 1000` into a temporary folder and
runs the Rust comparison (`engine/kin/tests/golden.rs`) on them through
`MIMIC_KIN_GOLDEN_DIR`. The committed golden files hold fewer humanoid rows (size limit); this
test covers the full 1000 for each model. Skipped when cargo is not on PATH.
"""
from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo not on PATH")
def test_mimic_kin_matches_mujoco_on_1000_configs(tmp_path: pathlib.Path):
    subprocess.run(
        [sys.executable, str(REPO / "tests" / "py" / "gen_kin_golden.py"), "--out", str(tmp_path),
         "--count", "1000", "--seed", "4242"],
        check=True, cwd=REPO,
    )
    env = dict(os.environ, MIMIC_KIN_GOLDEN_DIR=str(tmp_path))
    # the workspace's own target: `cargo test --workspace` built this test binary already
    env.setdefault("CARGO_TARGET_DIR", str(REPO / "target"))
    out = subprocess.run(
        ["cargo", "test", "--release", "-p", "mimic-kin", "--test", "golden", "--", "--nocapture"],
        cwd=REPO, env=env, capture_output=True, text=True,
    )
    assert out.returncode == 0, out.stdout[-4000:] + out.stderr[-4000:]
    for name in ("planar3", "iiwa7", "hrp4", "scene_airhockey", "mjcf_forms"):
        assert f"{name}: 1000 configs" in out.stderr, out.stderr[-4000:]
