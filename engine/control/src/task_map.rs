//! Task maps `q -> (p(q), J(q))` for the LQR-IK and ILQR controllers.

use crate::error::{ControlError, Result, dim};
use mimic_kin::{Model, SiteId, Workspace};
use nalgebra::{DMatrix, Matrix3xX};

/// A differentiable task: `m` task coordinates of `n` joints.
pub trait TaskMap {
    /// `(m, n)`.
    fn dims(&self) -> (usize, usize);
    /// Task value `p` (m) and Jacobian `J` (m x n) at `q` (n). No allocation expected.
    fn eval(&mut self, q: &[f64], p: &mut [f64], j: &mut DMatrix<f64>) -> Result<()>;
}

/// Planar pose `(x, y, phi)` of a site of a model whose joints all turn about `+z` (the
/// planar arm of Fig. 3.2): `x, y` from the site position, `phi = atan2(R_10, R_00)` of the
/// site rotation, unwrapped to stay continuous along a trajectory. `J` = the x, y rows of the
/// translational and the z row of the rotational site Jacobian.
#[derive(Debug, Clone)]
pub struct PlanarPose {
    model: Model,
    site: SiteId,
    ws: Workspace,
    jp: Matrix3xX<f64>,
    jr: Matrix3xX<f64>,
    last_phi: Option<f64>,
}

impl PlanarPose {
    /// For `site` of `model` (hinge / slide joints only, `nq = nv`).
    pub fn new(model: Model, site: &str) -> Result<PlanarPose> {
        if model.nq != model.nv {
            return Err(ControlError::Parameter(format!(
                "planar pose task needs nq = nv (hinge/slide joints), model has nq {} nv {}",
                model.nq, model.nv
            )));
        }
        let site = model.site_id(site)?;
        Ok(PlanarPose { ws: model.workspace(), jp: model.jacobian_buffer(), jr: model.jacobian_buffer(), model, site, last_phi: None })
    }

    /// Forgets the unwrapping history.
    pub fn reset(&mut self) {
        self.last_phi = None;
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }
}

impl TaskMap for PlanarPose {
    fn dims(&self) -> (usize, usize) {
        (3, self.model.nv)
    }

    fn eval(&mut self, q: &[f64], p: &mut [f64], j: &mut DMatrix<f64>) -> Result<()> {
        let n = self.model.nv;
        if p.len() != 3 || j.shape() != (3, n) {
            return Err(dim("p / J", format!("3 / 3x{n}"), format!("{} / {}x{}", p.len(), j.nrows(), j.ncols())));
        }
        if q.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("q"));
        }
        self.model.forward(q, &mut self.ws)?;
        self.model.site_jacobian(&self.ws, self.site, &mut self.jp, &mut self.jr)?;
        for c in 0..n {
            j[(0, c)] = self.jp[(0, c)];
            j[(1, c)] = self.jp[(1, c)];
            j[(2, c)] = self.jr[(2, c)];
        }
        let x = self.ws.site_position(self.site);
        let r = self.ws.site_rotation(self.site);
        let mut phi = r[(1, 0)].atan2(r[(0, 0)]);
        if let Some(last) = self.last_phi {
            let tau = std::f64::consts::TAU;
            phi += tau * ((last - phi) / tau).round();
        }
        self.last_phi = Some(phi);
        p[0] = x.x;
        p[1] = x.y;
        p[2] = phi;
        Ok(())
    }
}
