//! Dynamic time warping with a Sakoe-Chiba band along the diagonal of the `(n, m)` grid.
//!
//! ```text
//! D(i, j) = ||a_i - b_j|| + min(D(i-1, j), D(i, j-1), D(i-1, j-1)),   D(0, 0) = ||a_0 - b_0||
//! dtw(a, b) = D(n-1, m-1) / (n + m)
//! ```
//!
//! Cells are allowed where `|j - i (m-1)/(n-1)| <= w` with `n <= m` (the paths are swapped
//! otherwise; DTW is symmetric), so paths sampled at different rates keep a band around
//! their diagonal. `w = window * m`, raised to at least the slope `(m-1)/(n-1)` so that a
//! warping path through the band always exists (for `n = 1` the slope is taken as `m - 1`,
//! so the single row is allowed whole). The division by `n + m` (the longest
//! possible warping path) keeps long and short candidates comparable.

use super::{Scratch, check_pair, euclidean};
use crate::error::{ClassifyError, Result};
use crate::path::PathView;

/// The windowed DTW distance of `a` and `b`; `window` is a fraction of the longer length
/// in `[0, 1]` (`1` = no window).
pub fn dtw(a: PathView<'_>, b: PathView<'_>, window: f64, scratch: &mut Scratch) -> Result<f64> {
    check_pair(a, b)?;
    if !(0.0..=1.0).contains(&window) {
        return Err(ClassifyError::InvalidParameter { name: "window", value: window, expected: "a fraction in [0, 1]" });
    }
    let (a, b) = if a.n_points() <= b.n_points() { (a, b) } else { (b, a) };
    let (n, m) = (a.n_points(), b.n_points());
    let slope = if n > 1 { (m - 1) as f64 / (n - 1) as f64 } else { (m - 1) as f64 };
    let w = (window * m as f64).max(slope).max(1.0);
    scratch.reset(m, f64::INFINITY);
    for i in 0..n {
        let centre = i as f64 * slope;
        // superset of the band, then the exact predicate `|j - centre| <= w` per cell
        let lo = (centre - w).floor().max(0.0) as usize;
        let hi = ((centre + w).ceil() as usize).min(m - 1);
        let Scratch { prev, curr } = scratch;
        curr.iter_mut().for_each(|c| *c = f64::INFINITY);
        let ai = a.point(i);
        for j in lo..=hi {
            if (j as f64 - centre).abs() > w {
                continue;
            }
            let cost = euclidean(ai, b.point(j));
            let best = if i == 0 && j == 0 {
                0.0
            } else {
                let up = if i > 0 { prev[j] } else { f64::INFINITY };
                let left = if j > 0 { curr[j - 1] } else { f64::INFINITY };
                let diag = if i > 0 && j > 0 { prev[j - 1] } else { f64::INFINITY };
                up.min(left).min(diag)
            };
            curr[j] = cost + best;
        }
        std::mem::swap(prev, curr);
    }
    Ok(scratch.prev[m - 1] / (n + m) as f64)
}
