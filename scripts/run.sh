#!/usr/bin/env bash
# Sets up and runs the flagship scenario on the embedded default, then prints where the
# results are and their headline figures.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scenario=${1:-scenarios/msd_split.toml}
name=$(basename "$scenario" .toml)
out="out/$name"
target/release/mimic run "$scenario" --out "$out"
echo
echo "results: $out/"
ls -1 "$out"
