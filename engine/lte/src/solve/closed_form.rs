//! The one-shot LTE solve in closed form for time-invariant operators with point pins: the
//! correction is a discrete spline in the sample index, so nothing of size `n` is factorized.
//!
//! **Why it is exact.** With `Delta = L P_ref` (the batch deformation of (2.4)), write
//! `P = P_ref + D`. The least-squares problem `min ||L P - Delta||^2 + Omega^2 ||P_bar P - C_bar||^2`
//! becomes `min ||L D||^2 + Omega^2 ||P_bar D - R||^2` with `R = C_bar - P_bar P_ref`: the
//! right-hand side of the normal equations `(L^T L + Omega^2 P_bar^T P_bar) D = Omega^2 P_bar^T R`
//! is zero except on the pinned rows. For the uniform graph Laplacian (Sec. 2.5) and for a
//! finite difference `L_k` (2.6)-(2.10), every interior row of `L^T L` is a multiple of the
//! centred difference `Delta^{2k}` (`k = 2` for the Laplacian, whose interior row
//! `[-1/2, 1, -1/2]` is half a second difference), which annihilates exactly the polynomials
//! of degree below `2k`. Every unpinned row `j` with `k <= j < n - k` is such a row, so `D`
//! lies in the space of sequences that are a polynomial of degree below `2k` on each segment
//! between the `q` interior pins `k <= p < n - k`, where two neighbouring pieces differ by a
//! multiple `s_p psi_k(i - p)` of `psi_k(t) = t (t^2 - 1) ... (t^2 - (k-1)^2)`: `psi_k`
//! vanishes at `t = -(k-1) .. k-1`, so both pieces describe the points `p - k + 1 ..= p + k - 1`
//! and the centred difference, applied across the pin, is zero on every row but `p`, where it
//! gives `s_p sum_{m>0} a_m psi_k(m)`. The unknowns are the `2k (q + 1)` coefficients of the
//! pieces; the equations are the `k` boundary rows at each end (a pin on a boundary row adds
//! `Omega^2` to it), and per interior pin the `2k - 1` conditions "the pieces differ by a
//! multiple of `psi_k(i - p)`" and the pin's row. For `k = 2` this is the natural discrete
//! cubic spline of the pin corrections in the index. The exact limit `Omega -> infinity`
//! replaces each pinned row by `D_p = R_p`.
//!
//! **Numerics.** Each piece is a polynomial in `u = (i - i_s) / S` (`i_s` its first point,
//! `S = n - 1`); rows act on it through their moments `mu_e = sum_m a_m (m / S)^e` and the
//! piece's Taylor coefficients at the row, the pin conditions compare Taylor coefficients at
//! the pin (exact shifts), so nothing of size `n^{2k-1}` is ever summed. A first version used
//! one global basis (polynomials plus truncated powers); a pin two points from an end made its
//! truncated power nearly a polynomial and left residuals of 3e-7 in the normal equations
//! (1e-13 for the banded QR): local pieces do not have that failure. The dense system is
//! equilibrated and solved by full-pivot LU,
//! and a near-singular system (too few pins: `L^T L` has a null space) falls back to the
//! general solvers, which report it. Evaluation is one pass over the output: per segment
//! between interior pins a local polynomial in `u = (i - i_s) / S`, Horner per dimension, plus
//! the reference point. Tests (`tests/closed_form.rs`): agreement with the banded QR solvers
//! for every supported operator, pin layout (ends, adjacent pins, boundary rows) and
//! dimension, and with an independent extended-precision reference.

use nalgebra::{DMatrix, DVector};

use crate::constraint::Constraint;
use crate::error::Result;
use crate::operator::{Operator, Umbrella, binom};
use crate::problem::LteProblem;

/// Largest supported half-width `k` (`psi_k` of degree `2k - 1 <= 5`).
const K_MAX: usize = 3;
/// Coefficients per piece (`2 K_MAX`).
const C_MAX: usize = 2 * K_MAX;
/// A system whose smallest equilibrated pivot is below this (relative to the largest) is
/// treated as singular and left to the general solvers.
const PIVOT_TOL: f64 = 1e-12;

/// Which form of (2.4) to solve.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Limit {
    /// The weighted form with constraint weight `Omega`.
    Weighted(f64),
    /// The exact limit `Omega -> infinity`.
    Exact,
}

/// One weighted operator term, as the closed form sees it.
#[derive(Clone, Copy)]
enum Term {
    /// The uniform graph Laplacian with weight `w` (`n` rows, first-order boundary rows).
    Laplacian(f64),
    /// The forward difference of order `k` with weight `w` (`n - k` rows).
    Difference(usize, f64),
}

impl Term {
    fn nrows(self, n: usize) -> usize {
        match self {
            Term::Laplacian(_) => n,
            Term::Difference(k, _) => n - k,
        }
    }

    /// Row `i` as `(first point, coefficients)`, at most `K_MAX + 1` of them.
    fn row(self, n: usize, i: usize, out: &mut [f64; K_MAX + 1]) -> (usize, usize) {
        match self {
            Term::Laplacian(w) => {
                if i == 0 {
                    out[..2].copy_from_slice(&[w, -w]);
                    (0, 2)
                } else if i == n - 1 {
                    out[..2].copy_from_slice(&[-w, w]);
                    (n - 2, 2)
                } else {
                    out[..3].copy_from_slice(&[-0.5 * w, w, -0.5 * w]);
                    (i - 1, 3)
                }
            }
            Term::Difference(k, w) => {
                for (j, c) in out.iter_mut().enumerate().take(k + 1) {
                    let sign = if (k - j).is_multiple_of(2) { 1.0 } else { -1.0 };
                    *c = w * sign * binom(k, j);
                }
                (i, k + 1)
            }
        }
    }
}

/// Row `j` of `L^T L` on the points `j - k ..= j + k` (zero outside `0..n`).
fn normal_row(terms: &[Term], n: usize, k: usize, j: usize) -> [f64; 2 * K_MAX + 1] {
    let mut a = [0.0; 2 * K_MAX + 1];
    let mut coeffs = [0.0; K_MAX + 1];
    for &term in terms {
        let rows = term.nrows(n);
        for i in j.saturating_sub(k + 1)..(j + k + 2).min(rows) {
            let (first, len) = term.row(n, i, &mut coeffs);
            if j < first || j >= first + len {
                continue;
            }
            let cj = coeffs[j - first];
            for (l, &c) in coeffs[..len].iter().enumerate() {
                a[first + l + k - j] += cj * c;
            }
        }
    }
    a
}

/// Monomial coefficients of `psi_k(t) = t prod_{m=1}^{k-1} (t^2 - m^2)` (degree `2k - 1`).
fn psi_coefficients(k: usize) -> [f64; C_MAX] {
    let mut c = [0.0; C_MAX];
    c[1] = 1.0;
    for m in 1..k {
        let m2 = (m * m) as f64;
        let mut next = [0.0; C_MAX];
        for d in 0..C_MAX - 2 {
            next[d + 2] += c[d];
            next[d] -= m2 * c[d];
        }
        c = next;
    }
    c
}

/// The pieces of the correction: segment `s` holds the points `starts[s] .. starts[s + 1]`.
struct Pieces {
    n: usize,
    k: usize,
    /// `S = n - 1`.
    scale: f64,
    /// `psi_k`'s monomial coefficients.
    psi: [f64; C_MAX],
    /// Interior pins `k <= p < n - k`, ascending: segment `s` ends at `knots[s]`.
    knots: Vec<usize>,
    /// First point of each segment.
    starts: Vec<usize>,
}

impl Pieces {
    fn new(n: usize, k: usize, knots: Vec<usize>) -> Self {
        let starts = std::iter::once(0).chain(knots.iter().map(|&p| p + 1)).collect();
        Self { n, k, scale: (n - 1) as f64, psi: psi_coefficients(k), knots, starts }
    }

    /// Number of unknowns, `2k` per segment.
    fn size(&self) -> usize {
        2 * self.k * self.starts.len()
    }

    /// Coefficient of piece `s`'s `c_f` in its Taylor coefficient `e` (in `(i - at) / S`) at
    /// point `at`: `binom(f, e) ((at - i_s) / S)^(f - e)`.
    fn shift(&self, s: usize, at: usize, e: usize, f: usize) -> f64 {
        if f < e {
            return 0.0;
        }
        let x = (at as f64 - self.starts[s] as f64) / self.scale;
        binom(f, e) * x.powi((f - e) as i32)
    }

    /// Coefficients of piece `s`'s `c_f` in `sum_m a_m D(j + m)` (normal row `a` at `j`, the
    /// piece valid on its whole support), plus `pin_weight` times the value at `j`.
    fn row(&self, a: &[f64; 2 * K_MAX + 1], j: usize, s: usize, pin_weight: f64, out: &mut [f64]) {
        let k = self.k;
        let mut mu = [0.0; C_MAX];
        for (e, mu) in mu.iter_mut().enumerate().take(2 * k) {
            for (l, &v) in a[..=2 * k].iter().enumerate() {
                if v != 0.0 {
                    *mu += v * ((l as f64 - k as f64) / self.scale).powi(e as i32);
                }
            }
        }
        for (f, slot) in out.iter_mut().enumerate().take(2 * k) {
            let mut acc = pin_weight * self.shift(s, j, 0, f);
            for (e, &mu) in mu.iter().enumerate().take(f + 1) {
                acc += self.shift(s, j, e, f) * mu;
            }
            *slot = acc;
        }
    }
}

/// Solves the batch deformation in closed form into `out` (`(n, m)` row-major) when the
/// problem qualifies: every operator term is the uniform graph Laplacian or a finite
/// difference of one common order (`k <= 3`), every constraint is positional, and the small
/// system is well conditioned. Returns `Ok(false)` without touching `out` otherwise; the
/// caller then uses the general solvers (which also report every input error).
pub(crate) fn solve_into(problem: &LteProblem, limit: Limit, out: &mut [f64]) -> Result<bool> {
    let reference = problem.reference();
    let n = reference.len();
    let m = reference.dim();
    let Some((terms, k)) = terms_of(problem) else { return Ok(false) };
    if n < 4 * k + 2 || out.len() != n * m {
        return Ok(false);
    }
    let mut pins: Vec<(usize, &[f64])> = Vec::with_capacity(problem.constraints().len());
    for c in problem.constraints() {
        match c {
            Constraint::Position { index, target } if *index < n && target.len() == m && target.iter().all(|v| v.is_finite()) => {
                pins.push((*index, target))
            }
            _ => return Ok(false),
        }
    }
    pins.sort_unstable_by_key(|&(i, _)| i);
    if pins.windows(2).any(|w| w[0].0 == w[1].0) {
        return Ok(false);
    }
    // The operator's null space (constants for the Laplacian, polynomials of degree below k
    // for L_k alone) must be fixed by the pins, else the problem is underdetermined: the
    // general solvers name the undetermined unknown.
    let null_dim = if terms.iter().any(|t| matches!(t, Term::Laplacian(_))) { 1 } else { k };
    if pins.len() < null_dim {
        return Ok(false);
    }
    let omega2 = match limit {
        Limit::Weighted(w) if w.is_finite() && w > 0.0 => w * w,
        Limit::Weighted(_) => return Ok(false),
        Limit::Exact => f64::INFINITY,
    };
    let pieces = Pieces::new(n, k, pins.iter().map(|&(p, _)| p).filter(|&p| p >= k && p + k < n).collect());
    let Some(coef) = solve_small(&pieces, &terms, &pins, reference.points(), m, omega2) else { return Ok(false) };
    evaluate(&pieces, &coef, reference.points(), m, out);
    if matches!(limit, Limit::Exact) {
        for &(p, target) in &pins {
            out[p * m..(p + 1) * m].copy_from_slice(target);
        }
    }
    Ok(true)
}

/// The operator terms and their common half-width `k`, or `None` when the closed form does
/// not apply (scale-dependent weights, an identity term, mixed orders, `k > 3`).
fn terms_of(problem: &LteProblem) -> Option<(Vec<Term>, usize)> {
    let mut k = None;
    let mut terms = Vec::new();
    for &(op, w) in problem.operator().terms() {
        if !(w.is_finite() && w > 0.0) {
            return None;
        }
        let (term, order) = match op {
            Operator::GraphLaplacian(Umbrella::Uniform) => (Term::Laplacian(w), 2),
            Operator::FiniteDifference { order } if (1..=K_MAX).contains(&order) => (Term::Difference(order, w), order),
            _ => return None,
        };
        if *k.get_or_insert(order) != order {
            return None;
        }
        terms.push(term);
    }
    Some((terms, k?))
}

/// Assembles and solves the `2k (q + 1)` system; returns the pieces' coefficients, `(size, m)`
/// with unknown `2k s + f` the coefficient of `u^f` of piece `s`, or `None` when it is
/// (numerically) singular.
fn solve_small(pieces: &Pieces, terms: &[Term], pins: &[(usize, &[f64])], points: &[f64], m: usize, omega2: f64) -> Option<DMatrix<f64>> {
    let (n, k, size) = (pieces.n, pieces.k, pieces.size());
    let two_k = 2 * k;
    let last = pieces.starts.len() - 1;
    let pin_of = |j: usize| pins.binary_search_by_key(&j, |&(p, _)| p).ok().map(|i| pins[i].1);
    let mut a = DMatrix::<f64>::zeros(size, size);
    let mut rhs = DMatrix::<f64>::zeros(size, m);
    let mut coeffs = [0.0; C_MAX];
    let mut r = 0;
    let target_rhs = |rhs: &mut DMatrix<f64>, r: usize, j: usize, target: &[f64], w: f64| {
        for d in 0..m {
            rhs[(r, d)] = w * (target[d] - points[j * m + d]);
        }
    };
    // The boundary rows: the first (last) piece is valid on their whole support.
    for (j, s) in (0..k).map(|j| (j, 0)).chain((n - k..n).map(|j| (j, last))) {
        let pinned = pin_of(j);
        match (pinned, omega2.is_finite()) {
            (Some(_), false) => {
                for (f, c) in coeffs.iter_mut().enumerate().take(two_k) {
                    *c = pieces.shift(s, j, 0, f);
                }
            }
            (pinned, _) => {
                let weight = if pinned.is_some() { omega2 } else { 0.0 };
                pieces.row(&normal_row(terms, n, k, j), j, s, weight, &mut coeffs);
            }
        }
        for f in 0..two_k {
            a[(r, two_k * s + f)] = coeffs[f];
        }
        if let Some(target) = pinned {
            target_rhs(&mut rhs, r, j, target, if omega2.is_finite() { omega2 } else { 1.0 });
        }
        r += 1;
    }
    // Each interior pin between pieces s - 1 (ending at p) and s.
    let top = two_k - 1;
    for (q, &p) in pieces.knots.iter().enumerate() {
        let (left, right) = (q, q + 1);
        // D = right - left has Taylor coefficients (in (i - p) / S) d_e = psi_e S^(e - top) d_top.
        for e in 0..top {
            let ratio = pieces.psi[e] * pieces.scale.powi(e as i32 - top as i32);
            for f in 0..two_k {
                let c = |s| pieces.shift(s, p, e, f) - ratio * pieces.shift(s, p, top, f);
                a[(r, two_k * right + f)] = c(right);
                a[(r, two_k * left + f)] = -c(left);
            }
            r += 1;
        }
        // The pin's row: s_p sum_{m>0} a_m psi_k(m) + Omega^2 D(p) = Omega^2 R_p, with
        // s_p = d_top / S^top; or D(p) = R_p in the exact limit.
        let target = pin_of(p).expect("knots are pins");
        if omega2.is_finite() {
            let normal = normal_row(terms, n, k, p);
            let mut g = 0.0;
            for mm in 1..=k {
                let t = mm as f64;
                let psi_m: f64 = (0..two_k).map(|e| pieces.psi[e] * t.powi(e as i32)).sum();
                g += normal[k + mm] * psi_m;
            }
            let g = g / pieces.scale.powi(top as i32);
            for f in 0..two_k {
                a[(r, two_k * right + f)] = g * pieces.shift(right, p, top, f);
                a[(r, two_k * left + f)] = -g * pieces.shift(left, p, top, f) + omega2 * pieces.shift(left, p, 0, f);
            }
            target_rhs(&mut rhs, r, p, target, omega2);
        } else {
            for f in 0..two_k {
                a[(r, two_k * left + f)] = pieces.shift(left, p, 0, f);
            }
            target_rhs(&mut rhs, r, p, target, 1.0);
        }
        r += 1;
    }
    debug_assert_eq!(r, size);
    // Equilibrate rows, then columns.
    for r in 0..size {
        let s = a.row(r).amax();
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        a.row_mut(r).scale_mut(1.0 / s);
        rhs.row_mut(r).scale_mut(1.0 / s);
    }
    let mut col_scale = DVector::<f64>::zeros(size);
    for b in 0..size {
        let s = a.column(b).amax();
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        col_scale[b] = 1.0 / s;
        a.column_mut(b).scale_mut(1.0 / s);
    }
    let lu = a.full_piv_lu();
    let u = lu.u();
    let (lo, hi) = (0..size).map(|i| u[(i, i)].abs()).fold((f64::INFINITY, 0.0f64), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo.is_nan() || lo <= PIVOT_TOL * hi {
        return None;
    }
    let mut x = lu.solve(&rhs)?;
    for b in 0..size {
        x.row_mut(b).scale_mut(col_scale[b]);
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Writes `P_ref + D` into `out`, piece by piece.
fn evaluate(pieces: &Pieces, coef: &DMatrix<f64>, points: &[f64], m: usize, out: &mut [f64]) {
    let two_k = 2 * pieces.k;
    let inv_s = 1.0 / pieces.scale;
    for (s, &start) in pieces.starts.iter().enumerate() {
        let end = pieces.starts.get(s + 1).copied().unwrap_or(pieces.n);
        let mut g = [[0.0; C_MAX]; 3];
        let mut g_wide = vec![[0.0; C_MAX]; if m > 3 { m } else { 0 }];
        for d in 0..m {
            let row = if m > 3 { &mut g_wide[d] } else { &mut g[d] };
            for (f, slot) in row.iter_mut().enumerate().take(two_k) {
                *slot = coef[(two_k * s + f, d)];
            }
        }
        let (src, dst) = (&points[start * m..end * m], &mut out[start * m..end * m]);
        match (m, two_k) {
            (3, 4) => horner::<3, 4>(&g, src, dst, inv_s),
            (2, 4) => horner::<2, 4>(&g, src, dst, inv_s),
            (1, 4) => horner::<1, 4>(&g, src, dst, inv_s),
            (3, 2) => horner::<3, 2>(&g, src, dst, inv_s),
            (2, 2) => horner::<2, 2>(&g, src, dst, inv_s),
            (1, 2) => horner::<1, 2>(&g, src, dst, inv_s),
            (3, _) => horner::<3, C_MAX>(&g, src, dst, inv_s),
            (2, _) => horner::<2, C_MAX>(&g, src, dst, inv_s),
            (1, _) => horner::<1, C_MAX>(&g, src, dst, inv_s),
            _ => {
                for (l, (s, o)) in src.chunks_exact(m).zip(dst.chunks_exact_mut(m)).enumerate() {
                    let u = l as f64 * inv_s;
                    for d in 0..m {
                        let c = &g_wide[d];
                        let mut v = 0.0;
                        for e in (0..two_k).rev() {
                            v = v * u + c[e];
                        }
                        o[d] = s[d] + v;
                    }
                }
            }
        }
    }
}

/// `dst = src + sum_e g[d][e] u^e` with `u = l / S` for the `l`-th point of the segment.
#[inline]
fn horner<const M: usize, const C: usize>(g: &[[f64; C_MAX]; 3], src: &[f64], dst: &mut [f64], inv_s: f64) {
    let (src, _) = src.as_chunks::<M>();
    let (dst, _) = dst.as_chunks_mut::<M>();
    for (l, (s, o)) in src.iter().zip(dst.iter_mut()).enumerate() {
        let u = l as f64 * inv_s;
        for d in 0..M {
            let mut v = g[d][C - 1];
            for e in (0..C - 1).rev() {
                // Not `mul_add`: without an FMA target feature that is a libm call.
                v = v * u + g[d][e];
            }
            o[d] = s[d] + v;
        }
    }
}

#[cfg(test)]
#[path = "closed_form_tests.rs"]
mod tests;
