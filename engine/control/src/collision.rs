//! Self- and obstacle-collision avoidance as an IK priority level (thesis Sec. 3.4.1): for
//! every pair of sphere / capsule geoms closer than the activation distance `d_act`, one row
//!
//! ```text
//! n^T (J_a(p_a) - J_b(p_b)) dq = gain (d_act - d)        (pushes the pair apart)
//! ```
//!
//! with `p_a`, `p_b` the closest points of the two core segments, `n = (p_a - p_b) / |p_a - p_b|`
//! and `d` the surface distance (segment distance minus both radii). Pairs farther than
//! `d_act` give a zero row (no constraint). Reading: the thesis' collision task keeps a
//! distance by a repulsive velocity inside an activation zone; we use the linear ramp above.

use crate::error::{ControlError, Result};
use mimic_kin::{GeomId, Model, Shape, Workspace};
use nalgebra::{Matrix3xX, Point3, Vector3};

/// The pairs and gains of a collision level.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionAvoidance {
    pub pairs: Vec<(GeomId, GeomId)>,
    /// Activation distance (m) between the surfaces.
    pub d_act: f64,
    /// Gain (1/step) of the ramp `gain (d_act - d)`.
    pub gain: f64,
}

/// Closest points `(c1, c2)` of segments `[p1, q1]`, `[p2, q2]` (Ericson, Sec. 5.1.9): the
/// kinematics crate's, which its capsule distances use too.
pub use mimic_kin::segment_closest_points as closest_points;

/// Core segment `(start, end, radius)` of a sphere or capsule geom in world coordinates.
pub fn core_segment(model: &Model, ws: &Workspace, g: GeomId) -> Result<(Vector3<f64>, Vector3<f64>, f64)> {
    let geom = model.geoms.get(g.0).ok_or_else(|| ControlError::Parameter(format!("geom id {} out of range", g.0)))?;
    let (radius, half) = match geom.shape {
        Shape::Sphere { radius } => (radius, 0.0),
        Shape::Capsule { radius, half_length } => (radius, half_length),
        _ => {
            return Err(ControlError::Parameter(format!(
                "collision avoidance needs sphere or capsule geoms; geom {} ({:?}) is not",
                g.0, geom.name
            )));
        }
    };
    let pose = ws.geom_pose(model, g);
    let h = Vector3::new(0.0, 0.0, half);
    Ok(((pose * Point3::from(-h)).coords, (pose * Point3::from(h)).coords, radius))
}

impl CollisionAvoidance {
    /// Checks the pairs (sphere / capsule geoms of `model`) and the gains.
    pub fn validate(&self, model: &Model) -> Result<()> {
        if self.pairs.is_empty() {
            return Err(ControlError::Parameter("collision level without pairs".into()));
        }
        if !(self.d_act > 0.0 && self.d_act.is_finite() && self.gain.is_finite() && self.gain > 0.0) {
            return Err(ControlError::Parameter("collision avoidance needs d_act > 0 and gain > 0".into()));
        }
        let ws = model.workspace();
        for &(a, b) in &self.pairs {
            core_segment(model, &ws, a)?;
            core_segment(model, &ws, b)?;
        }
        Ok(())
    }

    /// Surface distance of pair `i` at `ws`.
    pub fn distance(&self, model: &Model, ws: &Workspace, i: usize) -> Result<f64> {
        let (a, b) = self.pairs[i];
        let (pa, qa, ra) = core_segment(model, ws, a)?;
        let (pb, qb, rb) = core_segment(model, ws, b)?;
        let (ca, cb) = closest_points(&pa, &qa, &pb, &qb);
        Ok((ca - cb).norm() - ra - rb)
    }

    /// Row `i` of the level (`jrow`, nv values) and its desired velocity; zero row when the
    /// pair is farther than `d_act`. `jp*`, `jr` are scratch (3 x nv). No allocation.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn row(
        &self,
        model: &Model,
        ws: &Workspace,
        i: usize,
        jpa: &mut Matrix3xX<f64>,
        jpb: &mut Matrix3xX<f64>,
        jr: &mut Matrix3xX<f64>,
        jrow: &mut [f64],
    ) -> Result<(f64, f64)> {
        let (a, b) = self.pairs[i];
        let (pa, qa, ra) = core_segment(model, ws, a)?;
        let (pb, qb, rb) = core_segment(model, ws, b)?;
        let (ca, cb) = closest_points(&pa, &qa, &pb, &qb);
        let dv = ca - cb;
        let dist = dv.norm();
        let d = dist - ra - rb;
        jrow.fill(0.0);
        if d >= self.d_act || dist < 1e-12 {
            return Ok((d, 0.0));
        }
        let n = dv / dist;
        model.point_jacobian(ws, model.geoms[a.0].body, &ca, jpa, jr)?;
        model.point_jacobian(ws, model.geoms[b.0].body, &cb, jpb, jr)?;
        for c in 0..jrow.len() {
            jrow[c] = n.x * (jpa[(0, c)] - jpb[(0, c)]) + n.y * (jpa[(1, c)] - jpb[(1, c)]) + n.z * (jpa[(2, c)] - jpb[(2, c)]);
        }
        Ok((d, self.gain * (self.d_act - d)))
    }
}
