//! Dynamic time warping (Sakoe-Chiba, symmetric step pattern without slope constraint),
//! used in thesis Sec. 3.9.2 to align demonstrations in time before GMR.
//!
//! `D(i, j) = |a_i - b_j| + min(D(i-1, j), D(i, j-1), D(i-1, j-1))`, `D(0, 0) = |a_0 - b_0|`;
//! the cost is `D(n-1, k-1)` and the path is recovered by backtracking (ties prefer the
//! diagonal, then `i - 1`).

use super::error::{DemoError, Result, check_finite, rows};

/// The optimal warping of two sequences.
#[derive(Debug, Clone, PartialEq)]
pub struct Warping {
    /// Sum of the Euclidean distances along the path.
    pub cost: f64,
    /// Index pairs `(i in a, j in b)` from `(0, 0)` to `(n-1, k-1)`, monotone, steps of 1.
    pub path: Vec<(usize, usize)>,
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// DTW of `a` `(n, m)` and `b` `(k, m)` (row-major).
///
/// Errors: `m == 0`, lengths not multiples of `m`, an empty sequence, non-finite values.
pub fn dtw(a: &[f64], b: &[f64], m: usize) -> Result<Warping> {
    let (n, k) = (rows("a", a, m)?, rows("b", b, m)?);
    if n == 0 {
        return Err(DemoError::TooShort { what: "a", got: 0, needed: 1 });
    }
    if k == 0 {
        return Err(DemoError::TooShort { what: "b", got: 0, needed: 1 });
    }
    check_finite("a", a)?;
    check_finite("b", b)?;
    let mut d = vec![f64::INFINITY; n * k];
    for i in 0..n {
        for j in 0..k {
            let c = dist(&a[i * m..(i + 1) * m], &b[j * m..(j + 1) * m]);
            let prev = if i == 0 && j == 0 {
                0.0
            } else {
                let up = if i > 0 { d[(i - 1) * k + j] } else { f64::INFINITY };
                let left = if j > 0 { d[i * k + j - 1] } else { f64::INFINITY };
                let diag = if i > 0 && j > 0 { d[(i - 1) * k + j - 1] } else { f64::INFINITY };
                up.min(left).min(diag)
            };
            d[i * k + j] = c + prev;
        }
    }
    let mut path = vec![(n - 1, k - 1)];
    let (mut i, mut j) = (n - 1, k - 1);
    while i > 0 || j > 0 {
        (i, j) = if i == 0 {
            (0, j - 1)
        } else if j == 0 {
            (i - 1, 0)
        } else {
            let (diag, up, left) = (d[(i - 1) * k + j - 1], d[(i - 1) * k + j], d[i * k + j - 1]);
            if diag <= up && diag <= left {
                (i - 1, j - 1)
            } else if up <= left {
                (i - 1, j)
            } else {
                (i, j - 1)
            }
        };
        path.push((i, j));
    }
    path.reverse();
    Ok(Warping { cost: d[n * k - 1], path })
}

/// Warps `b` onto the time axis of `a`: row `i` of the result `(n, m)` is the mean of the
/// points of `b` that the optimal path pairs with `a_i`.
pub fn warp_onto(a: &[f64], b: &[f64], m: usize) -> Result<Vec<f64>> {
    let w = dtw(a, b, m)?;
    let n = a.len() / m;
    let (mut out, mut count) = (vec![0.0; n * m], vec![0usize; n]);
    for &(i, j) in &w.path {
        count[i] += 1;
        for d in 0..m {
            out[i * m + d] += b[j * m + d];
        }
    }
    for i in 0..n {
        for d in 0..m {
            out[i * m + d] /= count[i] as f64;
        }
    }
    Ok(out)
}
