#!/usr/bin/env bash
# The Sec. 4.7 pool study (thesis Figs. 4.6, 4.7, 4.8): robot (Table 4.5) against the modelled
# human, 9 settings x 2 x GAMES games on the thesis physics, with a progress bar; the depth
# decisions of Fig. 4.6 on STATES random tables; the decision-change share between the arms
# (pool_decision_change); then the plots and the generated result section of docs/pool.md.
# Usage: scripts/pool-study.sh [GAMES_PER_START (default 1200)] [extra pool_study args]
# Environment: POOL_STUDY_OUT (default out/pool_study), POOL_DEPTH_STATES (default 200),
# POOL_STUDY_DOC (default docs/pool.md; empty: leave the doc alone), POOL_STUDY_SENSITIVITY (pool_study
# output dirs, comma-separated, of nohuman settings run with --rational-sigma-theta 0.07, tabled beside),
# POOL_CHANGE_STATES, POOL_CHANGE_GAMES (pool_decision_change sizes), CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
GAMES="${1:-1200}"
shift || true
OUT="${POOL_STUDY_OUT:-out/pool_study}"
STATES="${POOL_DEPTH_STATES:-200}"
DOC="${POOL_STUDY_DOC-docs/pool.md}"
TARGET="${CARGO_TARGET_DIR:-target}"
CARGO_TARGET_DIR="$TARGET" cargo build --release -q -p mimic-pool-study --bin pool_study --bin pool_depth_decisions --bin pool_decision_change
"$TARGET/release/pool_study" --games "$GAMES" --out "$OUT" "$@"
"$TARGET/release/pool_depth_decisions" --states "$STATES" --out "$OUT"
# The decision-change share between the two arms on Fig. 4.6 states and study states.
"$TARGET/release/pool_decision_change" --fig46-states "${POOL_CHANGE_STATES:-100}" --study-games "${POOL_CHANGE_GAMES:-16}" --every 3 --depths 1 --out "$OUT"
if [ -x .venv/bin/python ]; then
  .venv/bin/python scripts/plots/pool_study.py --study "$OUT" --out docs/img/pool ${DOC:+--doc "$DOC"} \
    ${POOL_STUDY_SENSITIVITY:+--sensitivity "$POOL_STUDY_SENSITIVITY"}
fi
