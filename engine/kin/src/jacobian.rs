//! Site Jacobians and centre-of-mass Jacobians, as MuJoCo's `mj_jacSite` and
//! `mj_jacSubtreeCom`, from a [`Workspace`] filled by [`Model::forward`].
//!
//! Each velocity coordinate (dof) moves the world either by a translation along a unit axis
//! `a` (slide; the first three of a free joint, `a` = world x, y, z) or by a rotation about `a`
//! through an anchor `o` (hinge; ball and the last three of a free joint, `a` = the columns of
//! the body's rotation, i.e. angular velocity in the body frame). For a point `p` carried by a
//! body, the columns of the position Jacobian `J_p` (3, nv) and rotation Jacobian `J_r` (3, nv)
//! of each dof on the body's path to the world are
//! translation: `J_p = a`, `J_r = 0`; rotation: `J_p = a x (p - o)`, `J_r = a`;
//! all other columns are zero. The Jacobian of the centre of mass `c_S` of subtree `S` is
//! `J_S = (1 / m_S) sum_{i in S} m_i J_p(com_i)`, computed per dof as
//! `J_S[:, k] = (m_D / m_S) a x (c_D - o)` for a dof of body `D` inside `S` (strictly below its
//! root), and with `D` replaced by `S` for dofs on the path from the root of `S` to the world.

use nalgebra::{Matrix3xX, Vector3};

use crate::error::{KinError, Result};
use crate::kinematics::Workspace;
use crate::model::{BodyId, JointKind, Model, SiteId};

/// How one dof moves its body.
#[derive(Debug, Clone, Copy)]
enum Motion {
    Translation(Vector3<f64>),
    Rotation { axis: Vector3<f64>, anchor: Vector3<f64> },
}

fn check(what: &'static str, m: &Matrix3xX<f64>, nv: usize) -> Result<()> {
    if m.ncols() != nv {
        return Err(KinError::WrongSize { what, expected: nv, found: m.ncols() });
    }
    Ok(())
}

impl Model {
    /// A zeroed (3, nv) buffer for the Jacobian functions.
    pub fn jacobian_buffer(&self) -> Matrix3xX<f64> {
        Matrix3xX::zeros(self.nv)
    }

    /// Calls `f(dof, motion)` for every dof of body `b`'s own joints.
    #[inline]
    fn body_motions(&self, ws: &Workspace, b: usize, mut f: impl FnMut(usize, Motion)) {
        for j in self.bodies[b].joints.clone() {
            let joint = &self.joints[j];
            let d = joint.dof_adr;
            let anchor = ws.anchor_joint_in_world[j];
            let rot = &ws.rot_body_to_world[b];
            match joint.kind {
                JointKind::Hinge => f(d, Motion::Rotation { axis: ws.axis_joint_in_world[j], anchor }),
                JointKind::Slide => f(d, Motion::Translation(ws.axis_joint_in_world[j])),
                JointKind::Ball => {
                    for k in 0..3 {
                        f(d + k, Motion::Rotation { axis: rot.column(k).into_owned(), anchor });
                    }
                }
                JointKind::Free => {
                    for k in 0..3 {
                        let mut e = Vector3::zeros();
                        e[k] = 1.0;
                        f(d + k, Motion::Translation(e));
                    }
                    for k in 0..3 {
                        f(d + 3 + k, Motion::Rotation { axis: rot.column(k).into_owned(), anchor });
                    }
                }
            }
        }
    }

    /// Position and rotation Jacobians of world point `p` carried by `body`: `J_p`, `J_r`,
    /// each (3, nv), overwritten (MuJoCo `mj_jac`).
    pub fn point_jacobian(
        &self,
        ws: &Workspace,
        body: BodyId,
        p: &Vector3<f64>,
        jac_pos: &mut Matrix3xX<f64>,
        jac_rot: &mut Matrix3xX<f64>,
    ) -> Result<()> {
        check("jac_pos columns", jac_pos, self.nv)?;
        check("jac_rot columns", jac_rot, self.nv)?;
        jac_pos.fill(0.0);
        jac_rot.fill(0.0);
        let mut b = body.0;
        while b != 0 {
            self.body_motions(ws, b, |d, m| match m {
                Motion::Translation(a) => jac_pos.set_column(d, &a),
                Motion::Rotation { axis, anchor } => {
                    jac_pos.set_column(d, &axis.cross(&(p - anchor)));
                    jac_rot.set_column(d, &axis);
                }
            });
            b = self.bodies[b].parent.0;
        }
        Ok(())
    }

    /// Jacobians of a site: `J_p` = d pos_site_in_world / d v, `J_r` = d omega_world / d v, each
    /// (3, nv) (MuJoCo `mj_jacSite`).
    pub fn site_jacobian(&self, ws: &Workspace, site: SiteId, jac_pos: &mut Matrix3xX<f64>, jac_rot: &mut Matrix3xX<f64>) -> Result<()> {
        let p = ws.pos_site_in_world[site.0];
        self.point_jacobian(ws, self.sites[site.0].body, &p, jac_pos, jac_rot)
    }

    /// Jacobian (3, nv) of the centre of mass of the subtree rooted at `root` (`BodyId(0)`:
    /// the whole model) (MuJoCo `mj_jacSubtreeCom`).
    pub fn com_jacobian(&self, ws: &Workspace, root: BodyId, jac_com: &mut Matrix3xX<f64>) -> Result<()> {
        check("jac_com columns", jac_com, self.nv)?;
        jac_com.fill(0.0);
        let r = root.0;
        let m_root = self.subtree_mass[r];
        if m_root < 1e-15 {
            return Ok(());
        }
        // Dofs on the path from the root to the world move the whole subtree rigidly.
        let c_root = ws.subtree_com_in_world[r];
        let mut b = r;
        while b != 0 {
            self.body_motions(ws, b, |d, m| {
                let col = match m {
                    Motion::Translation(a) => a,
                    Motion::Rotation { axis, anchor } => axis.cross(&(c_root - anchor)),
                };
                jac_com.set_column(d, &col);
            });
            b = self.bodies[b].parent.0;
        }
        // Dofs strictly inside the subtree move the part of it below them.
        for d_body in r + 1..self.subtree_end[r] {
            let w = self.subtree_mass[d_body] / m_root;
            if w == 0.0 {
                continue;
            }
            let c = ws.subtree_com_in_world[d_body];
            self.body_motions(ws, d_body, |d, m| {
                let col = match m {
                    Motion::Translation(a) => a * w,
                    Motion::Rotation { axis, anchor } => axis.cross(&(c - anchor)) * w,
                };
                jac_com.set_column(d, &col);
            });
        }
        Ok(())
    }
}
