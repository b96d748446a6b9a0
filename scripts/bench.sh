#!/usr/bin/env bash
# One run of every comparison (issue #21): sets up the peers' venvs (pinned requirements in
# benches/peers), builds mimic's binaries, runs the manifest of benches/run_all.py (each pair
# interleaved in its script), writes out/bench/bench.json and, for a full run, the tables in
# docs/benchmarks.md and README.md (between <!-- bench:begin --> / <!-- bench:end -->).
#   scripts/bench.sh            full run (make bench)
#   scripts/bench.sh --quick    small sizes, asserts only that each ran and its accuracy held (CI)
#   scripts/bench.sh --only ik_vs_mink,rrt_vs_ompl
# A peer venv that cannot be made (no network) gives a "peer unavailable" row, not a failure.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
say() { echo "bench: $*" >&2; }
PY311=${PY311:-$(command -v python3.11 || true)}
PY312=${PY312:-/root/.pyenv/versions/3.12.1/bin/python}
command -v "$PY312" >/dev/null 2>&1 || PY312=$(command -v python3.12 || true)
venv() { # venv DIR PYTHON REQUIREMENTS [post-install command...]
  local dir=$1 py=$2 req=$3; shift 3
  local stamp="$dir/.bench-stamp" want
  want=$(cat "$req" | sha256sum | cut -c1-16)
  if [ -x "$dir/bin/python" ] && [ "$(cat "$stamp" 2>/dev/null)" = "$want" ]; then return 0; fi
  say "setting up $dir ($req)"
  if { [ -x "$dir/bin/python" ] || "$py" -m venv "$dir"; } \
     && "$dir/bin/pip" install --quiet --no-compile -r "$req" && { [ $# -eq 0 ] || "$@"; }; then
    echo "$want" > "$stamp"
  else
    say "could not set up $dir: its peer will be reported unavailable"; rm -rf "$dir"
  fi
}
# The three peer venvs are independent: made side by side (a fresh clone's first bench spends
# most of its time here; --no-compile leaves byte-compilation to the first import, which
# touches a fraction of the files: 30 s instead of 48 s for .venv-peers, measured).
venv .venv-peers "$PY311" benches/peers/requirements-peers.txt &
p1=$!
venv .venv-mosaik "$PY312" benches/peers/requirements-mosaik.txt &
p2=$!
venv .venv-pool-peers "$PY311" benches/peers/requirements-pool-peers.txt \
  .venv-pool-peers/bin/pip install --quiet --no-compile --no-deps pooltool-billiards==0.6.0 &
p3=$!
wait $p1 $p2 $p3
# mimic's Python module in the peers' venv (LTE vs scipy): scripts/setup.sh built it into
# engine/py/python (abi3, editable), so a path file is all the venv needs, no second build.
if [ -x .venv-peers/bin/python ]; then
  site=$(.venv-peers/bin/python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')
  echo "$PWD/engine/py/python" > "$site/mimic.pth"
fi
say "building mimic and the bench examples"
# One cargo invocation, so the crates build in parallel (after `cargo test` they exist).
cargo build --release --quiet -p mimic-cli -p mimic-control -p mimic-plan -p mimic-transport -p mimic-pool \
  --bin mimic --example ik_hrp4 --example rrt_peer --example rtt --example shots
exec .venv/bin/python benches/run_all.py "$@"
