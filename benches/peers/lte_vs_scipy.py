"""mimic.lte (through the Python bindings) against the strongest scipy routes on the batch LTE problem.

Problem (engine/lte/bench/scipy_peer.py, the Rust batch benchmark's): 3D helix, uniform graph
Laplacian, four positional constraints, thesis (2.4) with Omega = 1e6 (weighted) and
Omega -> infinity (exact limit). scipy gets every matrix prebuilt (`scipy_peer.Problem`,
untimed); each scipy route pays only for the right-hand side, the factorization and the solve.
mimic is timed end to end: numpy in, build + solve, numpy out (into a preallocated array,
`out=`).

Sides, interleaved round by round in one run (issue #21):
  scipy solveh_banded   exact limit, banded Cholesky of the eliminated normal equations (fastest)
  scipy splu normal     exact limit, SuperLU of the same normal equations
  scipy splu aug exact  exact limit, SuperLU of the augmented system [[I, Lf], [Lf^T, 0]] (sound)
  scipy splu aug w      weighted, SuperLU of [[I, A], [A^T, 0]], A = [L; Omega P] (sound)
  mimic weighted        mimic.lte.deform(omega=1e6)   (closed form: the correction is a discrete spline)
  mimic exact           mimic.lte.deform(omega=None)  (closed form, pins met exactly)

Accuracy: max |x - x_ref| of every side against an independent reference of the same form
(weighted or exact limit): mixed-precision iterative refinement of the augmented system
(residuals and delta = L p in 80-bit long double, corrections from SuperLU in float64;
`scipy_peer.Problem.reference`), cross-checked at n <= 2000 against LAPACK's QR with column
pivoting (gelsy) on the dense Lf and on the dense A with its rows sorted by decreasing norm.

Rows go through benches/harness.py (`--json PATH`; `--quick`: n = 200 and 1000, three rounds,
asserts only that every side ran and the accuracy checks held). The text table gives best and
median per side.

Usage: python benches/peers/lte_vs_scipy.py [--quick] [--json PATH] [n ...]   (default 1000 10000 100000)
"""

import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benches"))
sys.path.insert(0, str(ROOT / "engine" / "lte" / "bench"))
import harness  # noqa: E402
import scipy  # noqa: E402
import scipy_peer as sp_peer  # noqa: E402

import mimic  # noqa: E402
from mimic import lte  # noqa: E402

DENSE_MAX = 2000
TOL_MIMIC = 1e-8  # mimic's weighted and exact solves
TOL_PEER_ACCURATE = 1e-5  # scipy's sound (augmented) routes; cond(Lf) ~ n^2 = 1e10 at n = 1e5


def references(pr):
    """(x_ref exact, x_ref weighted, what they are, cross-check note)."""
    ref_e, ce = pr.reference(False)
    ref_w, cw = pr.reference(True)
    what = "extended-precision iterative refinement of the augmented system (long double residuals)"
    note = f"reference's last corrections {ce:.0e} / {cw:.0e}"
    if pr.n <= DENSE_MAX:
        note += (f"; vs dense LAPACK gelsy: exact {err(pr.dense_exact(), ref_e):.1e}, "
                 f"weighted (rows sorted) {err(pr.dense_weighted(), ref_w):.1e}")
    return ref_e, ref_w, what, note


def err(x, ref):
    return float(np.abs(x - ref).max())


def main():
    args = harness.parse_args(__doc__, extra=lambda p: p.add_argument("sizes", nargs="*", type=int))
    sizes = args.sizes or ([200, 1000] if args.quick else [1000, 10000, 100000])
    ver = scipy.__version__
    print(f"numpy {np.__version__}, scipy {ver}, mimic {mimic.__version__}, load {harness.load()}", file=sys.stderr)
    hdr = f"{'n':>7} {'side':>22} {'best ms':>10} {'median ms':>10} {'p10-p90 ms':>19} {'max err':>9}"
    lines = []
    with harness.Run(args) as run:
        for n in sizes:
            pr = sp_peer.Problem(sp_peer.helix(n))
            p = pr.p
            cons = {i: t for i, t in sp_peer.pins(n)}
            ref_e, ref_w, ref_name, ref_note = references(pr)
            out = {}

            # mimic writes into a preallocated array (numpy's out=), as a caller repeating the
            # batch would; a fresh 2.4 MB result per call costs its page faults on top
            # (0.95 vs 1.15 ms after a 48 MB allocation, docs/benchmarks.md).
            out_w, out_e = np.empty_like(p), np.empty_like(p)

            def keep(key, f):
                def g():
                    out[key] = f()
                return harness.timed(g)

            sides = {
                "solveh_banded": keep("solveh_banded", pr.solveh_banded),
                "splu_normal": keep("splu_normal", pr.splu_normal),
                "splu_aug_exact": keep("splu_aug_exact", pr.splu_aug_exact),
                "splu_aug_w": keep("splu_aug_w", pr.splu_aug_w),
                "mimic_weighted": keep("mimic_weighted", lambda: lte.deform(p, cons, omega=1e6, out=out_w)),
                "mimic_exact": keep("mimic_exact", lambda: lte.deform(p, cons, omega=None, out=out_e)),
            }
            reps = 3 if args.quick else (15 if n <= 10000 else 9)
            t = harness.interleave(sides, reps=reps, warmup=1)
            e = {k: err(out[k], ref_w if k in ("splu_aug_w", "mimic_weighted") else ref_e) for k in sides}
            for k in sides:
                s = harness.stats(t[k], 1e3)
                lines.append(f"{n:>7} {k:>22} {min(t[k]) * 1e3:10.3f} {s['median']:10.3f} "
                             f"{s['p10']:8.3f}-{s['p90']:<8.3f}  {e[k]:9.2e}")
            # Cross-check of the two references at large n: the weighted and the exact augmented
            # routes are independent solves whose answers differ by O(1/Omega^2).
            cross = err(out["splu_aug_w"], out["splu_aug_exact"])

            def add(name, what, mside, pside, pname, checked, note):
                me, pe = e[mside], e[pside]
                passed = me <= TOL_MIMIC and np.isfinite(pe) and (pe <= TOL_PEER_ACCURATE or not checked)
                run.add(harness.row(
                    f"lte_{name}_n{n}", f"{what}, n = {n}, 3D helix, 4 pins",
                    unit="ms", mimic=t[mside], mimic_scale=1e3, mimic_best=min(t[mside]) * 1e3,
                    peer=harness.peer("scipy", ver, t[pside], scale=1e3, route=pname, best=min(t[pside]) * 1e3),
                    accuracy=harness.accuracy("max |x - x_ref|", passed=bool(passed), mimic_error=me, peer_error=pe,
                                              tolerance=TOL_MIMIC, reference=ref_name),
                    notes=note + (f"; peer tolerance {TOL_PEER_ACCURATE:g}" if checked else "") + f"; scipy's matrices prebuilt (untimed), mimic end to end; "
                                 f"|x_aug_w - x_aug_exact| = {cross:.1e}; {ref_note}",
                ))

            add("exact_vs_solveh_banded", "LTE exact limit: mimic.lte.deform(omega=None) vs scipy.linalg.solveh_banded",
                "mimic_exact", "solveh_banded", "solveh_banded on the eliminated normal equations", False,
                "fastest scipy route; normal equations square cond(Lf) ~ n^2, peer error reported, not checked")
            add("exact_vs_splu_normal", "LTE exact limit: mimic vs scipy splu (normal equations)",
                "mimic_exact", "splu_normal", "splu on the eliminated normal equations", False,
                "normal equations, peer error reported, not checked")
            add("exact_vs_splu_augmented", "LTE exact limit: mimic vs scipy splu (augmented system)",
                "mimic_exact", "splu_aug_exact", "splu on [[I, Lf], [Lf^T, 0]]", True, "accurate scipy route")
            add("weighted_vs_splu_augmented", "LTE weighted (Omega = 1e6): mimic.lte.deform(omega=1e6) vs scipy splu (augmented)",
                "mimic_weighted", "splu_aug_w", "splu on [[I, A], [A^T, 0]]", True, "accurate scipy route for the weighted form")
            add("weighted_vs_solveh_banded", "LTE weighted (Omega = 1e6) vs the fastest scipy route (solveh_banded, exact limit)",
                "mimic_weighted", "solveh_banded", "solveh_banded on the eliminated normal equations", False,
                "the fastest scipy route to the (within 1e-9) same answer; peer error against the exact-limit reference")
        print(hdr, file=sys.stderr)
        print("\n".join(lines), file=sys.stderr)
        for r in run.rows:
            print(f"{r['name']:>40}: scipy {r['peer']['median']:9.3f} ms / mimic {r['mimic']['median']:8.3f} ms "
                  f"= {r['ratio']:6.1f}x (best {r['peer']['best'] / r['mimic_best']:6.1f}x)", file=sys.stderr)
        print(f"load at the end {harness.load()}", file=sys.stderr)


if __name__ == "__main__":
    main()
