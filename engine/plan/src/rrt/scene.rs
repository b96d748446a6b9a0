//! The planning scene: obstacles, a sampling box and a clearance margin, and the
//! `CollisionFree` test of Alg. 1-6 on straight tree segments.

use crate::error::{PlanError, Result};
use crate::obstacle::Obstacle;

/// Obstacles inside an axis-aligned sampling box `[lo, hi]` (2D or 3D).
#[derive(Debug, Clone)]
pub struct Scene {
    obstacles: Vec<Obstacle>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    margin: f64,
}

impl Scene {
    /// Validates the box (finite, `lo < hi` per axis), the margin (finite, `>= 0`) and the
    /// obstacles' dimension.
    pub fn new(obstacles: Vec<Obstacle>, lo: &[f64], hi: &[f64], margin: f64) -> Result<Self> {
        let m = lo.len();
        if m != 2 && m != 3 {
            return Err(PlanError::DimensionMismatch { expected: 3, got: m });
        }
        if hi.len() != m {
            return Err(PlanError::DimensionMismatch { expected: m, got: hi.len() });
        }
        for k in 0..m {
            if !(lo[k].is_finite() && hi[k].is_finite() && lo[k] < hi[k]) {
                return Err(PlanError::InvalidParameter {
                    name: "bounds",
                    value: hi[k] - lo[k],
                    reason: "the sampling box needs finite lo < hi on every axis",
                });
            }
        }
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(PlanError::InvalidParameter { name: "margin", value: margin, reason: "must be finite and >= 0" });
        }
        if let Some(o) = obstacles.iter().find(|o| o.dim() != m) {
            return Err(PlanError::DimensionMismatch { expected: m, got: o.dim() });
        }
        Ok(Self { obstacles, lo: lo.to_vec(), hi: hi.to_vec(), margin })
    }

    /// Dimension `m`.
    pub fn dim(&self) -> usize {
        self.lo.len()
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Lower corner of the sampling box.
    pub fn lo(&self) -> &[f64] {
        &self.lo
    }

    /// Upper corner of the sampling box.
    pub fn hi(&self) -> &[f64] {
        &self.hi
    }

    /// Required clearance.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// True when `p` is finite, inside the box and at least `margin` from every obstacle.
    pub fn point_free(&self, p: &[f64]) -> bool {
        (0..p.len()).all(|k| p[k].is_finite() && p[k] >= self.lo[k] && p[k] <= self.hi[k])
            && self.obstacles.iter().all(|o| o.distance(p) >= self.margin)
    }

    /// `CollisionFree(p, q)`: the whole straight segment (not samples of it) keeps `margin`
    /// from every obstacle (closed-form or convex-minimum segment distance), and both ends lie
    /// in the box (so does the segment, the box being convex).
    pub fn segment_free(&self, p: &[f64], q: &[f64]) -> bool {
        let m = p.len();
        for k in 0..m {
            if !(p[k].is_finite() && q[k].is_finite()) || p[k] < self.lo[k] || p[k] > self.hi[k] || q[k] < self.lo[k] || q[k] > self.hi[k] {
                return false;
            }
        }
        self.obstacles.iter().all(|o| o.segment_distance(p, q).0 >= self.margin)
    }

    /// Checks that a fixed point (start or goal) is usable; the error names it.
    pub fn check_endpoint(&self, which: &'static str, p: &[f64]) -> Result<()> {
        if p.len() != self.dim() {
            return Err(PlanError::DimensionMismatch { expected: self.dim(), got: p.len() });
        }
        if p.iter().any(|x| !x.is_finite()) {
            return Err(PlanError::InvalidParameter { name: which, value: f64::NAN, reason: "the point is not finite" });
        }
        let d = self.obstacles.iter().map(|o| o.distance(p)).fold(f64::INFINITY, f64::min);
        if d < self.margin {
            return Err(PlanError::EndpointInCollision { which, distance: d });
        }
        if !self.point_free(p) {
            return Err(PlanError::InvalidParameter { name: which, value: p[0], reason: "the point lies outside the sampling box" });
        }
        Ok(())
    }
}
