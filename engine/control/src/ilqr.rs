//! Iterative LQR inverse kinematics (thesis Sec. 3.4.2, "Evaluation"): the time-varying
//! linearization that the LQR-IK of (3.12) freezes.
//!
//! Kinematics `p_{k+1} = f(p_k, dq_k) = p_k + J(q_k) dq_k`. Around a nominal trajectory
//! `(q*_k, dq*_k)`, with `dp_k = p_k - p^_k` and `ddq_k = dq_k - dq^_k`, the error dynamics in
//! the augmented state `(dp_k, 1)` are (neglecting `dJ/dp`, as the thesis does)
//!
//! ```text
//! (dp_{k+1}; 1) = A_k (dp_k; 1) + B_k ddq_k
//! A_k = [I  c_k; 0 1],   c_k = p*_{k+1} - p^_{k+1} + p^_k - p*_k + J_k (dq^_k - dq*_k)
//! B_k = [J(q*_k); 0]
//! ```
//!
//! with `Q_k = diag(q_k I, 0)`, `R_k = r_k I` from the singularity weighting (3.13)-(3.14) at
//! `w(q*_k)`. Each iteration: roll the nominal out through the true kinematics, linearize,
//! run the backward induction (3.11) over the horizon, and roll out
//! `dq_k = dq^_k + K_k (dp_k; alpha)` (a backtracking line search on the feedforward column,
//! accepted when the cost decreases). The first input of the converged nominal is applied;
//! the nominal is kept, shifted by one step, as the next call's warm start. Buffers are sized
//! once; [`Ilqr::control`] allocates nothing.

use crate::error::{ControlError, Result, dim};
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place, manipulability};
use crate::lqr_ik::{LqrIkParams, singularity_weights};
use crate::task_map::TaskMap;
use nalgebra::DMatrix;

/// ILQR parameters: the horizon and weights of [`LqrIkParams`] plus the iteration limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IlqrParams {
    pub lqr: LqrIkParams,
    /// Most iterations per control step (>= 1).
    pub max_iter: usize,
    /// Stop when the relative cost decrease is below this.
    pub tol: f64,
}

impl Default for IlqrParams {
    fn default() -> Self {
        IlqrParams { lqr: LqrIkParams::default(), max_iter: 20, tol: 1e-6 }
    }
}

/// What one control step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IlqrReport {
    pub iterations: usize,
    pub cost: f64,
    /// Manipulability at the current configuration.
    pub manipulability: f64,
}

/// ILQR-IK controller for `m` task rows, `n` joints.
#[derive(Debug, Clone)]
pub struct Ilqr {
    params: IlqrParams,
    m: usize,
    n: usize,
    // nominal trajectory: q (H+1) n, p (H+1) m, dq H n, Jacobians, weights
    q_nom: Vec<f64>,
    p_nom: Vec<f64>,
    dq_nom: Vec<f64>,
    jac: Vec<DMatrix<f64>>,
    qw: Vec<f64>,
    rw: Vec<f64>,
    gains: Vec<DMatrix<f64>>, // n x (m + 1)
    // candidate rollout
    q_new: Vec<f64>,
    p_new: Vec<f64>,
    dq_new: Vec<f64>,
    jac_new: Vec<DMatrix<f64>>,
    // Riccati scratch (m + 1 augmented)
    v: DMatrix<f64>,
    vn: DMatrix<f64>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    vb: DMatrix<f64>,
    s: DMatrix<f64>,
    acl: DMatrix<f64>,
    tmp: DMatrix<f64>,
    jjt: DMatrix<f64>,
    e: Vec<f64>,
    warm: bool,
}

impl Ilqr {
    /// Buffers for `m` task rows, `n` joints.
    pub fn new(m: usize, n: usize, params: IlqrParams) -> Result<Ilqr> {
        let h = params.lqr.horizon;
        if h == 0 || params.max_iter == 0 {
            return Err(ControlError::Parameter("ILQR horizon and max_iter must be at least 1".into()));
        }
        let p = params.lqr;
        if !(p.w0 >= 0.0 && p.wq >= 0.0 && p.wr >= 0.0 && p.w_eps >= 0.0 && params.tol >= 0.0) {
            return Err(ControlError::Parameter("w0, wq, wr, w_eps, tol must be >= 0".into()));
        }
        let ma = m + 1;
        Ok(Ilqr {
            params,
            m,
            n,
            q_nom: vec![0.0; (h + 1) * n],
            p_nom: vec![0.0; (h + 1) * m],
            dq_nom: vec![0.0; h * n],
            jac: vec![DMatrix::zeros(m, n); h + 1],
            qw: vec![0.0; h + 1],
            rw: vec![0.0; h + 1],
            gains: vec![DMatrix::zeros(n, ma); h],
            q_new: vec![0.0; (h + 1) * n],
            p_new: vec![0.0; (h + 1) * m],
            dq_new: vec![0.0; h * n],
            jac_new: vec![DMatrix::zeros(m, n); h + 1],
            v: DMatrix::zeros(ma, ma),
            vn: DMatrix::zeros(ma, ma),
            a: DMatrix::zeros(ma, ma),
            b: DMatrix::zeros(ma, n),
            vb: DMatrix::zeros(ma, n),
            s: DMatrix::zeros(n, n),
            acl: DMatrix::zeros(ma, ma),
            tmp: DMatrix::zeros(ma, ma),
            jjt: DMatrix::zeros(m, m),
            e: vec![0.0; m],
            warm: false,
        })
    }

    /// Drops the warm start (e.g. after a jump of the state).
    pub fn reset(&mut self) {
        self.warm = false;
    }

    /// One control step at `q` (n): `p_ref` holds `H + 1` task references (`(H + 1) m`),
    /// `dq_ref` the `H` reference joint steps (`H n`); writes the joint step into `dq`.
    pub fn control<T: TaskMap>(&mut self, task: &mut T, q: &[f64], p_ref: &[f64], dq_ref: &[f64], dq: &mut [f64]) -> Result<IlqrReport> {
        let (m, n, h) = (self.m, self.n, self.params.lqr.horizon);
        if task.dims() != (m, n) {
            return Err(dim("task dims", format!("{m} x {n}"), format!("{:?}", task.dims())));
        }
        if q.len() != n || dq.len() != n || p_ref.len() != (h + 1) * m || dq_ref.len() != h * n {
            return Err(dim(
                "q / dq / p_ref / dq_ref",
                format!("{n} / {n} / {} / {}", (h + 1) * m, h * n),
                format!("{} / {} / {} / {}", q.len(), dq.len(), p_ref.len(), dq_ref.len()),
            ));
        }
        if q.iter().chain(p_ref).chain(dq_ref).any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("q, p_ref or dq_ref"));
        }
        // initial nominal: the shifted previous solution, else the reference steps
        if self.warm {
            self.dq_nom.copy_within(n.., 0);
            let last = (h - 1) * n;
            self.dq_nom[last..].copy_from_slice(&dq_ref[last..]);
        } else {
            self.dq_nom.copy_from_slice(dq_ref);
        }
        // roll the nominal out
        self.q_nom[..n].copy_from_slice(q);
        let mut cost = rollout_open(task, &mut self.q_nom, &mut self.p_nom, &self.dq_nom, &mut self.jac, (m, n, h))?;
        self.weights(p_ref, dq_ref, &mut cost);
        let mut report = IlqrReport { manipulability: manipulability(&self.jac[0], &mut self.jjt), ..IlqrReport::default() };
        for it in 0..self.params.max_iter {
            report.iterations = it + 1;
            self.backward(p_ref, dq_ref)?;
            // forward pass with line search on the feedforward column
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..8 {
                let c = self.forward(task, q, p_ref, dq_ref, alpha)?;
                if c < cost {
                    let rel = (cost - c) / cost.max(1e-300);
                    std::mem::swap(&mut self.q_nom, &mut self.q_new);
                    std::mem::swap(&mut self.p_nom, &mut self.p_new);
                    std::mem::swap(&mut self.dq_nom, &mut self.dq_new);
                    std::mem::swap(&mut self.jac, &mut self.jac_new);
                    cost = c;
                    self.weights(p_ref, dq_ref, &mut cost);
                    accepted = rel > self.params.tol;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        report.cost = cost;
        dq.copy_from_slice(&self.dq_nom[..n]);
        self.warm = true;
        Ok(report)
    }

    /// Singularity weights (3.13)-(3.14) along the nominal and its cost into `cost`.
    fn weights(&mut self, p_ref: &[f64], dq_ref: &[f64], cost: &mut f64) {
        let (m, n, h) = (self.m, self.n, self.params.lqr.horizon);
        let mut c = 0.0;
        for k in 0..=h {
            let w = manipulability(&self.jac[k], &mut self.jjt);
            let (qw, rw) = singularity_weights(&self.params.lqr, w);
            self.qw[k] = qw;
            self.rw[k] = rw;
            let e2: f64 = (0..m).map(|i| (self.p_nom[k * m + i] - p_ref[k * m + i]).powi(2)).sum();
            c += qw * e2;
            if k < h {
                let v2: f64 = (0..n).map(|i| (self.dq_nom[k * n + i] - dq_ref[k * n + i]).powi(2)).sum();
                c += rw * v2;
            }
        }
        *cost = c;
    }

    /// Backward induction over the linearization of the nominal; gains into `self.gains`.
    fn backward(&mut self, p_ref: &[f64], dq_ref: &[f64]) -> Result<()> {
        let (m, n, h) = (self.m, self.n, self.params.lqr.horizon);
        let ma = m + 1;
        self.v.fill(0.0);
        for i in 0..m {
            self.v[(i, i)] = self.qw[h];
        }
        for k in (0..h).rev() {
            // A_k, B_k
            self.a.fill(0.0);
            for i in 0..ma {
                self.a[(i, i)] = 1.0;
            }
            let jk = &self.jac[k];
            for i in 0..m {
                let mut c = self.p_nom[(k + 1) * m + i] - p_ref[(k + 1) * m + i] + p_ref[k * m + i] - self.p_nom[k * m + i];
                for j in 0..n {
                    c += jk[(i, j)] * (dq_ref[k * n + j] - self.dq_nom[k * n + j]);
                }
                self.a[(i, m)] = c;
                for j in 0..n {
                    self.b[(i, j)] = jk[(i, j)];
                }
            }
            for j in 0..n {
                self.b[(m, j)] = 0.0;
            }
            let rw = self.rw[k];
            // K = -(B^T V B + R)^-1 B^T V A
            self.v.mul_to(&self.b, &mut self.vb); // V B (ma x n)
            self.b.tr_mul_to(&self.vb, &mut self.s);
            for i in 0..n {
                self.s[(i, i)] += rw;
            }
            if !cholesky_in_place(&mut self.s) {
                return Err(ControlError::NotPositiveDefinite("J^T V J + R in ILQR (set w_eps > 0)"));
            }
            let g = &mut self.gains[k];
            self.vb.tr_mul_to(&self.a, g); // (V B)^T A = B^T V A (V symmetric)
            cholesky_solve_in_place(&self.s, g);
            g.neg_mut();
            // V <- Q + K^T R K + (A + B K)^T V (A + B K)
            self.b.mul_to(g, &mut self.acl);
            self.acl += &self.a;
            self.v.mul_to(&self.acl, &mut self.tmp);
            self.acl.tr_mul_to(&self.tmp, &mut self.vn);
            for r in 0..ma {
                for c in 0..ma {
                    let ktk: f64 = (0..n).map(|i| g[(i, r)] * g[(i, c)]).sum();
                    self.vn[(r, c)] += rw * ktk;
                }
            }
            for i in 0..m {
                self.vn[(i, i)] += self.qw[k];
            }
            for r in 0..ma {
                for c in 0..ma {
                    self.v[(r, c)] = 0.5 * (self.vn[(r, c)] + self.vn[(c, r)]);
                }
            }
        }
        Ok(())
    }

    /// Closed-loop rollout through the true kinematics into the `*_new` buffers; its cost
    /// with the nominal's weights.
    fn forward<T: TaskMap>(&mut self, task: &mut T, q: &[f64], p_ref: &[f64], dq_ref: &[f64], alpha: f64) -> Result<f64> {
        let (m, n, h) = (self.m, self.n, self.params.lqr.horizon);
        self.q_new[..n].copy_from_slice(q);
        let mut cost = 0.0;
        for k in 0..=h {
            {
                let (qk, pk) = (&self.q_new[k * n..(k + 1) * n], &mut self.p_new[k * m..(k + 1) * m]);
                task.eval(qk, pk, &mut self.jac_new[k])?;
            }
            for i in 0..m {
                self.e[i] = self.p_new[k * m + i] - p_ref[k * m + i];
            }
            cost += self.qw[k] * self.e.iter().map(|x| x * x).sum::<f64>();
            if k == h {
                break;
            }
            let g = &self.gains[k];
            let mut v2 = 0.0;
            for j in 0..n {
                let mut v = alpha * g[(j, m)];
                for i in 0..m {
                    v += g[(j, i)] * self.e[i];
                }
                v2 += v * v;
                self.dq_new[k * n + j] = dq_ref[k * n + j] + v;
                self.q_new[(k + 1) * n + j] = self.q_new[k * n + j] + self.dq_new[k * n + j];
            }
            cost += self.rw[k] * v2;
        }
        if !cost.is_finite() {
            return Err(ControlError::NonFinite("ILQR rollout"));
        }
        Ok(cost)
    }
}

/// Open-loop rollout `q_{k+1} = q_k + dq_k` from `q[..n]`; fills `p`, `J`. Returns 0 (the
/// cost is computed with the weights afterwards).
fn rollout_open<T: TaskMap>(
    task: &mut T,
    q: &mut [f64],
    p: &mut [f64],
    dq: &[f64],
    jac: &mut [DMatrix<f64>],
    (m, n, h): (usize, usize, usize),
) -> Result<f64> {
    for k in 0..=h {
        task.eval(&q[k * n..(k + 1) * n], &mut p[k * m..(k + 1) * m], &mut jac[k])?;
        if k < h {
            for j in 0..n {
                q[(k + 1) * n + j] = q[k * n + j] + dq[k * n + j];
            }
        }
    }
    Ok(0.0)
}
