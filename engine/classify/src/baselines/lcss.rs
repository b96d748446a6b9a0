//! Longest common subsequence of two paths after Vlachos, Kollios and Gunopulos (2002):
//! points match when they are within `epsilon` in every coordinate and close in time.
//!
//! ```text
//! LCSS(i, j) = 1 + LCSS(i-1, j-1)              if |a_i,k - b_j,k| < epsilon for all k and
//!                                               |j - i (m-1)/(n-1)| <= delta
//!            = max(LCSS(i-1, j), LCSS(i, j-1)) otherwise
//! distance   = 1 - LCSS / min(n, m)
//! ```
//!
//! Vlachos' time constraint is `|i - j| <= delta`; it is measured here along the diagonal
//! of the `(n, m)` grid instead (identical for `n = m`) so that paths sampled at different
//! rates can match, with `delta = time_window * max(n, m)`.

use super::{Scratch, check_pair};
use crate::error::{ClassifyError, Result};
use crate::path::PathView;

fn check_params(epsilon: f64, time_window: f64) -> Result<()> {
    if !(epsilon > 0.0 && epsilon.is_finite()) {
        return Err(ClassifyError::InvalidParameter { name: "epsilon", value: epsilon, expected: "a finite value > 0" });
    }
    if !(0.0..=1.0).contains(&time_window) {
        return Err(ClassifyError::InvalidParameter { name: "time_window", value: time_window, expected: "a fraction in [0, 1]" });
    }
    Ok(())
}

/// The LCSS length (number of matched pairs) of `a` and `b`.
pub fn lcss_length(a: PathView<'_>, b: PathView<'_>, epsilon: f64, time_window: f64, scratch: &mut Scratch) -> Result<usize> {
    check_pair(a, b)?;
    check_params(epsilon, time_window)?;
    let (n, m) = (a.n_points(), b.n_points());
    let slope = if n > 1 { (m - 1) as f64 / (n - 1) as f64 } else { 0.0 };
    let delta = time_window * n.max(m) as f64;
    // Row buffers hold LCSS(i, j - 1) at index j (index 0 is the empty prefix).
    scratch.reset(m + 1, 0.0);
    for i in 0..n {
        let Scratch { prev, curr } = scratch;
        curr[0] = 0.0;
        let ai = a.point(i);
        let centre = i as f64 * slope;
        for j in 0..m {
            let close_in_time = (j as f64 - centre).abs() <= delta;
            let matched = close_in_time && ai.iter().zip(b.point(j)).all(|(x, y)| (x - y).abs() < epsilon);
            curr[j + 1] = if matched { prev[j] + 1.0 } else { prev[j + 1].max(curr[j]) };
        }
        std::mem::swap(prev, curr);
    }
    Ok(scratch.prev[m] as usize)
}

/// `1 - LCSS / min(n, m)`, in `[0, 1]`.
pub fn lcss_distance(a: PathView<'_>, b: PathView<'_>, epsilon: f64, time_window: f64, scratch: &mut Scratch) -> Result<f64> {
    let len = lcss_length(a, b, epsilon, time_window, scratch)?;
    Ok(1.0 - len as f64 / a.n_points().min(b.n_points()) as f64)
}
