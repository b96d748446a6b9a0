//! One row and its right-hand side rotated into a band `R` (the rotation of `solve::givens`,
//! with the right-hand side carried along), and the unit band back substitution. The
//! transformed right-hand side of band row `j` is `sqrt(d_j) ybar_j`; an incoming row's is
//! `sqrt(delta) b`.

use crate::solve::givens::{is_noise, norm2, rescale, rotate};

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
            if is_noise(pivot, &w, delta, size2) {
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
