"""bin_the_litter distributed: the humanoid simulator in its own process
(`python -m mimic_adapters serve FILE --unit robot`), the master connecting over Zenoh with the
same system file plus `remote = true` and an endpoint."""

import csv
import subprocess
import sys

from conftest import REPO

PORT = 17631


def normalized(text):
    """The system without comments, the name, the remote lines and the [zenoh] table."""
    text = text.split("\n[zenoh]")[0]
    keep = []
    for line in text.splitlines():
        s = line.strip()
        if not s or s.startswith("#") or s.startswith(("remote =", "timeout_ms =", "wait_ms =", "name = \"bin_the_litter")):
            continue
        keep.append(s)
    return keep


def test_distributed_file_is_the_flagship_plus_endpoints():
    flagship = (REPO / "scenarios" / "bin_the_litter.toml").read_text()
    distributed = (REPO / "scenarios" / "bin_the_litter_distributed.toml").read_text()
    assert normalized(flagship) == normalized(distributed)
    assert "remote = true" in distributed and "[zenoh]" in distributed


def test_master_drives_the_served_humanoid(mimic_bin, tmp_path):
    text = (REPO / "scenarios" / "bin_the_litter_distributed.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/').replace('"../py-sims/', f'"{REPO}/py-sims/')
    text = text.replace('[report]\nscript = "reports/bin_the_litter.py"\n', "").replace("17630", str(PORT))
    path = tmp_path / "distributed.toml"
    path.write_text(text)
    python = REPO / ".venv" / "bin" / "python"
    server = subprocess.Popen([str(python if python.exists() else sys.executable), "-m", "mimic_adapters", "serve", str(path), "--unit", "robot"],
                              cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        run = subprocess.run([mimic_bin, "run", str(path), "--out", str(tmp_path / "o"), "-q", "--no-report",
                              "--set", "planner.time_scale=1.0", "--set", "system.stop=3.0"],
                             capture_output=True, text=True, timeout=240, cwd=REPO)
        assert run.returncode == 0, run.stderr
        assert server.wait(timeout=30) == 0, server.stderr.read()
    finally:
        server.kill()
    rows = list(csv.DictReader(open(tmp_path / "o" / "bin_litter.csv")))
    assert len(rows) >= 300
    pelvis = [float(r["robot.pelvis.pos[2] [m]"]) for r in rows]
    reach = [float(r["robot.l_hand.pos[0] [m]"]) for r in rows]
    # standing throughout, and the left hand moved forward towards the bin's handle
    assert min(pelvis) > 0.65, min(pelvis)
    assert max(reach) - reach[0] > 0.08, (reach[0], max(reach))
