//! Exact segment-wise collision checks with parry3d-f64: the independent reference used to
//! certify returned trajectories ("no returned trajectory intersects an obstacle").
//!
//! The planners test segments with the crate's own closed-form distances
//! ([`crate::Obstacle::segment_distance`]); this module rebuilds every obstacle as a parry
//! shape and measures each straight segment of a path against it with parry's GJK
//! (`query::distance` between a `Segment` and the shape), so a bug in one implementation is
//! caught by the other. Checking the segment as a solid is exact: it covers every point of the
//! piecewise-linear path, i.e. any resolution finer than the sampling.
//!
//! 2D obstacles are lifted to the plane `z = 0` (a box gets half height 1, spheres and
//! capsules stay round): their cross-section with the plane is the 2D shape, and so is the
//! distance to a segment in the plane.

use parry3d_f64::glamx::DVec3;
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Segment, SharedShape};

use crate::error::{PlanError, Result};
use crate::obstacle::Obstacle;

/// Obstacles as parry shapes with their poses.
#[derive(Clone)]
pub struct ParryScene {
    m: usize,
    shapes: Vec<(Pose, SharedShape)>,
}

impl std::fmt::Debug for ParryScene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ParryScene").field("m", &self.m).field("shapes", &self.shapes.len()).finish()
    }
}

fn v3(p: &[f64]) -> DVec3 {
    DVec3::new(p[0], p[1], if p.len() > 2 { p[2] } else { 0.0 })
}

/// One violation found by [`ParryScene::first_violation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// Segment `seg -> seg + 1` of the path.
    pub segment: usize,
    /// Obstacle index.
    pub obstacle: usize,
    /// parry's distance (0 when touching or overlapping).
    pub distance: f64,
}

impl ParryScene {
    /// Converts obstacles of dimension `m` (2 or 3).
    pub fn new(obstacles: &[Obstacle], m: usize) -> Result<Self> {
        let mut shapes = Vec::with_capacity(obstacles.len());
        for o in obstacles {
            if o.dim() != m {
                return Err(PlanError::DimensionMismatch { expected: m, got: o.dim() });
            }
            shapes.push(match o {
                Obstacle::Sphere { c, r } => (Pose::from_translation(v3(c)), SharedShape::new(Ball::new(*r))),
                Obstacle::Box { c, h } => {
                    let hz = if m == 3 { h[2] } else { 1.0 };
                    (Pose::from_translation(v3(c)), SharedShape::new(Cuboid::new(DVec3::new(h[0], h[1], hz))))
                }
                Obstacle::Capsule { a, b, r } => (Pose::identity(), SharedShape::new(Capsule::new(v3(a), v3(b), *r))),
                Obstacle::ConvexMesh(mesh) => (Pose::from_translation(v3(&mesh.offset)), SharedShape::new((*mesh.shape).clone())),
            });
        }
        Ok(Self { m, shapes })
    }

    /// Distance (0 if touching or overlapping) of the segment `p q` to obstacle `k`.
    pub fn segment_distance(&self, k: usize, p: &[f64], q: &[f64]) -> f64 {
        let seg = Segment::new(v3(p), v3(q));
        let (pose, shape) = &self.shapes[k];
        query::distance(&Pose::identity(), &seg, pose, shape.as_ref()).map(|d| d.distance).unwrap_or(0.0)
    }

    /// Smallest distance of the polyline `path (k, m)` to any obstacle (`inf` without any).
    pub fn clearance(&self, path: &[f64]) -> f64 {
        let m = self.m;
        let mut best = f64::INFINITY;
        for w in 0..path.len() / m - 1 {
            let (p, q) = (&path[w * m..(w + 1) * m], &path[(w + 1) * m..(w + 2) * m]);
            for k in 0..self.shapes.len() {
                best = best.min(self.segment_distance(k, p, q));
            }
        }
        best
    }

    /// The first segment of `path (k, m)` closer than `margin` to an obstacle (touching counts
    /// for `margin = 0`), or `None` if the whole polyline is clear.
    pub fn first_violation(&self, path: &[f64], margin: f64) -> Option<Violation> {
        let m = self.m;
        for w in 0..path.len() / m - 1 {
            let (p, q) = (&path[w * m..(w + 1) * m], &path[(w + 1) * m..(w + 2) * m]);
            for k in 0..self.shapes.len() {
                let d = self.segment_distance(k, p, q);
                if d <= margin {
                    return Some(Violation { segment: w, obstacle: k, distance: d });
                }
            }
        }
        None
    }
}
