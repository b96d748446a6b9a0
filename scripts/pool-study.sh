#!/usr/bin/env bash
# The Sec. 4.7 pool study (thesis Figs. 4.7, 4.8): robot (Table 4.5) against the modelled
# human, 9 settings x 2 x GAMES games on the thesis physics, with a progress bar; then the
# plots. Usage: scripts/pool-study.sh [GAMES_PER_START (default 1200)] [extra pool_study args]
set -euo pipefail
cd "$(dirname "$0")/.."
GAMES="${1:-1200}"
shift || true
OUT="${POOL_STUDY_OUT:-out/pool_study}"
CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-target}" cargo build --release -q -p mimic-strategy --bin pool_study
"${CARGO_TARGET_DIR:-target}/release/pool_study" --games "$GAMES" --out "$OUT" "$@"
if [ -x .venv/bin/python ]; then
  .venv/bin/python scripts/plots/pool_study.py --study "$OUT" --out docs/img/pool
fi
