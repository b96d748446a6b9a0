//! One row and its right-hand side rotated into a band `R` (the rotation of `solve::givens`,
//! with the right-hand side carried along), and the unit band back substitution. The
//! transformed right-hand side of band row `j` is `sqrt(d_j) ybar_j`; an incoming row's is
//! `sqrt(delta) b`.

use crate::solve::givens::{is_noise, norm2, rescale, rotate};

/// [`absorb`] for a row arriving with `delta = 1`: the rotations into the placed pivots
/// `j, j + 1, ...` and the placement on the first empty one, for up to `W` pivots, unrolled,
/// so that the row stays in registers (the general loop keeps it in memory, where its
/// `copy_within` shift needs it, and reloads it with wider loads than it stored it with: a
/// store-forwarding stall on the chain of dependent divisions, ~40 % of the one-shot solve). In a banded row
/// stream a row lands within `W` pivots; any other case (a leading zero, the end of the band,
/// a longer way) continues in the general loop from the state reached. The arithmetic is
/// that of [`absorb`], step for step.
#[inline(always)]
pub(super) fn absorb_row<const W: usize, const M: usize>(
    r: &mut [[f64; W]],
    y: &mut [[f64; M]],
    mut w: [f64; W],
    mut b: [f64; M],
    j: usize,
) {
    if j + W >= r.len() {
        return absorb(r, y, w, b, j, 1.0);
    }
    let size2 = norm2(&w);
    let mut delta = 1.0;
    for step in 0..W {
        let jj = j + step;
        let w0 = w[0];
        if w0 == 0.0 {
            return absorb_from(r, y, w, b, jj, delta, size2);
        }
        let rj = &mut r[jj];
        let yj = &mut y[jj];
        if rj[0] == 0.0 {
            return place(rj, yj, &w, &b, delta, size2);
        }
        let (w0, s) = rotate(rj, &mut w, &mut delta);
        for k in 0..M {
            let bk = b[k] - w0 * yj[k];
            yj[k] += s * bk;
            b[k] = bk;
        }
        if let Some(sc) = rescale(&mut w, &mut delta) {
            b.iter_mut().for_each(|x| *x *= sc);
        }
    }
    absorb_from(r, y, w, b, j + W, delta, size2)
}

/// Places the row `sqrt(delta) (w, b)` (`w_0 != 0`) on the empty pivot `rj` (right-hand
/// side `yj`), or drops it when it is rounding noise ([`is_noise`]).
#[inline(always)]
fn place<const W: usize, const M: usize>(rj: &mut [f64; W], yj: &mut [f64; M], w: &[f64; W], b: &[f64; M], delta: f64, size2: f64) {
    let w0 = w[0];
    let pivot = delta * w0 * w0;
    if is_noise(pivot, w, delta, size2) {
        return;
    }
    let inv = 1.0 / w0;
    rj[0] = pivot;
    for k in 1..W {
        rj[k] = w[k] * inv;
    }
    *yj = b.map(|bd| bd * inv);
}

/// Rotates the row `sqrt(delta) (w, b)`, whose first coefficient is at column `j`, into the
/// band `r` (right-hand sides `y`) until it lands on an empty pivot or vanishes.
#[inline(always)]
pub(super) fn absorb<const W: usize, const M: usize>(
    r: &mut [[f64; W]],
    y: &mut [[f64; M]],
    w: [f64; W],
    b: [f64; M],
    j: usize,
    delta: f64,
) {
    let size2 = delta * norm2(&w);
    absorb_from(r, y, w, b, j, delta, size2)
}

/// [`absorb`] for a row that arrived with size `size2` (`delta ||w||^2` on arrival).
#[inline(always)]
fn absorb_from<const W: usize, const M: usize>(
    r: &mut [[f64; W]],
    y: &mut [[f64; M]],
    mut w: [f64; W],
    mut b: [f64; M],
    mut j: usize,
    mut delta: f64,
    size2: f64,
) {
    let n = r.len();
    let y = &mut y[..n];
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
            return place(rj, yj, &w, &b, delta, size2);
        }
        let (w0, s) = rotate(rj, &mut w, &mut delta);
        for k in 0..M {
            let bk = b[k] - w0 * yj[k];
            yj[k] += s * bk;
            b[k] = bk;
        }
        j += 1;
        if let Some(sc) = rescale(&mut w, &mut delta) {
            b.iter_mut().for_each(|x| *x *= sc);
        }
    }
}

/// Back substitution `x_j = ybar_j - sum_k rbar(j, j+k) x_{j+k}` for the rows `0..rows`, from
/// the last up, in place in `y` (which may extend past `rows`: those entries are known `x`).
pub(super) fn back_substitute<const W: usize, const M: usize>(r: &[[f64; W]], y: &mut [[f64; M]], rows: usize) {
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
