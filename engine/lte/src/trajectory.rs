//! The trajectory type: `n` sampling points in `m` dimensions with timestamps.

use crate::error::{LteError, Result, check_finite};
use std::sync::Arc;

/// A discretized trajectory `P = [p_1, .., p_n]^T in R^{n x m}` with timestamps `t_i`
/// (thesis Sec. 2.4). Points are stored row-major: point `i`, dimension `d` at `points[i * m + d]`.
///
/// The buffers are immutable and shared: cloning a trajectory (every solver keeps its
/// reference) and deriving a solution with the same timestamps copy no samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    points: Arc<Vec<f64>>,
    times: Arc<Vec<f64>>,
    m: usize,
}

impl Trajectory {
    /// Builds a trajectory from row-major points `(n, m)` and timestamps `(n,)`.
    ///
    /// Errors: `InvalidDimension` for `m == 0`, `ShapeMismatch` when the lengths disagree,
    /// `NonFinite` for NaN/inf, `NonIncreasingTime` when timestamps do not increase strictly.
    pub fn new(points_nxm: Vec<f64>, times_n: Vec<f64>, m: usize) -> Result<Self> {
        if m == 0 {
            return Err(LteError::InvalidDimension { m });
        }
        if points_nxm.len() != times_n.len() * m {
            return Err(LteError::ShapeMismatch { what: "points (n x m, row-major)", expected: times_n.len() * m, got: points_nxm.len() });
        }
        check_finite("points", &points_nxm, m)?;
        check_finite("timestamps", &times_n, 1)?;
        for i in 1..times_n.len() {
            if times_n[i] <= times_n[i - 1] {
                return Err(LteError::NonIncreasingTime { index: i, previous: times_n[i - 1], current: times_n[i] });
            }
        }
        Ok(Self { points: Arc::new(points_nxm), times: Arc::new(times_n), m })
    }

    /// Builds a trajectory with equitemporal timestamps `t_i = i * dt`.
    pub fn equitemporal(points_nxm: Vec<f64>, m: usize, dt: f64) -> Result<Self> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(LteError::InvalidParameter { what: "dt", value: dt, expected: "a finite time step > 0" });
        }
        if m == 0 {
            return Err(LteError::InvalidDimension { m });
        }
        if !points_nxm.len().is_multiple_of(m) {
            return Err(LteError::ShapeMismatch {
                what: "points (n x m, row-major)",
                expected: points_nxm.len() / m * m,
                got: points_nxm.len(),
            });
        }
        check_finite("points", &points_nxm, m)?;
        // i * dt is finite and strictly increasing for finite dt > 0 (checked above) as long
        // as n * dt does not overflow, which the check below catches.
        let n = points_nxm.len() / m;
        let times: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        if n > 0 && !times[n - 1].is_finite() {
            return Err(LteError::InvalidParameter { what: "dt", value: dt, expected: "a time step with (n - 1) dt finite" });
        }
        Ok(Self { points: Arc::new(points_nxm), times: Arc::new(times), m })
    }

    /// Number of sampling points `n`.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// True when the trajectory has no sampling point.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Dimension `m`.
    pub fn dim(&self) -> usize {
        self.m
    }

    /// Row-major points `(n, m)`.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Timestamps `(n,)`.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Point `i` as a slice of length `m`.
    ///
    /// # Panics
    /// If `i >= n`, like slice indexing; use [`Trajectory::get`] for a checked access.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.m..(i + 1) * self.m]
    }

    /// Point `i`, or `IndexOutOfRange`.
    pub fn get(&self, i: usize) -> Result<&[f64]> {
        if i < self.len() {
            Ok(self.point(i))
        } else {
            Err(LteError::IndexOutOfRange { what: "sampling point", index: i, len: self.len() })
        }
    }

    /// Consumes the trajectory and returns `(points_nxm, times_n)` (copied only if another
    /// clone still shares them).
    pub fn into_parts(self) -> (Vec<f64>, Vec<f64>) {
        let own = |v: Arc<Vec<f64>>| Arc::try_unwrap(v).unwrap_or_else(|shared| (*shared).clone());
        (own(self.points), own(self.times))
    }

    /// Makes `self` a copy of `other` (shares its buffers).
    pub(crate) fn assign_from(&mut self, other: &Trajectory) {
        self.clone_from(other);
    }

    /// A copy with the same timestamps and new row-major points (unchecked shape: internal).
    pub(crate) fn with_points(&self, points_nxm: Vec<f64>) -> Self {
        debug_assert_eq!(points_nxm.len(), self.points.len());
        Self { points: Arc::new(points_nxm), times: Arc::clone(&self.times), m: self.m }
    }

    /// Euclidean distance between points `i` and `j` (panics like [`Trajectory::point`]).
    pub fn distance(&self, i: usize, j: usize) -> f64 {
        dist(self.point(i), self.point(j))
    }
}

/// Euclidean distance of two equally long slices.
pub(crate) fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}
