#!/usr/bin/env bash
# Peer comparison: the same two-unit system under mosaik 3 and mimic, one script run.
# mosaik 3.7 needs Python >= 3.12, so it gets its own venv.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet -p mimic-cli
PY312=${PY312:-$(command -v python3.12 || echo /root/.pyenv/versions/3.12.1/bin/python)}
[ -x .venv-mosaik/bin/python ] || "$PY312" -m venv .venv-mosaik
.venv-mosaik/bin/python -c 'import mosaik' 2>/dev/null || .venv-mosaik/bin/pip install --quiet mosaik==3.7.1 mosaik-api-v3==3.0.16
.venv-mosaik/bin/python benches/peers/mosaik_vs_mimic.py
