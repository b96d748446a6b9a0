//! The one-shot weighted solve of (2.4), `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]`,
//! for callers that solve once and keep nothing (a batch deformation).
//!
//! Same numerics as [`super::WeightedSolver`] on its banded path: George-Heath row order and
//! Gentleman's square-root-free Givens rotations (see `banded_qr`), so `Omega` is never
//! squared. Differences, all about memory traffic: the operator rows are generated from their
//! stencils as they are consumed (no row matrix is stored), the right-hand side is rotated
//! together with its row (no rotation record to replay), and the transformed right-hand side
//! lives in the output buffer, where the unit band back substitution runs in place. Memory:
//! the band `R` (`n (bw + 1)` values) and the output.

use crate::error::{LteError, Result};
use crate::operator::TermRows;
use crate::problem::LteProblem;

/// See `banded_qr`: rescaling threshold of the carried row scale and the rank tolerance.
const TINY: f64 = 1e-150;
const RANK_TOL: f64 = 1e-26;

/// Solves (2.4) with weight `omega` into `out` (`(n, m)` row-major). Returns `Ok(false)`
/// without touching `out` when the problem is outside this path's range (bandwidth above 4,
/// `m` above 3: the 1D/2D/3D fast paths); the caller then uses the factorizing solver.
pub(crate) fn solve_weighted_into(
    problem: &LteProblem,
    omega: f64,
    out: &mut [f64],
) -> Result<bool> {
    let reference = problem.reference();
    let m = reference.dim();
    let mut bw = problem
        .operator()
        .terms()
        .iter()
        .map(|(op, _)| op.span())
        .max()
        .unwrap_or(0);
    let mut rows = Vec::with_capacity(problem.constraints().len());
    for (id, c) in problem.constraints().iter().enumerate() {
        let coeffs = c.coefficients(id, reference)?;
        if let (Some(a), Some(b)) = (coeffs.first(), coeffs.last()) {
            bw = bw.max(b.0 - a.0);
        }
        rows.push((coeffs, c.target()));
    }
    if m > 3 || bw > 4 {
        return Ok(false);
    }
    let terms = TermRows::of(problem.operator(), reference)?;
    match m {
        1 => with_width::<1>(bw, terms, rows, omega, out)?,
        2 => with_width::<2>(bw, terms, rows, omega, out)?,
        _ => with_width::<3>(bw, terms, rows, omega, out)?,
    }
    Ok(true)
}

/// Dispatches on the row width `bw + 1` (1..=5).
fn with_width<const M: usize>(
    bw: usize,
    terms: Vec<TermRows<'_>>,
    rows: ConstraintRows<'_>,
    omega: f64,
    out: &mut [f64],
) -> Result<()> {
    match bw + 1 {
        1 => solve_fixed::<1, M>(terms, rows, omega, out),
        2 => solve_fixed::<2, M>(terms, rows, omega, out),
        3 => solve_fixed::<3, M>(terms, rows, omega, out),
        4 => solve_fixed::<4, M>(terms, rows, omega, out),
        _ => solve_fixed::<5, M>(terms, rows, omega, out),
    }
}

type ConstraintRows<'a> = Vec<(Vec<(usize, f64)>, &'a [f64])>;

/// The kernel for row width `W = bw + 1` and dimension `M`.
fn solve_fixed<const W: usize, const M: usize>(
    mut terms: Vec<TermRows<'_>>,
    mut rows: ConstraintRows<'_>,
    omega: f64,
    out: &mut [f64],
) -> Result<()> {
    let (y, _) = out.as_chunks_mut::<M>();
    let n = y.len();
    // Constraint rows in order of their first point (stable: ties keep the handle order).
    rows.retain(|(c, _)| !c.is_empty());
    rows.sort_by_key(|(c, _)| c[0].0);
    // Row j: d_j at 0 (0 = pivot not yet placed), rbar(j, j + k) at k.
    let mut r = vec![[0.0f64; W]; n];
    let mut coeffs = [0.0f64; W];
    let mut b = [0.0f64; M];
    let mut next_row = 0usize;
    loop {
        // Next row in George-Heath order: operator terms first on ties, then constraints.
        let mut best: Option<(usize, usize)> = None;
        for (t, term) in terms.iter().enumerate() {
            if let Some(f) = term.first()
                && best.is_none_or(|(bf, _)| f < bf)
            {
                best = Some((f, t));
            }
        }
        let take_constraint = match (best, rows.get(next_row)) {
            (None, None) => break,
            (Some((f, _)), Some((c, _))) => c[0].0 < f,
            (None, Some(_)) => true,
            (Some(_), None) => false,
        };
        let mut w = [0.0f64; W];
        let mut j;
        if let (false, Some((f, t))) = (take_constraint, best) {
            let len = terms[t].emit(&mut coeffs, &mut b)?;
            w[..len].copy_from_slice(&coeffs[..len]);
            j = f;
        } else {
            let (c, target) = &rows[next_row];
            next_row += 1;
            j = c[0].0;
            for &(p, v) in c {
                w[p - j] = omega * v;
            }
            for (bd, &t) in b.iter_mut().zip(target.iter()) {
                *bd = omega * t;
            }
        }
        let mut delta = 1.0;
        while j < n {
            let w0 = w[0];
            if w0 == 0.0 {
                if w.iter().all(|&x| x == 0.0) {
                    break;
                }
                w.copy_within(1.., 0);
                w[W - 1] = 0.0;
                j += 1;
                continue;
            }
            let rj = &mut r[j];
            let yj = &mut y[j];
            if rj[0] == 0.0 {
                let inv = 1.0 / w0;
                rj[0] = delta * w0 * w0;
                for k in 1..W {
                    rj[k] = w[k] * inv;
                }
                *yj = b.map(|bd| bd * inv);
                break;
            }
            let d = rj[0];
            let dw = delta * w0;
            let dn = d + dw * w0;
            let inv = 1.0 / dn;
            let s = dw * inv;
            delta *= d * inv;
            rj[0] = dn;
            for k in 1..W {
                let wk = w[k] - w0 * rj[k];
                rj[k] += s * wk;
                w[k - 1] = wk;
            }
            w[W - 1] = 0.0;
            for k in 0..M {
                let bk = b[k] - w0 * yj[k];
                yj[k] += s * bk;
                b[k] = bk;
            }
            j += 1;
            if delta < TINY {
                let sc = delta.sqrt();
                w.iter_mut().for_each(|x| *x *= sc);
                b.iter_mut().for_each(|x| *x *= sc);
                delta = 1.0;
            }
        }
    }
    let max_d = r.iter().map(|row| row[0]).fold(0.0, f64::max);
    if let Some(j) = r
        .iter()
        .position(|row| row[0].is_nan() || row[0] <= RANK_TOL * max_d)
    {
        return Err(LteError::Underdetermined {
            column: j,
            point: j,
        });
    }
    for j in (0..n).rev() {
        let mut acc = y[j];
        for k in 1..W.min(n - j) {
            let (rjk, xk) = (r[j][k], y[j + k]);
            for d in 0..M {
                acc[d] -= rjk * xk[d];
            }
        }
        y[j] = acc;
    }
    Ok(())
}
