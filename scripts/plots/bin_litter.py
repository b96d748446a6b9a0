#!/usr/bin/env python3
"""Figures of docs/scenarios/bin_the_litter.md: runs the adaptation and the imitation run of
scenarios/bin_the_litter.toml and copies their report figures to docs/img/bin_litter/.

    .venv/bin/python scripts/plots/bin_litter.py [--mimic target/release/mimic]
"""
from __future__ import annotations

import argparse
import json
import pathlib
import shutil
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--mimic", default=str(REPO / "target" / "release" / "mimic"))
    args = ap.parse_args()
    img = REPO / "docs" / "img" / "bin_litter"
    img.mkdir(parents=True, exist_ok=True)
    text = (REPO / "scenarios" / "bin_the_litter.toml").read_text()
    text = text.replace('"data/', f'"{REPO}/scenarios/data/').replace('"../py-sims/', f'"{REPO}/py-sims/')
    text = text.replace('[report]\nscript = "reports/bin_the_litter.py"\n', "")
    for mode in ("adaptation", "imitation"):
        out = REPO / "out" / f"bin_the_litter_{mode}"
        system = REPO / "out" / f"bin_the_litter_{mode}.toml"
        system.parent.mkdir(exist_ok=True)
        system.write_text(text.replace('mode = "adaptation"', f'mode = "{mode}"').replace('keyframe = "adaptation"', f'keyframe = "{mode}"'))
        subprocess.run([args.mimic, "run", str(system), "--out", str(out), "-q"], check=True)
        subprocess.run([sys.executable, str(REPO / "scenarios" / "reports" / "bin_the_litter.py"),
                        "--out", str(out), "--system", str(system)], check=True)
        for png in out.glob("*.png"):
            shutil.copy(png, img / f"{mode}_{png.name}")
        metrics = json.loads((out / "metrics.json").read_text())["metrics"]
        print(mode, {k: v["value"] for k, v in metrics.items()})


if __name__ == "__main__":
    main()
