#!/usr/bin/env bash
# Peer comparisons of mimic-lte through its Python bindings: scipy (batch solve: banded
# Cholesky and SuperLU on the eliminated normal equations, SuperLU on the augmented systems of
# the weighted form and of the exact limit, errors against an extended-precision reference)
# and movement_primitives' DMP (goal adaptation). Arguments go to lte_vs_scipy.py: --quick (CI:
# small n, no time asserted), --json PATH (rows of benches/harness.py), sizes.
# Own venv (.venv-peers, Python 3.11), never .venv.
set -euo pipefail
cd "$(dirname "$0")/.."
PY311=${PY311:-$(command -v python3.11)}
[ -x .venv-peers/bin/python ] || "$PY311" -m venv .venv-peers
.venv-peers/bin/pip install --quiet --no-compile -r benches/peers/requirements-peers.txt
# mimic's module as scripts/setup.sh builds it (engine/py/python, abi3): a path file, no rebuild.
scripts/setup.sh
site=$(.venv-peers/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
echo "$PWD/engine/py/python" > "$site/mimic.pth"
.venv-peers/bin/python benches/peers/lte_vs_scipy.py "$@"
case " $* " in
  *" --quick "*) ;;
  *) .venv-peers/bin/python benches/peers/lte_vs_dmp.py ;;
esac
