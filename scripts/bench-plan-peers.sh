#!/usr/bin/env bash
# OMPL RRT* beside mimic's planners (benches/peers/rrt_vs_ompl.py). Installs the peer pins of
# benches/peers/requirements-peers.txt into .venv-peers (see scripts/bench-lte-peers.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
[ -x .venv-peers/bin/python ] || python3 -m venv .venv-peers
.venv-peers/bin/pip install -q -r benches/peers/requirements-peers.txt
TARGET="${CARGO_TARGET_DIR:-target}"
CARGO_TARGET_DIR="$TARGET" cargo build --release -q -p mimic-plan --example rrt_peer
.venv-peers/bin/python benches/peers/rrt_vs_ompl.py "$TARGET/release/examples/rrt_peer" "${1:-20}"
