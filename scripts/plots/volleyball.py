"""Figures of docs/scenarios/volleyball.md: re-runs the scenario's report on a finished run and
copies its PNGs to docs/img/volleyball/.

    target/release/mimic run scenarios/volleyball.toml --out out/volleyball
    .venv/bin/python scripts/plots/volleyball.py out/volleyball
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
FIGURES = ("ee_paths.png", "ee_speed.png", "acc_torque.png", "replan_times.png", "frames.png")


def main() -> None:
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    subprocess.run([sys.executable, str(REPO / "scenarios" / "reports" / "volleyball.py"), "--out", str(out),
                    "--system", str(REPO / "scenarios" / "volleyball.toml")], check=True)
    dest = REPO / "docs" / "img" / "volleyball"
    dest.mkdir(parents=True, exist_ok=True)
    for name in FIGURES:
        shutil.copy(out / name, dest / name)
        print(f"wrote {(dest / name).relative_to(REPO)}")


if __name__ == "__main__":
    main()
