//! The discrete Fréchet distance (Eiter and Mannila, 1994):
//!
//! ```text
//! c(i, j) = max(||a_i - b_j||, min(c(i-1, j), c(i-1, j-1), c(i, j-1))),   c(0, 0) = ||a_0 - b_0||
//! frechet(a, b) = c(n-1, m-1)
//! ```
//!
//! computed row by row in `O(n m)` time and `O(m)` scratch.

use super::{Scratch, check_pair, euclidean};
use crate::error::Result;
use crate::path::PathView;

/// The discrete Fréchet distance of `a` and `b`.
pub fn discrete_frechet(a: PathView<'_>, b: PathView<'_>, scratch: &mut Scratch) -> Result<f64> {
    check_pair(a, b)?;
    let (n, m) = (a.n_points(), b.n_points());
    scratch.reset(m, f64::INFINITY);
    for i in 0..n {
        let Scratch { prev, curr } = scratch;
        let ai = a.point(i);
        for j in 0..m {
            let cost = euclidean(ai, b.point(j));
            let reach = match (i, j) {
                (0, 0) => 0.0,
                (0, _) => curr[j - 1],
                (_, 0) => prev[0],
                _ => prev[j].min(prev[j - 1]).min(curr[j - 1]),
            };
            curr[j] = cost.max(reach);
        }
        std::mem::swap(prev, curr);
    }
    Ok(scratch.prev[m - 1])
}
