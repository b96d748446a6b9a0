//! Gentleman's square-root-free Givens rotation (Gentleman 1973; the scheme of the AS 75 /
//! AS 274 regression algorithms), shared by the factorizing banded QR (`banded_qr`) and the
//! one-shot streamed solve (`streamed`).
//!
//! A band row `j` holds the pivot weight `d_j` at 0 (0 = pivot not yet placed) and
//! `rbar(j, j + k)` at `k`: the row of the factor is `sqrt(d_j) [1, rbar(j, j+1), ...]`. An
//! incoming row is carried as `sqrt(delta) w`. Rotating it into pivot `j` is
//! `d_j' = d_j + delta w_0^2, sbar = delta w_0 / d_j', delta' = delta d_j / d_j',
//! w_k' = w_k - w_0 rbar_jk, rbar_jk' = rbar_jk + sbar w_k'`: no square root, and a weight
//! `Omega` enters linearly (never squared into a normal matrix).

/// A carried row whose weight `delta` falls below this is rescaled (`w <- sqrt(delta) w`,
/// `delta <- 1`) so that `delta` cannot underflow. Never reached by LTE rows in practice (a
/// row meets at most `bw + 1` pivots), kept for safety with extreme weights.
const TINY: f64 = 1e-150;

/// A row whose remainder, when it reaches an empty pivot, is below this fraction of its
/// size on arrival is numerically annihilated (it depends on the rows before it) and is
/// dropped, its right-hand side going to the residual: see [`is_noise`].
const DROP_TOL: f64 = 64.0 * f64::EPSILON;

/// `||w||^2`.
#[inline(always)]
pub(crate) fn norm2(w: &[f64]) -> f64 {
    w.iter().map(|x| x * x).sum()
}

/// `true` when the remainder `sqrt(delta) w` of a row that arrived with size `size2`
/// (`delta ||w||^2` on arrival), about to be placed with pivot weight `pivot = delta w_0^2`,
/// is rounding noise. Placing such a remainder would give a pivot weight near `eps^2` and a
/// transformed right-hand side `ybar = b / w_0` near `1 / eps`; the next row rotated into it
/// computes `b - w_0 ybar` and loses its own right-hand side to cancellation (a row parallel
/// to an earlier one, e.g. an acceleration constraint on an L2 operator row, gave a solution
/// 0.1-1 off). Dropping it perturbs the row by less than `DROP_TOL` of its size: backward
/// stable. Squares only, and the norm only when the pivot alone does not decide
/// (`||w||^2 >= w_0^2`).
#[inline(always)]
pub(crate) fn is_noise(pivot: f64, w: &[f64], delta: f64, size2: f64) -> bool {
    let bound = DROP_TOL * DROP_TOL * size2;
    pivot <= bound && delta * norm2(w) <= bound
}

/// Rotates the carried row `sqrt(delta) w` (`w[0] != 0`) into the placed band row `rj` (same
/// length): updates `rj` and `delta`, shifts `w` one column left. Returns `(w_0, sbar)`, with
/// which the right-hand side follows as `b' = b - w_0 ybar_j`, `ybar_j' = ybar_j + sbar b'`.
#[inline(always)]
pub(crate) fn rotate(rj: &mut [f64], w: &mut [f64], delta: &mut f64) -> (f64, f64) {
    let w1 = w.len();
    let w0 = w[0];
    let d = rj[0];
    let dw = *delta * w0;
    let dn = d + dw * w0;
    let inv = 1.0 / dn;
    let s = dw * inv;
    *delta *= d * inv;
    rj[0] = dn;
    for k in 1..w1 {
        let wk = w[k] - w0 * rj[k];
        rj[k] += s * wk;
        w[k - 1] = wk;
    }
    w[w1 - 1] = 0.0;
    (w0, s)
}

/// After a rotation: when `delta` has fallen below `TINY`, folds `sqrt(delta)` into `w`,
/// resets `delta` to 1 and returns the factor (to apply to the right-hand side too).
#[inline(always)]
pub(crate) fn rescale(w: &mut [f64], delta: &mut f64) -> Option<f64> {
    (*delta < TINY).then(|| {
        let sc = delta.sqrt();
        w.iter_mut().for_each(|x| *x *= sc);
        *delta = 1.0;
        sc
    })
}
