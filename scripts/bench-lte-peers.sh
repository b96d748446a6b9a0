#!/usr/bin/env bash
# Peer comparisons of mimic-lte through its Python bindings: scipy.sparse (batch solve) and
# movement_primitives' DMP (goal adaptation). Own venv (.venv-peers, Python 3.11), never .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
PY311=${PY311:-$(command -v python3.11)}
[ -x .venv-peers/bin/python ] || "$PY311" -m venv .venv-peers
.venv-peers/bin/pip install --quiet -r benches/peers/requirements-peers.txt
VIRTUAL_ENV=$PWD/.venv-peers .venv-peers/bin/maturin develop --release --quiet -m engine/py/Cargo.toml
.venv-peers/bin/python benches/peers/lte_vs_scipy.py "$@"
.venv-peers/bin/python benches/peers/lte_vs_dmp.py
