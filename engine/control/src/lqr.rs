//! Finite-horizon discrete LQR by backward induction (thesis (3.7)-(3.11)) and the
//! infinite-horizon gain by Hewer's iteration (an independent reference).
//!
//! System `p_{k+1} = A p_k + B u_k` (3.7), cost `sum_k dp^T Q dp + du^T R du` (3.9) with final
//! cost `dp_n^T Q_f dp_n` (3.10). Backward from `V_n = Q_f`:
//!
//! ```text
//! K_{k-1} = -(B^T V_k B + R)^-1 B^T V_k A                                  (3.11)
//! V_{k-1} = Q + K_{k-1}^T R K_{k-1} + (A + B K_{k-1})^T V_k (A + B K_{k-1})
//! u_{k-1} = K_{k-1} (p_{k-1} - p^_{k-1}) + u^_{k-1}
//! ```

use crate::error::{ControlError, Result, dim};
use nalgebra::DMatrix;

/// Gains and cost-to-go matrices of a finite horizon `n`: `gains[k] = K_k` (k = 0..n-1),
/// `cost[k] = V_k` (k = 0..n, `cost[n] = Q_f`).
#[derive(Debug, Clone, PartialEq)]
pub struct FiniteHorizonLqr {
    pub gains: Vec<DMatrix<f64>>,
    pub cost: Vec<DMatrix<f64>>,
}

fn check(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<()> {
    let (nx, nu) = (a.nrows(), b.ncols());
    let shape = |m: &DMatrix<f64>| format!("{}x{}", m.nrows(), m.ncols());
    if a.ncols() != nx {
        return Err(dim("A", format!("{nx}x{nx}"), shape(a)));
    }
    if b.nrows() != nx {
        return Err(dim("B", format!("{nx}x{nu}"), shape(b)));
    }
    if q.shape() != (nx, nx) {
        return Err(dim("Q", format!("{nx}x{nx}"), shape(q)));
    }
    if r.shape() != (nu, nu) {
        return Err(dim("R", format!("{nu}x{nu}"), shape(r)));
    }
    for (name, m) in [("A", a), ("B", b), ("Q", q), ("R", r)] {
        if m.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite(name));
        }
    }
    Ok(())
}

/// One backward Riccati step (3.11): from `V_k` to `(K_{k-1}, V_{k-1})`.
pub fn riccati_step(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    v: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    let btv = b.transpose() * v;
    let s = &btv * b + r;
    let chol = s.cholesky().ok_or(ControlError::NotPositiveDefinite("B^T V B + R"))?;
    let k = -chol.solve(&(&btv * a));
    let acl = a + b * &k;
    let mut vn = q + k.transpose() * r * &k + acl.transpose() * v * &acl;
    vn = (&vn + vn.transpose()) * 0.5;
    Ok((k, vn))
}

/// Backward induction over `n >= 1` steps from `V_n = Q_f`.
pub fn finite_horizon(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    qf: &DMatrix<f64>,
    n: usize,
) -> Result<FiniteHorizonLqr> {
    check(a, b, q, r)?;
    if qf.shape() != q.shape() {
        return Err(dim("Q_f", format!("{}x{}", q.nrows(), q.ncols()), format!("{}x{}", qf.nrows(), qf.ncols())));
    }
    if n == 0 {
        return Err(ControlError::Parameter("LQR horizon must be at least 1".into()));
    }
    let mut cost = vec![qf.clone(); n + 1];
    let mut gains = vec![DMatrix::zeros(b.ncols(), a.nrows()); n];
    for k in (0..n).rev() {
        let (kk, v) = riccati_step(a, b, q, r, &cost[k + 1])?;
        gains[k] = kk;
        cost[k] = v;
    }
    Ok(FiniteHorizonLqr { gains, cost })
}

/// Infinite-horizon gain by Hewer's (Newton-Kleinman) iteration from a stabilizing `k0`:
/// solve the Lyapunov equation `V = Q + K^T R K + Acl^T V Acl` exactly (Kronecker form), then
/// `K = -(B^T V B + R)^-1 B^T V A`, until the change in `V` is below `tol`.
/// Returns `(K, V)`: `V` solves the discrete algebraic Riccati equation (DARE).
pub fn dare_hewer(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    k0: &DMatrix<f64>,
    tol: f64,
    max_iter: usize,
) -> Result<(DMatrix<f64>, DMatrix<f64>)> {
    check(a, b, q, r)?;
    let nx = a.nrows();
    let mut k = k0.clone();
    let mut v = DMatrix::zeros(nx, nx);
    for _ in 0..max_iter {
        let acl = a + b * &k;
        let rhs = q + k.transpose() * r * &k;
        let at = acl.transpose();
        let lhs = DMatrix::identity(nx * nx, nx * nx) - at.kronecker(&at);
        let vec_rhs = DMatrix::from_column_slice(nx * nx, 1, rhs.as_slice());
        let sol = lhs.lu().solve(&vec_rhs).ok_or(ControlError::Parameter("K0 not stabilizing".into()))?;
        let vn = DMatrix::from_column_slice(nx, nx, sol.as_slice());
        // A stabilizing gain gives V >= 0; otherwise the Lyapunov solution is indefinite.
        let shift = DMatrix::identity(nx, nx) * (1e-12 * vn.amax().max(1e-300));
        if (&vn + shift).cholesky().is_none() || vn.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::Parameter("Hewer iteration: K0 is not stabilizing".into()));
        }
        let btv = b.transpose() * &vn;
        let s = &btv * b + r;
        let chol = s.cholesky().ok_or(ControlError::NotPositiveDefinite("B^T V B + R"))?;
        k = -chol.solve(&(&btv * a));
        let change = (&vn - &v).amax();
        v = vn;
        if change < tol {
            return Ok((k, v));
        }
    }
    Err(ControlError::NoConvergence { what: "Hewer iteration", iterations: max_iter })
}

/// Residual of the DARE `V - (A^T V A - A^T V B (B^T V B + R)^-1 B^T V A + Q)` (max abs).
pub fn dare_residual(a: &DMatrix<f64>, b: &DMatrix<f64>, q: &DMatrix<f64>, r: &DMatrix<f64>, v: &DMatrix<f64>) -> f64 {
    let atvb = a.transpose() * v * b;
    let s = b.transpose() * v * b + r;
    let inv = s.try_inverse().unwrap_or_else(|| DMatrix::from_element(b.ncols(), b.ncols(), f64::NAN));
    let rhs = a.transpose() * v * a - &atvb * inv * atvb.transpose() + q;
    (v - rhs).amax()
}
