//! All-pairs distance matrices and 1-NN leave-one-out accuracy.

use crate::baselines::Scratch;
use crate::error::{ClassifyError, Result};
use crate::measure::Measure;
use crate::path::Path;
use std::time::{Duration, Instant};

/// An `n x n` row-major matrix of `distance(item_i, item_j)` and how long it took.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMatrix {
    /// Number of items `n`.
    pub n: usize,
    /// `values[i * n + j] = distance(i, j)`.
    pub values: Vec<f64>,
    /// Time of the per-trajectory preparation (tree construction, normalization).
    pub prepare_time: Duration,
    /// Time of all `n^2` comparisons together (the thesis' "time in s" column); the fastest
    /// of the repeats when computed with [`DistanceMatrix::compute_best_of`].
    pub compare_time: Duration,
}

impl DistanceMatrix {
    /// Prepares every path once, then compares all `n^2` ordered pairs (the thesis counts
    /// `(32 x 5)^2` combinations), timing the two phases separately.
    pub fn compute<M: Measure>(measure: &M, paths: &[Path]) -> Result<Self> {
        Self::compute_best_of(measure, paths, 1)
    }

    /// As [`Self::compute`], but runs the all-pairs loop `repeats` times (at least once)
    /// and keeps the fastest time: on a shared machine a sub-millisecond loop is easily
    /// inflated by one preemption.
    pub fn compute_best_of<M: Measure>(measure: &M, paths: &[Path], repeats: usize) -> Result<Self> {
        let t0 = Instant::now();
        let prepared = paths.iter().map(|p| measure.prepare(p.view())).collect::<Result<Vec<_>>>()?;
        let prepare_time = t0.elapsed();
        let n = paths.len();
        let max_len = paths.iter().map(Path::n_points).max().unwrap_or(0);
        let mut scratch = Scratch::with_capacity(max_len);
        let mut values = vec![0.0; n * n];
        let mut compare_time = Duration::MAX;
        for _ in 0..repeats.max(1) {
            let t1 = Instant::now();
            for i in 0..n {
                for j in 0..n {
                    values[i * n + j] = measure.distance(&prepared[i], &prepared[j], &mut scratch)?;
                }
            }
            compare_time = compare_time.min(t1.elapsed());
        }
        Ok(Self { n, values, prepare_time, compare_time })
    }

    /// `distance(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.n + j]
    }

    /// Mean time of one 1:1 comparison: `compare_time / n^2`.
    pub fn time_per_comparison(&self) -> Duration {
        self.compare_time.div_f64((self.n * self.n).max(1) as f64)
    }
}

/// Share of items whose nearest other item (smallest `distance(i, j)`, `j != i`, first on
/// ties) carries the same label: 1-NN leave-one-out accuracy in `[0, 1]`.
///
/// Fails with [`ClassifyError::LengthMismatch`] unless there is one label per item.
pub fn one_nn_accuracy(matrix: &DistanceMatrix, labels: &[usize]) -> Result<f64> {
    check_labels(matrix, labels)?;
    let n = matrix.n;
    let correct = (0..n)
        .filter(|&i| {
            let nearest = (0..n).filter(|&j| j != i).min_by(|&a, &b| matrix.get(i, a).total_cmp(&matrix.get(i, b)));
            nearest.is_some_and(|j| labels[j] == labels[i])
        })
        .count();
    Ok(correct as f64 / n.max(1) as f64)
}

pub(crate) fn check_labels(matrix: &DistanceMatrix, labels: &[usize]) -> Result<()> {
    if matrix.values.len() != matrix.n * matrix.n {
        return Err(ClassifyError::LengthMismatch { what: "distance matrix", len: matrix.values.len(), expected: matrix.n * matrix.n });
    }
    if labels.len() != matrix.n {
        return Err(ClassifyError::LengthMismatch { what: "labels", len: labels.len(), expected: matrix.n });
    }
    Ok(())
}
