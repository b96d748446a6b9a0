//! Geom shapes as parry3d-f64 shapes, their world poses, and distances between geoms
//! (self-collision and obstacle checks).
//!
//! MuJoCo capsules and cylinders lie along local z; parry's cylinder lies along y, so it is
//! turned by +90 degrees about x (`R_x(90) e_y = e_z`). Distances are between the solid
//! shapes: 0 when they touch or overlap. Sphere and capsule pairs (the usual self-collision
//! primitives) are computed in closed form from segment distances (exact to rounding); pairs
//! with a box or cylinder go through parry's GJK (agrees with MuJoCo to about 1e-5 m).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::glamx::{DQuat, DVec3};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};

use crate::error::{KinError, Result};
use crate::kinematics::Workspace;
use crate::model::{GeomId, Model, Shape};
use crate::segment::segment_segment_distance;

/// A geom ready for parry queries: the shape and `transform_shape_to_geom`.
#[derive(Clone)]
pub struct CollisionShape {
    pub shape: SharedShape,
    /// Extra rotation from parry's shape frame to the MuJoCo geom frame.
    pub quat_shape_to_geom: UnitQuaternion<f64>,
}

impl std::fmt::Debug for CollisionShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionShape").field("shape", &self.shape.shape_type()).finish()
    }
}

/// The parry shape of a geom (planes and ellipsoids have none: `NoDistanceShape`).
pub fn collision_shape(model: &Model, g: GeomId) -> Result<CollisionShape> {
    let geom = &model.geoms[g.0];
    let identity = UnitQuaternion::identity();
    Ok(match geom.shape {
        Shape::Sphere { radius } => CollisionShape { shape: SharedShape::new(Ball::new(radius)), quat_shape_to_geom: identity },
        Shape::Capsule { radius, half_length } => {
            CollisionShape { shape: SharedShape::new(Capsule::new_z(half_length, radius)), quat_shape_to_geom: identity }
        }
        Shape::Cylinder { radius, half_length } => CollisionShape {
            shape: SharedShape::new(Cylinder::new(half_length, radius)),
            quat_shape_to_geom: UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        },
        Shape::Box { half_extents: h } => {
            CollisionShape { shape: SharedShape::new(Cuboid::new(DVec3::new(h.x, h.y, h.z))), quat_shape_to_geom: identity }
        }
        Shape::Ellipsoid { .. } | Shape::Plane => return Err(no_shape(model, g)),
    })
}

fn no_shape(model: &Model, g: GeomId) -> KinError {
    let geom = &model.geoms[g.0];
    KinError::NoDistanceShape { name: geom.name.clone().unwrap_or_else(|| format!("#{}", g.0)), shape: geom.shape.name() }
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(DVec3::new(t.x, t.y, t.z), DQuat::from_xyzw(q.i, q.j, q.k, q.w))
}

impl Workspace {
    /// `transform_geom_to_world` of geom `g` (MuJoCo `geom_xpos`, `geom_xmat`).
    pub fn geom_pose(&self, model: &Model, g: GeomId) -> Isometry3<f64> {
        let geom = &model.geoms[g.0];
        self.body_pose(geom.body) * Isometry3::from_parts(Translation3::from(geom.pos), geom.quat)
    }
}

/// Every geom's parry shape, built once; geoms without one are `None`.
#[derive(Debug, Clone)]
pub struct GeomShapes {
    shapes: Vec<Option<CollisionShape>>,
}

impl GeomShapes {
    /// Builds the shapes of all geoms of `model`.
    pub fn new(model: &Model) -> GeomShapes {
        GeomShapes { shapes: (0..model.geoms.len()).map(|g| collision_shape(model, GeomId(g)).ok()).collect() }
    }

    /// Distance in m between geoms `a` and `b` at the configuration in `ws` (0 if they touch).
    pub fn distance(&self, model: &Model, ws: &Workspace, a: GeomId, b: GeomId) -> Result<f64> {
        if let (Some(ca), Some(cb)) = (core_segment(model, ws, a), core_segment(model, ws, b)) {
            let d = segment_segment_distance(&ca.0, &ca.1, &cb.0, &cb.1) - ca.2 - cb.2;
            return Ok(d.max(0.0));
        }
        let sa = self.get(model, a)?;
        let sb = self.get(model, b)?;
        let pa = to_pose(&(ws.geom_pose(model, a) * sa.quat_shape_to_geom));
        let pb = to_pose(&(ws.geom_pose(model, b) * sb.quat_shape_to_geom));
        let d = query::distance(&pa, sa.shape.as_ref(), &pb, sb.shape.as_ref())
            .expect("parry supports distances between balls, capsules, cylinders and cuboids");
        Ok(d.distance)
    }

    fn get(&self, model: &Model, g: GeomId) -> Result<&CollisionShape> {
        self.shapes[g.0].as_ref().ok_or_else(|| no_shape(model, g))
    }
}

/// A sphere or capsule as (segment start, segment end, radius) in world coordinates.
fn core_segment(model: &Model, ws: &Workspace, g: GeomId) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
    let (radius, half_length) = match model.geoms[g.0].shape {
        Shape::Sphere { radius } => (radius, 0.0),
        Shape::Capsule { radius, half_length } => (radius, half_length),
        _ => return None,
    };
    let pose = ws.geom_pose(model, g);
    let h = Vector3::new(0.0, 0.0, half_length);
    Some((pose * nalgebra::Point3::from(-h), pose * nalgebra::Point3::from(h), radius)).map(|(p, q, r)| (p.coords, q.coords, r))
}
