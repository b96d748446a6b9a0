#!/usr/bin/env bash
# Sets up and runs the flagship scenario, bin_the_litter (thesis Sec. 2.10.2: the humanoid
# bins the litter following a two-hand demonstration, adapted around a book), on the embedded
# default (Zenoh peer on loopback, no router; the MuJoCo humanoid runs as a Python unit
# process). Shows a progress bar on a terminal and ends with where the report is and its
# headline metrics. Another scenario: scripts/run.sh scenarios/msd_split.toml (quick example);
# extra arguments go to `mimic run` (e.g. --set planner.mode='"imitation"').
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scenario=${1:-scenarios/bin_the_litter.toml}
shift || true
name=$(basename "$scenario" .toml)
out="out/$name"
target/release/mimic run "$scenario" --out "$out" "$@"
echo
echo "results: $out/"
ls -1 "$out"
if [ -f "$out/report.md" ]; then
  echo "report: $out/report.md"
fi
