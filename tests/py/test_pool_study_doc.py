"""The Sec. 4.7 study pipeline end to end at toy size: `pool_study` and
`pool_depth_decisions` write their JSON, and `scripts/plots/pool_study.py --doc` draws the
figures and rewrites (only) the generated section of a copy of docs/pool.md, twice in a row
with the same result. This is the path of the lead's full run (`scripts/pool-study.sh`)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
BEGIN, END = "<!-- pool-study:begin -->", "<!-- pool-study:end -->"


@pytest.fixture(scope="module")
def bins():
    """The two study binaries, built in the workspace target (a no-op when up to date)."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "mimic-pool-study", "--bin", "pool_study", "--bin", "pool_depth_decisions",
         "--bin", "pool_decision_change"],
        cwd=REPO, check=True, timeout=900,
    )
    return (target / "release" / "pool_study", target / "release" / "pool_depth_decisions",
            target / "release" / "pool_decision_change")


def test_study_writes_the_doc_section(bins, tmp_path):
    study, depth, change = bins
    out = tmp_path / "study"
    # Fig. 4.8's four settings, 2 games per starting player, on the thesis physics.
    run = subprocess.run([str(study), "--games", "2", "--settings", "fig48", "--out", str(out), "--no-progress"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "CPU" in run.stdout and "2 x 1200 games" in run.stdout, run.stdout
    run = subprocess.run([str(depth), "--states", "3", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    run = subprocess.run([str(change), "--fig46-states", "4", "--study-games", "1", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    dc = json.loads((out / "decision_change.json").read_text())
    assert {r["states"] for r in dc["rows"]} <= {"fig46", "study"} and dc["rows"]
    data = json.loads((out / "study.json").read_text())
    assert len(data["results"]) == 4
    for r in data["results"]:
        assert r["games"] == 4 and r["aborted"] == 0
        assert r["robot_wins"] + r["human_wins"] + r["unfinished"] == 4
        assert r["cpu_s"] is not None and r["cpu_s"] >= 0.0
    dd = json.loads((out / "depth_decisions.json").read_text())
    for sc in dd["scenarios"]:
        a = sc["scenario"]["agreement"]
        assert sum(a.values()) == 3

    doc = tmp_path / "pool.md"
    original = (REPO / "docs" / "pool.md").read_text()
    doc.write_text(original)
    img = tmp_path / "img"
    cmd = [sys.executable, str(REPO / "scripts" / "plots" / "pool_study.py"), "--study", str(out), "--out", str(img), "--doc", str(doc)]
    def plot():
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        assert run.returncode == 0, run.stderr
        return doc.read_text()

    first = plot()
    text = plot()
    assert text == first, "a second run must give the same document"
    head, rest = text.split(BEGIN, 1)
    section, tail = rest.split(END, 1)
    # Only the generated section changed.
    o_head, o_rest = original.split(BEGIN, 1)
    assert head == o_head and tail == o_rest.split(END, 1)[1]
    for name in ("fake-repositioning/human/d0", "fake-repositioning/human/d1", "without-repositioning/human/d0", "without-repositioning/human/d1"):
        assert f"| {name} | " in section
    assert "| fake-repositioning/human/d0 vs fake-repositioning/human/d1 |" in section
    assert "**Fig. 4.6**" in section and "no-constraints/no-human-model" in section
    assert "**Decision change between the arms**" in section and "exact McNemar" in section
    assert "**Table 4.2**" in section
    for png in ("study_fig47.png", "study_fig48.png", "reach_map.png", "fig46_depth_decisions.png"):
        assert (img / png).stat().st_size > 10_000, png
