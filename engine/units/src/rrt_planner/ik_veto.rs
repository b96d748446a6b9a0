//! IK feasibility as the validity check of Laplacian-RRT* (thesis Sec. 2.10.3): a tree
//! segment may enter the tree only if the robot can put its end-effector site at the
//! segment's end while keeping both feet where they are and its centre of mass over them.
//!
//! Each check runs the strictly prioritized WDLS IK of `mimic_control::ik` from the robot's
//! initial configuration `q0`: level 0 holds both soles (position and orientation), level 1
//! the horizontal COM over the feet' midpoint, level 2 the site at the candidate point. The
//! candidate is feasible when the site error falls below `tol` within `iterations` steps (the
//! IK clamps joint limits, so an answer also respects them). Buffers are reused between checks.

use mimic_control::ik::{Ik, IkParams, Task, TaskKind, integrate};
use mimic_kin::{Model, SiteId};
use nalgebra::Vector3;

/// The IK veto and its reusable buffers.
pub struct IkVeto {
    model: Model,
    ik: Ik,
    site: SiteId,
    q0: Vec<f64>,
    q: Vec<f64>,
    dq: Vec<f64>,
    ws: mimic_kin::Workspace,
    tol: f64,
    iterations: usize,
    /// Checks run and candidates refused (for the report).
    pub checks: usize,
    pub refused: usize,
}

impl IkVeto {
    /// A veto for `site` of `model`, starting every solve at `q0` (the model's `qpos0` when
    /// `None`), feet `l_sole` / `r_sole` held.
    pub fn new(model: Model, site: &str, q0: Option<Vec<f64>>, tol: f64, iterations: usize) -> Result<IkVeto, String> {
        let id = |n: &str| model.site_id(n).map_err(|e| e.to_string());
        let site_id = id(site)?;
        let (l, r) = (id("l_sole")?, id("r_sole")?);
        let q0 = q0.unwrap_or_else(|| model.qpos0.clone());
        if q0.len() != model.nq || q0.iter().any(|x| !x.is_finite()) {
            return Err(format!("q0 must be {} finite numbers", model.nq));
        }
        let mut ws = model.workspace();
        model.forward(&q0, &mut ws).map_err(|e| e.to_string())?;
        let (lp, rp) = (*ws.site_position(l), *ws.site_position(r));
        let (lr, rr) = (ws.site_rotation(l), ws.site_rotation(r));
        let mid = 0.5 * (lp + rp);
        let levels = vec![
            vec![Task::position(l, lp), Task::orientation(l, lr), Task::position(r, rp), Task::orientation(r, rr)],
            vec![Task::com(mid).axes([true, true, false])],
            vec![Task::position(site_id, *ws.site_position(site_id)).gain(1.0)],
        ];
        let params = IkParams { damping: 1e-4, max_step: 0.1, ..IkParams::default() };
        let ik = Ik::new(&model, levels, params).map_err(|e| e.to_string())?;
        let nv = model.nv;
        Ok(IkVeto { model, ik, site: site_id, q: q0.clone(), q0, dq: vec![0.0; nv], ws, tol, iterations, checks: 0, refused: 0 })
    }

    /// Whether the site can reach `p` (world frame).
    pub fn feasible(&mut self, p: &[f64]) -> bool {
        self.checks += 1;
        let target = Vector3::new(p[0], p[1], p[2]);
        if let TaskKind::Position { target: t, .. } = &mut self.ik.task_mut(2, 0).kind {
            *t = target;
        }
        self.q.copy_from_slice(&self.q0);
        let mut ok = false;
        for _ in 0..self.iterations {
            if self.ik.step(&self.model, &self.q, &mut self.dq).is_err() || integrate(&self.model, &mut self.q, &self.dq, 1.0).is_err() {
                break;
            }
            if self.model.forward(&self.q, &mut self.ws).is_err() {
                break;
            }
            if (self.ws.site_position(self.site) - target).norm() < self.tol {
                ok = true;
                break;
            }
        }
        if !ok {
            self.refused += 1;
        }
        ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn veto() -> IkVeto {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models/hrp4.xml");
        IkVeto::new(Model::from_file(path).unwrap(), "r_hand", None, 0.01, 30).unwrap()
    }

    #[test]
    fn reachable_points_pass_and_far_ones_are_refused() {
        let mut v = veto();
        let mut ws = v.model.workspace();
        v.model.forward(&v.q0, &mut ws).unwrap();
        let hand = *ws.site_position(v.site);
        // 15 cm forward and up of the hanging hand: reachable with the feet held
        assert!(v.feasible(&[hand.x + 0.15, hand.y, hand.z + 0.15]));
        // 1.5 m in front of the robot, and 2.5 m up: out of reach
        assert!(!v.feasible(&[hand.x + 1.5, hand.y, hand.z]));
        assert!(!v.feasible(&[hand.x, hand.y, 2.5]));
        assert_eq!((v.checks, v.refused), (3, 2));
        // a refused check leaves no trace: the next reachable one still passes from q0
        assert!(v.feasible(&[hand.x + 0.1, hand.y - 0.05, hand.z + 0.1]));
    }

    #[test]
    fn bad_site_or_q0_is_an_error() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models/hrp4.xml");
        let m = Model::from_file(&path).unwrap();
        assert!(IkVeto::new(m.clone(), "no_site", None, 0.01, 30).is_err());
        let bad = vec![f64::NAN; m.nq];
        let e = IkVeto::new(m, "r_hand", Some(bad), 0.01, 30).err().expect("NaN q0 refused");
        assert!(e.contains("finite"), "{e}");
    }
}
