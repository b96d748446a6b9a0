"""docs/python.md is a tutorial that works: its code blocks, in order, are one script that
runs from the repository root (its own asserts check the numbers)."""

import re
import subprocess
import sys

from conftest import REPO


def test_the_tutorial_runs_end_to_end(tmp_path):
    text = (REPO / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 8, "the tutorial lost its code"
    script = tmp_path / "tutorial.py"
    script.write_text("\n".join(blocks))
    r = subprocess.run([sys.executable, str(script)], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    out = r.stdout
    assert "unknown parameter 'mm'" in out
    assert "it is connected from 'coupled.F'" in out and "it is a fixed parameter" in out
    assert "settled within 1 cm at t = " in out
    assert "least overshoot:" in out and "RunError" in out


def test_the_readme_master_script_runs(tmp_path):
    text = (REPO / "README.md").read_text()
    start = text.index("master scripts build, step, steer and sweep")
    block = re.search(r"```python\n(.*?)```", text[start:], flags=re.S).group(1)
    script = tmp_path / "readme.py"
    script.write_text(block + "\n    assert sim.get('plant.tau') == 0.05 and len(table) == 3 and not table.errors\n")
    r = subprocess.run([sys.executable, str(script)], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
