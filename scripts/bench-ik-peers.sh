#!/usr/bin/env bash
# Humanoid IK: mimic-control vs mink (benches/peers/ik_vs_mink.py). Own venv (.venv-peers,
# Python 3.11), never .venv; mink and its QP solver from benches/peers/requirements-peers.txt.
# `scripts/bench-ik-peers.sh --collision`: hands crossing, both with collision avoidance.
set -euo pipefail
cd "$(dirname "$0")/.."
PY311=${PY311:-$(command -v python3.11)}
[ -x .venv-peers/bin/python ] || "$PY311" -m venv .venv-peers
.venv-peers/bin/pip install --quiet -r benches/peers/requirements-peers.txt
.venv-peers/bin/python benches/peers/ik_vs_mink.py "$@"
