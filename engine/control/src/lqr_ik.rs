//! LQR inverse kinematics with singularity avoidance (thesis (3.12)-(3.14)).
//!
//! The discrete kinematics `p_{k+1} = p_k + J dq_k` are the LTI system (3.7) with `A = I`,
//! `B = J`, `J` frozen over the horizon. The first input of the backward induction is
//!
//! ```text
//! dq = -(J^T V_1 J + R)^-1 J^T V_1 (p - p^) + dq^                           (3.12)
//! ```
//!
//! (the thesis writes the error at index k; we read it as the present error `p - p^`, the
//! standard LQR feedback). With singularity weighting, `w = sqrt(det(J J^T))` (3.5):
//!
//! ```text
//! R = w_eps I + w_r (1 - w/w0) I  if w < w0, else w_eps I                   (3.13)
//! Q = w_q (w / w0) I              if w < w0, else w_q I                     (3.14)
//! ```
//!
//! so at a singularity `Q -> 0` and the controller feeds the reference velocity `dq^` through.
//! `Q_f = Q`. No allocation per call.

use crate::error::{ControlError, Result, dim};
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place, manipulability};
use nalgebra::DMatrix;

/// Parameters (Table 3.2 of the thesis: `w0 = 0.05, w_q = 1, w_r = 1, w_eps < 1e-307`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqrIkParams {
    /// Horizon `n >= 1`.
    pub horizon: usize,
    pub w0: f64,
    pub wq: f64,
    pub wr: f64,
    pub w_eps: f64,
    /// Apply (3.13)-(3.14); `false` keeps `Q = w_q I`, `R = w_eps I` everywhere.
    pub singularity_weighting: bool,
}

impl Default for LqrIkParams {
    fn default() -> Self {
        LqrIkParams { horizon: 10, w0: 0.05, wq: 1.0, wr: 1.0, w_eps: 1e-12, singularity_weighting: true }
    }
}

/// The weights `(q, r)` of `Q = q I`, `R = r I` at manipulability `w` ((3.13)-(3.14)).
pub fn singularity_weights(p: &LqrIkParams, w: f64) -> (f64, f64) {
    if !p.singularity_weighting || w >= p.w0 { (p.wq, p.w_eps) } else { (p.wq * w / p.w0, p.w_eps + p.wr * (1.0 - w / p.w0)) }
}

/// LQR-IK controller for `m` task rows and `n` joints; buffers sized once.
#[derive(Debug, Clone)]
pub struct LqrIk {
    params: LqrIkParams,
    v: DMatrix<f64>,
    vj: DMatrix<f64>,
    s: DMatrix<f64>,
    k: DMatrix<f64>,
    acl: DMatrix<f64>,
    tmp: DMatrix<f64>,
    vn: DMatrix<f64>,
    jjt: DMatrix<f64>,
}

impl LqrIk {
    /// Buffers for `m` task rows and `n` joints.
    pub fn new(m: usize, n: usize, params: LqrIkParams) -> Result<LqrIk> {
        if params.horizon == 0 {
            return Err(ControlError::Parameter("LQR-IK horizon must be at least 1".into()));
        }
        if !(params.w0 >= 0.0 && params.wq >= 0.0 && params.wr >= 0.0 && params.w_eps >= 0.0) {
            return Err(ControlError::Parameter("w0, wq, wr, w_eps must be >= 0".into()));
        }
        Ok(LqrIk {
            params,
            v: DMatrix::zeros(m, m),
            vj: DMatrix::zeros(m, n),
            s: DMatrix::zeros(n, n),
            k: DMatrix::zeros(n, m),
            acl: DMatrix::zeros(m, m),
            tmp: DMatrix::zeros(m, m),
            vn: DMatrix::zeros(m, m),
            jjt: DMatrix::zeros(m, m),
        })
    }

    /// The parameters.
    pub fn params(&self) -> &LqrIkParams {
        &self.params
    }

    /// Joint step (3.12) for task Jacobian `j` (m x n), error `err = p - p^` (m) and
    /// reference step `dq_ref` (n), into `dq` (n). Returns the manipulability `w`.
    pub fn control(&mut self, j: &DMatrix<f64>, err: &[f64], dq_ref: &[f64], dq: &mut [f64]) -> Result<f64> {
        let (m, n) = (self.v.nrows(), self.s.nrows());
        if j.shape() != (m, n) {
            return Err(dim("J", format!("{m}x{n}"), format!("{}x{}", j.nrows(), j.ncols())));
        }
        if err.len() != m || dq_ref.len() != n || dq.len() != n {
            return Err(dim("err / dq_ref / dq", format!("{m} / {n} / {n}"), format!("{} / {} / {}", err.len(), dq_ref.len(), dq.len())));
        }
        if j.iter().chain(err).chain(dq_ref).any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("J, err or dq_ref"));
        }
        let w = manipulability(j, &mut self.jjt);
        let (qw, rw) = singularity_weights(&self.params, w);
        // V_n = Q_f = Q.
        self.v.fill(0.0);
        self.v.fill_diagonal(qw);
        for step in 0..self.params.horizon {
            // K = -(J^T V J + R)^-1 J^T V
            self.v.mul_to(j, &mut self.vj); // V J (m x n)
            j.tr_mul_to(&self.vj, &mut self.s); // J^T V J
            for i in 0..n {
                self.s[(i, i)] += rw;
            }
            if !cholesky_in_place(&mut self.s) {
                return Err(ControlError::NotPositiveDefinite("J^T V J + R (set w_eps > 0)"));
            }
            self.vj.transpose_to(&mut self.k); // J^T V (n x m), V symmetric
            cholesky_solve_in_place(&self.s, &mut self.k);
            self.k.neg_mut();
            if step + 1 == self.params.horizon {
                break;
            }
            // V <- Q + K^T R K + (I + J K)^T V (I + J K)
            j.mul_to(&self.k, &mut self.acl);
            for i in 0..m {
                self.acl[(i, i)] += 1.0;
            }
            self.v.mul_to(&self.acl, &mut self.tmp);
            self.acl.tr_mul_to(&self.tmp, &mut self.vn);
            for r in 0..m {
                for c in 0..m {
                    let ktk: f64 = (0..n).map(|i| self.k[(i, r)] * self.k[(i, c)]).sum();
                    self.vn[(r, c)] += rw * ktk;
                }
                self.vn[(r, r)] += qw;
            }
            for r in 0..m {
                for c in 0..m {
                    self.v[(r, c)] = 0.5 * (self.vn[(r, c)] + self.vn[(c, r)]);
                }
            }
        }
        for i in 0..n {
            dq[i] = dq_ref[i] + (0..m).map(|c| self.k[(i, c)] * err[c]).sum::<f64>();
        }
        Ok(w)
    }
}
