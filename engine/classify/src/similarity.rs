//! The similarity measure `l_f` between two curvature trees (Sec. 3.8, "Path comparison").
//!
//! For every node `c^a` of tree `a` down to depth `D`, the corresponding node of tree `b`
//! is the node of the same depth with the nearest Alg. 7 mid position,
//! `c_o = argmin_{c^b, d^b = d^a} |r_m^a - r_m^b|` (the first on ties). Then
//!
//! ```text
//! l'_d1 = sum_q |l'^a_q - l'^b_q| / 2^d
//! l'_d2 = sum_q |kappa'^a_q - kappa'^b_q| / 2^d
//! l'_d3 = sum_f |lambda'^a_f - lambda'^b_f| / 2^d
//! l_f   = sum_{c^a in C^a, d <= D} (l'_d1 + l'_d2 + l'_d3)
//! ```
//!
//! `l_f >= 0`, smaller is more similar, `l_f(a, a) = 0`. As in the thesis the sum runs over
//! the nodes of `a`, so `l_f` is not symmetric; [`similarity_symmetric`] averages both
//! directions. Rule for a level that `a` has and `b` lacks (`b` came from a path too short
//! for that depth): each node of `a` there costs the largest difference a node can
//! contribute, `(3 dim - 2) / 2^d`, since every normalized value lies in `[0, 1]`.
//!
//! Both sides store `r_m` sorted per level, so correspondence is a two-pointer merge: the
//! comparison is `O(nodes)` and allocates nothing.

use crate::curvature_tree::CurvatureTree;
use crate::error::{ClassifyError, Result};

fn check(a: &CurvatureTree, b: &CurvatureTree, depth: usize) -> Result<()> {
    if a.dim() != b.dim() {
        return Err(ClassifyError::DimensionMismatch { left: a.dim(), right: b.dim() });
    }
    if a.config().method != b.config().method {
        return Err(ClassifyError::MethodMismatch { left: a.config().method, right: b.config().method });
    }
    let max = a.config().max_depth.min(b.config().max_depth);
    if depth == 0 || depth > max {
        return Err(ClassifyError::InvalidDepth { depth, max });
    }
    Ok(())
}

/// `l_f(a, b)` summed over the nodes of `a` down to `depth` (`1..=` both trees' `max_depth`).
pub fn similarity(a: &CurvatureTree, b: &CurvatureTree, depth: usize) -> Result<f64> {
    check(a, b, depth)?;
    Ok(similarity_unchecked(a, b, depth))
}

/// `(l_f(a, b) + l_f(b, a)) / 2`, for methods that need a symmetric dissimilarity
/// (agglomerative clustering).
pub fn similarity_symmetric(a: &CurvatureTree, b: &CurvatureTree, depth: usize) -> Result<f64> {
    check(a, b, depth)?;
    Ok(0.5 * (similarity_unchecked(a, b, depth) + similarity_unchecked(b, a, depth)))
}

fn similarity_unchecked(a: &CurvatureTree, b: &CurvatureTree, depth: usize) -> f64 {
    let stride = a.stride();
    let (ra, rb) = (a.r_mid(), b.r_mid());
    let mut total = 0.0;
    let mut weight = 1.0;
    for d in 1..=depth.min(a.levels()) {
        weight *= 0.5;
        let la = a.level_range(d);
        let lb = b.level_range(d);
        if lb.is_empty() {
            total += weight * (stride * la.len()) as f64;
            continue;
        }
        let mut j = lb.start;
        let mut level_sum = 0.0;
        for i in la {
            let r = ra[i];
            while j + 1 < lb.end && (rb[j + 1] - r).abs() < (rb[j] - r).abs() {
                j += 1;
            }
            level_sum += a.node_features(i).iter().zip(b.node_features(j)).map(|(x, y)| (x - y).abs()).sum::<f64>();
        }
        total += weight * level_sum;
    }
    total
}
