#!/usr/bin/env bash
# mimic's ThesisPhysics (Rust) against pooltool (pooltool-billiards 0.6.0, default physics):
# the same >= 50 shots, final positions and time per shot (benches/peers/pool_vs_pooltool.py).
# Own venv (.venv-pool-peers): pooltool's numba needs numpy < 2.4 while .venv-peers pins 2.4.6.
# pooltool 0.6.0 pins a panda3d dev build PyPI lacks, hence --no-deps after its other deps.
set -euo pipefail
cd "$(dirname "$0")/.."
PY311=${PY311:-$(command -v python3.11)}
[ -x .venv-pool-peers/bin/python ] || "$PY311" -m venv .venv-pool-peers
.venv-pool-peers/bin/pip install --quiet -r benches/peers/requirements-pool-peers.txt
.venv-pool-peers/bin/pip install --quiet --no-deps pooltool-billiards==0.6.0
TARGET=${CARGO_TARGET_DIR:-target}
cargo build --release -p mimic-pool --example shots
# pooltool writes ~/.config/pooltool on import: keep it out of the real home.
export HOME=${POOL_PEERS_HOME:-$PWD/target/pooltool-home}
mkdir -p "$HOME"
.venv-pool-peers/bin/python benches/peers/pool_vs_pooltool.py --binary "$TARGET/release/examples/shots" "$@"
.venv/bin/python scripts/plots/pool_physics_peers.py
