//! Gentleman's square-root-free Givens rotation of one row into a band `R`, and the unit band
//! back substitution (see `banded_qr` for the representation).
//!
//! Row `j` of the band holds the pivot weight `d_j` at 0 (0 = pivot not yet placed) and
//! `rbar(j, j + k)` at `k`; the row of the factor is `sqrt(d_j) [1, rbar(j, j+1), ...]`, its
//! right-hand side `sqrt(d_j) ybar_j`. An incoming row is `sqrt(delta) w` with right-hand side
//! `sqrt(delta) b`: rotating it against `R` never forms a square root nor squares `Omega`.

/// Rescaling threshold of the carried row weight `delta`.
const TINY: f64 = 1e-150;

/// A row whose remainder, when it reaches an empty pivot, is below this fraction of its
/// size on arrival is numerically annihilated (it depends on the rows before it) and is
/// dropped, its right-hand side going to the residual: see [`annihilated`].
pub(crate) const DROP_TOL: f64 = 64.0 * f64::EPSILON;

/// `true` when the remainder `sqrt(delta) w` of a row that arrived with size `size2`
/// (`delta ||w||^2` on arrival) is rounding noise. Placing such a remainder as a pivot
/// would give a pivot weight near `eps^2` and a transformed right-hand side `ybar = b / w_0`
/// near `1 / eps`; the next row rotated into it computes `b - w_0 ybar` and loses its own
/// right-hand side to cancellation (a row parallel to an earlier one, e.g. an acceleration
/// constraint on an L2 operator row, gave a solution 0.1-1 off). Dropping it perturbs the row
/// by less than `DROP_TOL` of its size: backward stable. Compares squares: no square root.
#[inline(always)]
pub(crate) fn annihilated(w: &[f64], delta: f64, size2: f64) -> bool {
    delta * norm2(w) <= DROP_TOL * DROP_TOL * size2
}

/// `||w||^2`.
#[inline(always)]
pub(crate) fn norm2(w: &[f64]) -> f64 {
    w.iter().map(|x| x * x).sum()
}

/// Rotates the row `sqrt(delta) (w, b)`, whose first coefficient is at column `j`, into the
/// band `r` (right-hand sides `y`) until it lands on an empty pivot or vanishes.
#[inline(always)]
pub(super) fn absorb<const W: usize, const M: usize>(
    r: &mut [[f64; W]],
    y: &mut [[f64; M]],
    mut w: [f64; W],
    mut b: [f64; M],
    mut j: usize,
    mut delta: f64,
) {
    let n = r.len();
    let y = &mut y[..n];
    let size2 = delta * norm2(&w);
    while j < n {
        let w0 = w[0];
        if w0 == 0.0 {
            if w.iter().all(|&x| x == 0.0) {
                return;
            }
            w.copy_within(1.., 0);
            w[W - 1] = 0.0;
            j += 1;
            continue;
        }
        let rj = &mut r[j];
        let yj = &mut y[j];
        if rj[0] == 0.0 {
            let pivot = delta * w0 * w0;
            // ||w||^2 >= w0^2: a pivot above the bound is never noise (the common case, no
            // norm to compute).
            if pivot <= DROP_TOL * DROP_TOL * size2 && annihilated(&w, delta, size2) {
                return;
            }
            let inv = 1.0 / w0;
            rj[0] = pivot;
            for k in 1..W {
                rj[k] = w[k] * inv;
            }
            *yj = b.map(|bd| bd * inv);
            return;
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

/// Back substitution `x_j = ybar_j - sum_k rbar(j, j+k) x_{j+k}` for the rows `0..rows`, from
/// the last up, in place in `y` (which may extend past `rows`: those entries are known `x`).
pub(super) fn back_substitute<const W: usize, const M: usize>(
    r: &[[f64; W]],
    y: &mut [[f64; M]],
    rows: usize,
) {
    let len = y.len();
    for j in (0..rows).rev() {
        let mut acc = y[j];
        for k in 1..W.min(len - j) {
            let (rjk, xk) = (r[j][k], y[j + k]);
            for d in 0..M {
                acc[d] -= rjk * xk[d];
            }
        }
        y[j] = acc;
    }
}
