//! Forward kinematics into a preallocated [`Workspace`], exactly as MuJoCo's `mj_kinematics`
//! and the centre-of-mass part of `mj_comPos`.
//!
//! For body `b` with parent `p` (world: identity):
//! `pos_b = pos_p + R_p pos_b^0`, `quat_b = quat_p quat_b^0`, then each joint `j` of `b` in turn
//! with `anchor_j = pos_b + R(quat_b) pos_j`, `axis_j = R(quat_b) axis_j^0`:
//! slide: `pos_b += axis_j (q_j - q0_j)`; hinge: `quat_b = quat_b * exp(axis_j^0 (q_j - q0_j)/2)`;
//! ball: `quat_b = quat_b * q_j`; both then `pos_b = anchor_j - R(quat_b) pos_j`;
//! free: `pos_b, quat_b = q_j` (position, normalized quaternion).
//! Centre of mass: `com_b = pos_b + R_b c_b`; subtree centre
//! `c_S = sum_{i in S} m_i com_i / sum_{i in S} m_i` (the body's own `com_b` when massless).

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{KinError, Result};
use crate::model::{BodyId, JointKind, Model, SiteId};

/// Below this subtree mass a subtree's centre is its root body's own centre (MuJoCo's mjMINVAL).
const MIN_MASS: f64 = 1e-15;

/// Per-configuration results, sized once for one model. [`Model::forward`] fills it without
/// allocating; the Jacobian functions read it.
#[derive(Debug, Clone)]
pub struct Workspace {
    nq: usize,
    pub(crate) pos_body_in_world: Vec<Vector3<f64>>,
    pub(crate) quat_body_to_world: Vec<UnitQuaternion<f64>>,
    pub(crate) rot_body_to_world: Vec<Matrix3<f64>>,
    pub(crate) com_body_in_world: Vec<Vector3<f64>>,
    pub(crate) subtree_com_in_world: Vec<Vector3<f64>>,
    pub(crate) anchor_joint_in_world: Vec<Vector3<f64>>,
    pub(crate) axis_joint_in_world: Vec<Vector3<f64>>,
    pub(crate) pos_site_in_world: Vec<Vector3<f64>>,
    pub(crate) quat_site_to_world: Vec<UnitQuaternion<f64>>,
}

impl Workspace {
    /// Allocates all buffers for `model`.
    pub fn new(model: &Model) -> Workspace {
        let nb = model.bodies.len();
        let nj = model.joints.len();
        let ns = model.sites.len();
        Workspace {
            nq: model.nq,
            pos_body_in_world: vec![Vector3::zeros(); nb],
            quat_body_to_world: vec![UnitQuaternion::identity(); nb],
            rot_body_to_world: vec![Matrix3::identity(); nb],
            com_body_in_world: vec![Vector3::zeros(); nb],
            subtree_com_in_world: vec![Vector3::zeros(); nb],
            anchor_joint_in_world: vec![Vector3::zeros(); nj],
            axis_joint_in_world: vec![Vector3::zeros(); nj],
            pos_site_in_world: vec![Vector3::zeros(); ns],
            quat_site_to_world: vec![UnitQuaternion::identity(); ns],
        }
    }

    /// `pos_body_in_world` (MuJoCo `xpos`).
    pub fn body_position(&self, b: BodyId) -> &Vector3<f64> {
        &self.pos_body_in_world[b.0]
    }
    /// `rot_body_to_world` (MuJoCo `xmat`), shape (3, 3).
    pub fn body_rotation(&self, b: BodyId) -> &Matrix3<f64> {
        &self.rot_body_to_world[b.0]
    }
    /// `transform_body_to_world`.
    pub fn body_pose(&self, b: BodyId) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.pos_body_in_world[b.0]), self.quat_body_to_world[b.0])
    }
    /// The body's centre of mass in world coordinates (MuJoCo `xipos`).
    pub fn body_com(&self, b: BodyId) -> &Vector3<f64> {
        &self.com_body_in_world[b.0]
    }
    /// Centre of mass of the subtree rooted at `b` (MuJoCo `subtree_com`); `BodyId(0)` gives
    /// the whole model's.
    pub fn subtree_com(&self, b: BodyId) -> &Vector3<f64> {
        &self.subtree_com_in_world[b.0]
    }
    /// `pos_site_in_world` (MuJoCo `site_xpos`).
    pub fn site_position(&self, s: SiteId) -> &Vector3<f64> {
        &self.pos_site_in_world[s.0]
    }
    /// `rot_site_to_world` (MuJoCo `site_xmat`), shape (3, 3).
    pub fn site_rotation(&self, s: SiteId) -> Matrix3<f64> {
        *self.quat_site_to_world[s.0].to_rotation_matrix().matrix()
    }
    /// `transform_site_to_world`.
    pub fn site_pose(&self, s: SiteId) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.pos_site_in_world[s.0]), self.quat_site_to_world[s.0])
    }
}

fn unit(q: Quaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(q)
}

impl Model {
    /// A workspace sized for this model.
    pub fn workspace(&self) -> Workspace {
        Workspace::new(self)
    }

    /// Forward kinematics for configuration `q` (length `nq`): body, joint and site frames and
    /// the centres of mass. No allocation.
    pub fn forward(&self, q: &[f64], ws: &mut Workspace) -> Result<()> {
        if q.len() != self.nq || ws.nq != self.nq {
            return Err(KinError::WrongSize { what: "q", expected: self.nq, found: if q.len() != self.nq { q.len() } else { ws.nq } });
        }
        for b in 1..self.bodies.len() {
            let body = &self.bodies[b];
            let p = body.parent.0;
            let free = body.joints.len() == 1 && self.joints[body.joints.start].kind == JointKind::Free;
            let (mut pos, mut quat) = if free {
                let a = self.joints[body.joints.start].qpos_adr;
                let quat = unit(Quaternion::new(q[a + 3], q[a + 4], q[a + 5], q[a + 6]));
                let pos = Vector3::new(q[a], q[a + 1], q[a + 2]);
                let j = body.joints.start;
                ws.anchor_joint_in_world[j] = pos;
                ws.axis_joint_in_world[j] = self.joints[j].axis;
                (pos, quat)
            } else if p == 0 {
                (body.pos, body.quat)
            } else {
                (ws.pos_body_in_world[p] + ws.rot_body_to_world[p] * body.pos, ws.quat_body_to_world[p] * body.quat)
            };
            if !free {
                for j in body.joints.clone() {
                    let joint = &self.joints[j];
                    let axis = quat * joint.axis;
                    let anchor = pos + quat * joint.pos;
                    let a = joint.qpos_adr;
                    match joint.kind {
                        JointKind::Slide => pos += axis * (q[a] - self.qpos0[a]),
                        JointKind::Hinge | JointKind::Ball => {
                            let local = if joint.kind == JointKind::Hinge {
                                UnitQuaternion::from_axis_angle(&Unit::new_unchecked(joint.axis), q[a] - self.qpos0[a])
                            } else {
                                unit(Quaternion::new(q[a], q[a + 1], q[a + 2], q[a + 3]))
                            };
                            quat *= local;
                            pos = anchor - quat * joint.pos;
                        }
                        JointKind::Free => {
                            unreachable!("the loader allows a free joint only as a body's only joint")
                        }
                    }
                    ws.anchor_joint_in_world[j] = anchor;
                    ws.axis_joint_in_world[j] = axis;
                }
            }
            let quat = unit(quat.into_inner());
            let rot = *quat.to_rotation_matrix().matrix();
            ws.pos_body_in_world[b] = pos;
            ws.quat_body_to_world[b] = quat;
            ws.rot_body_to_world[b] = rot;
            ws.com_body_in_world[b] = pos + rot * body.com_in_body;
        }
        self.subtree_coms(ws);
        for (s, site) in self.sites.iter().enumerate() {
            let b = site.body.0;
            ws.pos_site_in_world[s] = ws.pos_body_in_world[b] + ws.rot_body_to_world[b] * site.pos;
            ws.quat_site_to_world[s] = ws.quat_body_to_world[b] * site.quat;
        }
        Ok(())
    }

    /// `c_S` for every subtree, accumulated from the leaves (children follow parents).
    fn subtree_coms(&self, ws: &mut Workspace) {
        for b in 0..self.bodies.len() {
            ws.subtree_com_in_world[b] = ws.com_body_in_world[b] * self.bodies[b].mass;
        }
        for b in (1..self.bodies.len()).rev() {
            let p = self.bodies[b].parent.0;
            let c = ws.subtree_com_in_world[b];
            ws.subtree_com_in_world[p] += c;
        }
        for b in 0..self.bodies.len() {
            let m = self.subtree_mass[b];
            ws.subtree_com_in_world[b] = if m < MIN_MASS { ws.com_body_in_world[b] } else { ws.subtree_com_in_world[b] / m };
        }
    }
}
