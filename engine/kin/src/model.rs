//! The immutable kinematic model: bodies, joints, sites and geoms as MuJoCo compiles them.
//!
//! Conventions follow MuJoCo's `mjModel`: body 0 is the world; bodies are numbered in
//! depth-first document order, so a parent always precedes its children; joints are numbered
//! in body order and own consecutive slices of `q` (`qpos_adr`, width 7/4/1 for
//! free/ball/hinge-slide) and of the velocity space (`dof_adr`, width 6/3/1). Quaternions are
//! (w, x, y, z) in MJCF and unit nalgebra quaternions here; all angles are radians.

use std::ops::Range;

use nalgebra::{UnitQuaternion, Vector3};

use crate::error::{KinError, Result};

/// Index of a body in [`Model::bodies`] (0 is the world).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BodyId(pub usize);
/// Index of a joint in [`Model::joints`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct JointId(pub usize);
/// Index of a site in [`Model::sites`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SiteId(pub usize);
/// Index of a geom in [`Model::geoms`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GeomId(pub usize);

/// The joint types of MJCF.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// 6 dof: `q` = (position in world, unit quaternion body-to-world); velocity = (linear in
    /// world, angular in body frame).
    Free,
    /// 3 dof: `q` = unit quaternion; angular velocity in the body frame.
    Ball,
    /// 1 dof translation along `axis`.
    Slide,
    /// 1 dof rotation about `axis` through `pos`.
    Hinge,
}

impl JointKind {
    /// Width of the joint's slice of `q`.
    pub fn nq(self) -> usize {
        match self {
            JointKind::Free => 7,
            JointKind::Ball => 4,
            JointKind::Slide | JointKind::Hinge => 1,
        }
    }
    /// Width of the joint's slice of the velocity space.
    pub fn nv(self) -> usize {
        match self {
            JointKind::Free => 6,
            JointKind::Ball => 3,
            JointKind::Slide | JointKind::Hinge => 1,
        }
    }
}

/// A rigid body and its placement in its parent.
#[derive(Debug, Clone)]
pub struct Body {
    pub name: Option<String>,
    /// Parent body (the world is its own parent).
    pub parent: BodyId,
    /// `pos_body_in_parent` at `q = qpos0`, before the body's joints act.
    pub pos: Vector3<f64>,
    /// `quat_body_to_parent` before the body's joints act.
    pub quat: UnitQuaternion<f64>,
    /// The body's joints, applied in this order.
    pub joints: Range<usize>,
    /// `mocap="true"`: fixed to the world at `pos`/`quat` here (the simulator may move it).
    pub mocap: bool,
    /// Mass in kg (explicit `<inertial>` or inferred from the geoms, as MuJoCo does).
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com_in_body: Vector3<f64>,
}

/// A joint, in its body's frame.
#[derive(Debug, Clone)]
pub struct Joint {
    pub name: Option<String>,
    pub kind: JointKind,
    pub body: BodyId,
    /// Anchor in the body frame.
    pub pos: Vector3<f64>,
    /// Unit axis in the body frame (hinge, slide).
    pub axis: Vector3<f64>,
    /// First index in `q`.
    pub qpos_adr: usize,
    /// First index in the velocity space (Jacobian column).
    pub dof_adr: usize,
    /// `(lower, upper)` in rad or m when the joint is limited (ball: `(0, max angle)`).
    pub range: Option<(f64, f64)>,
}

/// A site: a named frame on a body.
#[derive(Debug, Clone)]
pub struct Site {
    pub name: Option<String>,
    pub body: BodyId,
    pub pos: Vector3<f64>,
    pub quat: UnitQuaternion<f64>,
}

/// Geom shapes, with MuJoCo's size conventions (all half sizes; axes along local z).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Sphere { radius: f64 },
    Capsule { radius: f64, half_length: f64 },
    Cylinder { radius: f64, half_length: f64 },
    Box { half_extents: Vector3<f64> },
    Ellipsoid { radii: Vector3<f64> },
    Plane,
}

impl Shape {
    /// Human-readable name, as in MJCF `type`.
    pub fn name(&self) -> &'static str {
        match self {
            Shape::Sphere { .. } => "sphere",
            Shape::Capsule { .. } => "capsule",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Box { .. } => "box",
            Shape::Ellipsoid { .. } => "ellipsoid",
            Shape::Plane => "plane",
        }
    }
}

/// A geom: a shape fixed to a body.
#[derive(Debug, Clone)]
pub struct Geom {
    pub name: Option<String>,
    pub body: BodyId,
    pub shape: Shape,
    pub pos: Vector3<f64>,
    pub quat: UnitQuaternion<f64>,
    pub contype: u32,
    pub conaffinity: u32,
}

/// The kinematic tree loaded from MJCF. Immutable; per-configuration results live in a
/// [`crate::Workspace`].
#[derive(Debug, Clone)]
pub struct Model {
    pub name: String,
    pub bodies: Vec<Body>,
    pub joints: Vec<Joint>,
    pub sites: Vec<Site>,
    pub geoms: Vec<Geom>,
    /// Length of `q`.
    pub nq: usize,
    /// Dimension of the velocity space (Jacobian columns).
    pub nv: usize,
    /// The reference configuration (hinge/slide `ref`, free joint body pose, unit quaternions).
    pub qpos0: Vec<f64>,
    /// Total mass of each body's subtree (`subtree_mass[0]` is the whole model).
    pub(crate) subtree_mass: Vec<f64>,
    /// The velocity-space columns each body's joints own.
    pub(crate) body_dofs: Vec<Range<usize>>,
    /// One past the last body of each body's subtree (bodies are in depth-first order, so a
    /// subtree is the contiguous range `b..subtree_end[b]`).
    pub(crate) subtree_end: Vec<usize>,
    /// The geom pairs MuJoCo's collision filter tests (see [`Model::collision_pairs`]).
    pub(crate) collision_pairs: Vec<(GeomId, GeomId)>,
}

fn find<T>(items: &[T], name: &str, get: impl Fn(&T) -> Option<&str>) -> Option<usize> {
    items.iter().position(|t| get(t) == Some(name))
}

fn names<T>(items: &[T], get: impl Fn(&T) -> Option<&str>) -> String {
    let v: Vec<&str> = items.iter().filter_map(get).collect();
    v.join(", ")
}

impl Model {
    /// The body named `name`.
    pub fn body_id(&self, name: &str) -> Result<BodyId> {
        find(&self.bodies, name, |b| b.name.as_deref())
            .map(BodyId)
            .ok_or_else(|| KinError::UnknownBody { name: name.to_string(), available: names(&self.bodies, |b| b.name.as_deref()) })
    }
    /// The joint named `name`.
    pub fn joint_id(&self, name: &str) -> Result<JointId> {
        find(&self.joints, name, |j| j.name.as_deref())
            .map(JointId)
            .ok_or_else(|| KinError::UnknownJoint { name: name.to_string(), available: names(&self.joints, |j| j.name.as_deref()) })
    }
    /// The site named `name`.
    pub fn site_id(&self, name: &str) -> Result<SiteId> {
        find(&self.sites, name, |s| s.name.as_deref())
            .map(SiteId)
            .ok_or_else(|| KinError::UnknownSite { name: name.to_string(), available: names(&self.sites, |s| s.name.as_deref()) })
    }
    /// The geom named `name`.
    pub fn geom_id(&self, name: &str) -> Result<GeomId> {
        find(&self.geoms, name, |g| g.name.as_deref())
            .map(GeomId)
            .ok_or_else(|| KinError::UnknownGeom { name: name.to_string(), available: names(&self.geoms, |g| g.name.as_deref()) })
    }

    /// Joint limits of the limited hinge and slide joints: `(joint, lower, upper)`.
    pub fn joint_limits(&self) -> impl Iterator<Item = (JointId, f64, f64)> + '_ {
        self.joints.iter().enumerate().filter_map(|(i, j)| match (j.kind, j.range) {
            (JointKind::Hinge | JointKind::Slide, Some((lo, hi))) => Some((JointId(i), lo, hi)),
            _ => None,
        })
    }

    /// The geom pairs MuJoCo's collision filter would test (contype/conaffinity, weld bodies,
    /// parent-child filter, `<exclude>`, `<pair>`), sorted: the candidates for self-collision
    /// and obstacle distances with [`crate::GeomShapes::distance`].
    pub fn collision_pairs(&self) -> &[(GeomId, GeomId)] {
        &self.collision_pairs
    }

    /// Total mass of the model in kg.
    pub fn total_mass(&self) -> f64 {
        self.subtree_mass[0]
    }

    /// Mass in kg of body `b` and all its descendants.
    pub fn subtree_mass(&self, b: BodyId) -> f64 {
        self.subtree_mass[b.0]
    }

    /// The columns of the velocity space (Jacobians) that body `b`'s own joints drive.
    pub fn body_dofs(&self, b: BodyId) -> Range<usize> {
        self.body_dofs[b.0].clone()
    }

    /// The bodies of the subtree rooted at `b` (`b` first; depth-first order).
    pub fn subtree(&self, b: BodyId) -> impl Iterator<Item = BodyId> {
        (b.0..self.subtree_end[b.0]).map(BodyId)
    }

    /// True when `ancestor` is `body` or lies on its path to the world.
    pub fn is_ancestor(&self, ancestor: BodyId, body: BodyId) -> bool {
        let mut b = body.0;
        loop {
            if b == ancestor.0 {
                return true;
            }
            if b == 0 {
                return false;
            }
            b = self.bodies[b].parent.0;
        }
    }
}
