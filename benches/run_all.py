"""The manifest of comparisons and the runner of scripts/bench.sh (issue #21): runs each
comparison script with `--json out/bench/parts/NAME.json` (and `--quick`), prints progress,
collects every row into out/bench/bench.json, and (full runs) writes the markdown table
between `<!-- bench:begin -->` / `<!-- bench:end -->` in docs/benchmarks.md and README.md.

    .venv/bin/python benches/run_all.py [--quick] [--only NAME,...] [--no-docs]

Exit status 1 when a comparison's mimic side failed or an accuracy check failed; a peer that
is unavailable (its venv could not be made) does not fail the run.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import harness  # noqa: E402

REPO = harness.REPO
VENV = ".venv/bin/python"
PEERS = ".venv-peers/bin/python"
MOSAIK = ".venv-mosaik/bin/python"
POOL = ".venv-pool-peers/bin/python"

# name -> (interpreter, script, extra args, extra env)
MANIFEST: dict[str, tuple[str, str, list[str], dict[str, str]]] = {
    "master_overhead": (VENV, "benches/cosim/master_overhead.py", [], {}),
    "python_units": (VENV, "benches/python/python_unit_overhead.py", [], {}),
    "mosaik_vs_mimic": (MOSAIK, "benches/peers/mosaik_vs_mimic.py", [], {}),
    "remote_step": (VENV, "benches/transport/zenoh_remote_step.py", [], {}),
    "ik_vs_mink": (PEERS, "benches/peers/ik_vs_mink.py", [], {}),
    "rrt_vs_ompl": (PEERS, "benches/peers/rrt_vs_ompl.py", [], {}),
    "lte_vs_scipy": (PEERS, "benches/peers/lte_vs_scipy.py", [], {}),
    "pool_vs_pooltool": (POOL, "benches/peers/pool_vs_pooltool.py", ["--binary", "target/release/examples/shots"], {"HOME": str(REPO / "target/pooltool-home")}),
}


def interpreter(py: str) -> str:
    """The venv's Python, or .venv's when that venv could not be made (the script then
    reports its peer unavailable)."""
    return str(REPO / py) if (REPO / py).exists() else str(REPO / VENV)


def run_one(name: str, quick: bool, parts: Path, timeout: float) -> list[dict]:
    py, script, extra, env = MANIFEST[name]
    out = parts / f"{name}.json"
    out.unlink(missing_ok=True)
    cmd = [interpreter(py), script, "--json", str(out), *(["--quick"] if quick else []), *extra]
    e = dict(os.environ, PATH=f"{REPO / 'target/release'}:{os.environ.get('PATH', '')}", **env)
    if "HOME" in env:
        Path(env["HOME"]).mkdir(parents=True, exist_ok=True)
    if py != VENV and not (REPO / py).exists():
        r = harness.row(name, script, unit="", mimic=None, peer=harness.peer_unavailable(name, f"{py} could not be made (no network for the peer?)"),
                        notes="not run: the peer's venv is missing")
        r.update(mimic_error=None, load_before=harness.load(), load_after=harness.load(), commit=harness.commit(), date=harness.now(), quick=quick, script=script)
        print(f"bench: {name}: peer unavailable ({py} missing), not run", file=sys.stderr, flush=True)
        return [r]
    t0 = time.time()
    try:
        p = subprocess.run(cmd, cwd=REPO, env=e, capture_output=True, text=True, timeout=timeout)
        rc, tail = p.returncode, (p.stderr or p.stdout)[-1500:]
    except subprocess.TimeoutExpired:
        rc, tail = 124, f"timed out after {timeout:.0f} s"
    took = time.time() - t0
    rows = json.loads(out.read_text())["rows"] if out.exists() else []
    if not rows:
        rows = [harness.failed_row(name, script, f"exit {rc}, no rows: {tail.strip().splitlines()[-1] if tail.strip() else ''}")]
        rows[0].update(load_before=None, load_after=harness.load(), commit=harness.commit(), date=harness.now(), quick=quick, script=script)
    fails = [f for r in rows for f in harness.row_failures(r)]
    status = "ok" if not fails and rc == 0 else f"FAIL (exit {rc})"
    print(f"bench: {name}: {status}, {len(rows)} rows, {took:.0f} s", file=sys.stderr, flush=True)
    if status != "ok":
        print("  " + tail.replace("\n", "\n  "), file=sys.stderr)
    for r in rows:
        r["comparison"] = name
        r["seconds"] = round(took, 1)
    return rows


def cell(st: dict | None) -> str:
    if not st or st.get("median") is None:
        return "-"
    return f"{harness.fmt(st['median'])} ({harness.fmt(st['p10'])}-{harness.fmt(st['p90'])})"


def acc_cell(a: dict | None) -> str:
    if not a:
        return "-"
    errs = []
    if a.get("mimic_error") is not None:
        errs.append(f"mimic {harness.fmt(a['mimic_error'])}")
    if a.get("peer_error") is not None:
        errs.append(f"peer {harness.fmt(a['peer_error'])}")
    return f"{'ok' if a['passed'] else 'FAILED'}: {a['metric']}" + (f" ({', '.join(errs)})" if errs else "")


# The README's short table: one headline row per comparison (the full table, every row, is in
# docs/benchmarks.md); a row missing from a run is skipped.
README_ROWS = [
    "master_overhead_jacobi_8", "python_unit_pyo3", "python_unit_child_vs_rust_child", "mosaik_python_units", "remote_step_vs_zenoh",
    "remote_step_vs_tcp", "remote_step_vs_tcp_lowlatency", "zenoh_floor_vs_tcp_lowlatency", "jacobi_4_remote_vs_1", "ik_vs_mink", "ik_vs_mink_collision", "rrt_vs_ompl_10k",
    "lte_exact_vs_solveh_banded_n100000", "lte_exact_vs_splu_augmented_n100000",
    "lte_weighted_vs_solveh_banded_n100000", "lte_weighted_vs_splu_augmented_n100000",
    "pool_event_fastest", "pool_event_fastest_pooltool_physics", "pool_event_matched",
]


def table(doc: dict, readme: bool = False) -> str:
    m = doc["meta"]
    lines = [f"One run of `scripts/bench.sh{' --quick' if m['quick'] else ''}`, {m['date']}, commit {m['commit']}, "
             f"load average (1/5/15 min) {m['load_before']} before, {m['load_after']} after "
             f"({m['cores']} cores). Median (p10-p90); ratio = peer median / mimic median (> 1: mimic faster). "
             + ("Headline rows; every row with its script: " if readme else "Rows and their scripts: ")
             + "docs/benchmarks.md, \"One run of every comparison\"; JSON: out/bench/bench.json.", ""]
    if readme:
        lines += ["| what | mimic | peer | ratio | accuracy |", "|---|---:|---|---:|---|"]
    else:
        lines += ["| row | what | unit | mimic | peer | peer | ratio | accuracy | load before / after |",
                  "|---|---|---|---:|---|---:|---:|---|---|"]
    rows = [r for r in doc["rows"] if not readme or r["name"] in README_ROWS]
    for r in rows:
        p = r.get("peer")
        pname = "-" if not p else (p["reason"] if not p.get("available", True) else f"{p['name']} {p.get('version') or ''}".strip())
        ratio = f"{r['ratio']:.3g}x" if r.get("ratio") else "-"
        mim = "FAILED: " + str(r["mimic_error"]) if r.get("mimic_error") else f"{cell(r.get('mimic'))} {r.get('unit', '')}"
        if readme:
            pc = "-" if not p else (pname if not p.get("available", True) else f"{pname}: {cell(p)} {r.get('unit', '')}")
            lines.append(f"| {r['compares']} | {mim} | {pc} | {ratio} | {acc_cell(r.get('accuracy'))} |")
        else:
            lb, la = r.get("load_before"), r.get("load_after")
            lines.append(f"| `{r['name']}` | {r['compares']} | {r.get('unit', '')} | {mim.replace(' ' + r.get('unit', ''), '')} | {pname} | "
                         f"{cell(p) if p and p.get('available', True) else '-'} | {ratio} | {acc_cell(r.get('accuracy'))} | "
                         f"{lb[0] if lb else '-'} / {la[0] if la else '-'} |")
    return "\n".join(lines)


def splice(path: Path, text: str) -> None:
    s = path.read_text()
    b, e = "<!-- bench:begin -->", "<!-- bench:end -->"
    if b not in s or e not in s:
        print(f"bench: no {b} / {e} markers in {path}: not written", file=sys.stderr)
        return
    head, rest = s.split(b, 1)
    _, tail = rest.split(e, 1)
    path.write_text(f"{head}{b}\n{text}\n{e}{tail}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", default="")
    ap.add_argument("--no-docs", action="store_true")
    ap.add_argument("--out", default=str(REPO / "out/bench/bench.json"))
    a = ap.parse_args()
    names = [n for n in a.only.split(",") if n] or list(MANIFEST)
    parts = Path(a.out).parent / "parts"
    parts.mkdir(parents=True, exist_ok=True)
    meta = {"quick": a.quick, "commit": harness.commit(), "date": harness.now(), "load_before": harness.load(), "cores": os.cpu_count()}
    rows = []
    for i, n in enumerate(names, 1):
        print(f"bench: [{i}/{len(names)}] {n} ...", file=sys.stderr, flush=True)
        rows += run_one(n, a.quick, parts, timeout=300 if a.quick else 1200)
    meta["load_after"] = harness.load()
    doc = {"meta": meta, "rows": rows}
    Path(a.out).write_text(json.dumps(doc, indent=2) + "\n")
    print(table(doc), flush=True)
    print(f"bench: wrote {a.out}", file=sys.stderr)
    if not a.quick and not a.no_docs and not a.only:
        splice(REPO / "docs/benchmarks.md", table(doc))
        splice(REPO / "README.md", table(doc, readme=True))
        print("bench: wrote the tables into docs/benchmarks.md and README.md", file=sys.stderr)
    fails = [f for r in rows for f in harness.row_failures(r)]
    for f in fails:
        print(f"bench: FAIL {f}", file=sys.stderr)
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
