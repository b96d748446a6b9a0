"""The CLI build (`cargo build -p mimic-cli -p mimic-fmu`, scripts/setup.sh) and maturin's
build of the Python module (engine/py) must resolve the same features for every crate they
share: then cargo compiles nalgebra, zenoh and the engine once for both, and a fresh
`make run` takes about half as long. A crate whose features differ would be compiled twice
(engine/cli/Cargo.toml lists the dependencies that align them)."""

import re
import shutil
import subprocess

import pytest

from conftest import REPO


def features(*packages):
    args = ["cargo", "tree", "--offline", "-e", "normal,build", "-f", "{p} [{f}]", "--prefix", "none"]
    for p in packages:
        args += ["-p", p]
    out = subprocess.run(args, cwd=REPO, capture_output=True, text=True, check=True).stdout
    found = {}
    for line in out.splitlines():
        m = re.match(r"(\S+) v(\S+)(?: \(.*?\))?(?: \(proc-macro\))? \[(.*?)\]", line.strip())
        if m:
            found[(m.group(1), m.group(2))] = m.group(3)
    return found


@pytest.mark.skipif(shutil.which("cargo") is None, reason="needs cargo")
def test_cli_and_python_module_builds_share_their_artifacts():
    cli = features("mimic-cli", "mimic-fmu")
    py = features("mimic-py")
    shared = sorted(set(cli) & set(py))
    assert len(shared) > 300, "the two builds share the engine and its dependencies"
    differ = [f"{name} {ver}: cli [{cli[(name, ver)]}] vs py [{py[(name, ver)]}]" for name, ver in shared if cli[(name, ver)] != py[(name, ver)]]
    assert not differ, "features differ, so these crates (and all above them) compile twice:\n" + "\n".join(differ)


@pytest.mark.skipif(shutil.which("cargo") is None, reason="needs cargo")
def test_default_members_are_every_crate_but_the_python_module():
    import json

    meta = json.loads(subprocess.run(["cargo", "metadata", "--offline", "--no-deps", "--format-version", "1"], cwd=REPO, capture_output=True, text=True, check=True).stdout)
    name = {p["id"]: p["name"] for p in meta["packages"]}
    members = {name[m] for m in meta["workspace_members"]}
    defaults = {name[m] for m in meta["workspace_default_members"]}
    assert members - defaults == {"mimic-py"}, "Cargo.toml default-members must list every crate except engine/py"
