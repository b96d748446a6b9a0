//! Strengths `kappa_i` from the spatial variance of demonstrations (thesis Sec. 3.9.2):
//! `kappa_i ~ 1 / sqrt(det Sigma_i)`.
//!
//! The proportionality constant is fixed by `kappa_max`: the segment with the smallest
//! `det Sigma` gets `kappa_max`, the others `kappa_max sqrt(det Sigma_min / det Sigma_i)`,
//! clamped below at `kappa_min` (free-space parts of a demonstration can have variances so
//! large that the orthogonal system would vanish). `Sigma_i` of segment `i` is the mean of
//! the covariances at its two sampling points.

use super::error::{PlError, Result, check_finite};
use nalgebra::DMatrix;

/// Strengths for `n - 1` segments from `n` covariances `(n, m, m)` (row-major blocks).
///
/// Errors: wrong lengths, non-finite entries, `0 < kappa_min <= kappa_max` violated, and a
/// covariance that is not positive definite (`det <= 0`).
pub fn kappa_from_covariances(covs: &[f64], m: usize, kappa_min: f64, kappa_max: f64) -> Result<Vec<f64>> {
    if m == 0 {
        return Err(PlError::ZeroDimension);
    }
    let block = m * m;
    if !covs.len().is_multiple_of(block) {
        return Err(PlError::Length { what: "covariances", expected: (covs.len() / block) * block, got: covs.len() });
    }
    let n = covs.len() / block;
    if n < 2 {
        return Err(PlError::TooFewPoints(n));
    }
    check_finite("covariances", covs)?;
    if !(kappa_min.is_finite() && kappa_min > 0.0) {
        return Err(PlError::Parameter { what: "kappa_min", value: kappa_min, reason: "must be finite and > 0" });
    }
    if !(kappa_max.is_finite() && kappa_max >= kappa_min) {
        return Err(PlError::Parameter { what: "kappa_max", value: kappa_max, reason: "must be finite and >= kappa_min" });
    }
    let mut root_det = Vec::with_capacity(n - 1);
    for i in 0..n - 1 {
        let s = DMatrix::from_fn(m, m, |r, c| 0.5 * (covs[i * block + r * m + c] + covs[(i + 1) * block + r * m + c]));
        let det = s.determinant();
        if det.is_nan() || det <= 0.0 {
            return Err(PlError::Strength { index: i, value: det });
        }
        root_det.push(det.sqrt());
    }
    let min = root_det.iter().cloned().fold(f64::INFINITY, f64::min);
    Ok(root_det.iter().map(|r| (kappa_max * min / r).max(kappa_min)).collect())
}
