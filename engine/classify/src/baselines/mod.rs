//! Learning-free baselines with the same calling convention as the curvature tree:
//! dynamic time warping with a window, LCSS after Vlachos et al. and the discrete Fréchet
//! distance of Eiter and Mannila. Each takes two [`PathView`]s of equal dimension (any
//! lengths) and a [`Scratch`] that is sized once and reused, so a comparison allocates
//! nothing once the scratch has grown to the longest path.
//!
//! All three compare raw coordinates and so, unlike `l_f`, depend on the pose and scale of
//! the paths; [`center_and_scale`] removes translation and scale (not rotation) and is
//! what the evaluation harness applies before them.

mod dtw;
mod frechet;
mod lcss;

pub use dtw::dtw;
pub use frechet::discrete_frechet;
pub use lcss::{lcss_distance, lcss_length};

use crate::error::{ClassifyError, Result};
use crate::path::{Path, PathView};

/// Two dynamic-programming rows, reused across comparisons.
#[derive(Debug, Clone, Default)]
pub struct Scratch {
    pub(crate) prev: Vec<f64>,
    pub(crate) curr: Vec<f64>,
}

impl Scratch {
    /// Scratch for paths of up to `max_points` points (it grows if a longer one comes).
    pub fn with_capacity(max_points: usize) -> Self {
        Self { prev: Vec::with_capacity(max_points + 1), curr: Vec::with_capacity(max_points + 1) }
    }

    /// Resets both rows to `len` copies of `fill`.
    pub(crate) fn reset(&mut self, len: usize, fill: f64) {
        self.prev.clear();
        self.prev.resize(len, fill);
        self.curr.clear();
        self.curr.resize(len, fill);
    }
}

pub(crate) fn check_pair(a: PathView<'_>, b: PathView<'_>) -> Result<()> {
    if a.dim() != b.dim() {
        return Err(ClassifyError::DimensionMismatch { left: a.dim(), right: b.dim() });
    }
    for p in [a, b] {
        if p.n_points() == 0 {
            return Err(ClassifyError::TooFewPoints { n_points: 0, needed: 1 });
        }
    }
    Ok(())
}

#[inline]
pub(crate) fn euclidean(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// Translates `path` to its centroid and divides by the RMS distance to it:
/// `p'_k = (p_k - mean) / sqrt(mean_k ||p_k - mean||^2)`.
///
/// Fails with [`ClassifyError::ZeroExtent`] when all points coincide.
pub fn center_and_scale(path: PathView<'_>) -> Result<Path> {
    let (n, d) = (path.n_points(), path.dim());
    if n == 0 {
        return Err(ClassifyError::TooFewPoints { n_points: 0, needed: 1 });
    }
    if (1..n).all(|k| path.point(k) == path.point(0)) {
        return Err(ClassifyError::ZeroExtent { n_points: n });
    }
    let mut mean = vec![0.0; d];
    for k in 0..n {
        mean.iter_mut().zip(path.point(k)).for_each(|(m, x)| *m += x / n as f64);
    }
    let rms = ((0..n).map(|k| path.point(k).iter().zip(&mean).map(|(x, m)| (x - m).powi(2)).sum::<f64>()).sum::<f64>() / n as f64).sqrt();
    let data = (0..n).flat_map(|k| path.point(k).iter().zip(&mean).map(|(x, m)| (x - m) / rms).collect::<Vec<_>>()).collect();
    Path::new(data, d)
}
