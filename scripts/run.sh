#!/usr/bin/env bash
# Sets up and runs the flagship scenario, bin_the_litter (thesis Sec. 2.10.2: the humanoid
# bins the litter following a two-hand demonstration, adapted around a book), on the embedded
# default (Zenoh peer on loopback, no router; the MuJoCo humanoid runs as a Python unit
# process; the bin, the bag and the book are dynamic MuJoCo bodies grasped by welds). Shows a
# progress bar on a terminal and ends with where the report is and its headline metrics
# (grasp achieved, fell, COM margin with the load, the bin-book clearance and contacts, ...). Another scenario: scripts/run.sh scenarios/msd_split.toml (quick example);
# extra arguments go to `mimic run` (e.g. --set planner.mode='"imitation"').
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scenario=${1:-scenarios/bin_the_litter.toml}
shift || true
name=$(basename "$scenario" .toml)
out="out/$name"
# reports re-render MuJoCo runs headless (a contact sheet); without EGL they say so and go on
export MUJOCO_GL=${MUJOCO_GL:-egl}
target/release/mimic run "$scenario" --out "$out" "$@"
echo
echo "results: $out/"
ls -1 "$out"
if [ -f "$out/report.md" ]; then
  echo "report: $out/report.md"
fi
