//! Recursive least squares: the incremental update of the LTE reference (thesis Sec. 3.4.3,
//! "Alternative calculation").
//!
//! The solution `z_q` of `y_q = H_q z_q` (least squares) is updated for one new equation
//! `y_{q+1} = h_{q+1}^T z` without a matrix inversion:
//!
//! ```text
//! k_{q+1} = E_q h_{q+1} (h_{q+1}^T E_q h_{q+1} + 1)^-1
//! z_{q+1} = z_q + k_{q+1} (y_{q+1} - h_{q+1}^T z_q)
//! E_{q+1} = (I - k_{q+1} h_{q+1}^T) E_q
//! ```
//!
//! with `E_q = (H_q^T H_q)^-1` the error covariance. Each update is `O(n^2)` (a symmetric
//! rank-one downdate of `E`; the thesis' `O(n)` refers to the lattice / fast-transversal
//! variants it cites, not to this form). For LTE, `H` stacks the Laplacian rows and the
//! weighted positional constraints `Omega e_i^T` (2.4); adding the constraint of the newest
//! past sample is one call of [`Rls::update_unit`]. No allocation per update.

use crate::error::{ControlError, Result, dim};
use nalgebra::DMatrix;

/// RLS state: solution `z` (n) and covariance `E` (n x n).
#[derive(Debug, Clone)]
pub struct Rls {
    z: Vec<f64>,
    e: DMatrix<f64>,
    eh: Vec<f64>,
}

impl Rls {
    /// From an initial solution `z0` and covariance `E0 = (H^T H)^-1` (symmetric, finite).
    pub fn new(z0: Vec<f64>, e0: DMatrix<f64>) -> Result<Rls> {
        let n = z0.len();
        if e0.shape() != (n, n) {
            return Err(dim("E0", format!("{n}x{n}"), format!("{}x{}", e0.nrows(), e0.ncols())));
        }
        if z0.iter().chain(e0.iter()).any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("z0 or E0"));
        }
        Ok(Rls { z: z0, eh: vec![0.0; n], e: e0 })
    }

    /// The batch solution of `min |H z - y|` as the starting point (allocating, once):
    /// `E = (H^T H)^-1`, `z = E H^T y`. `H^T H` must be positive definite.
    pub fn from_least_squares(h: &DMatrix<f64>, y: &[f64]) -> Result<Rls> {
        if y.len() != h.nrows() {
            return Err(dim("y", h.nrows(), y.len()));
        }
        if h.iter().chain(y).any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("H or y"));
        }
        let hth = h.transpose() * h;
        let chol = hth.cholesky().ok_or(ControlError::NotPositiveDefinite("H^T H (initial RLS system)"))?;
        let e = chol.inverse();
        let z = &e * (h.transpose() * DMatrix::from_column_slice(y.len(), 1, y));
        Rls::new(z.as_slice().to_vec(), e)
    }

    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.z.len()
    }

    /// True for zero unknowns.
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// The current solution.
    pub fn solution(&self) -> &[f64] {
        &self.z
    }

    /// The current covariance `E`.
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.e
    }

    /// Adds the equation `h^T z = y`. Returns the prior residual `y - h^T z_q`.
    pub fn update(&mut self, h: &[f64], y: f64) -> Result<f64> {
        let n = self.z.len();
        if h.len() != n {
            return Err(dim("h", n, h.len()));
        }
        if !y.is_finite() || h.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("h or y"));
        }
        for r in 0..n {
            self.eh[r] = (0..n).map(|c| self.e[(r, c)] * h[c]).sum();
        }
        let s = 1.0 + (0..n).map(|r| h[r] * self.eh[r]).sum::<f64>();
        let resid = y - (0..n).map(|r| h[r] * self.z[r]).sum::<f64>();
        self.apply(s, resid);
        Ok(resid)
    }

    /// Adds the weighted positional constraint `weight * z_i = weight * value` (one LTE
    /// constraint row `Omega e_i^T`, (2.4)) without forming `h`. Returns the prior residual
    /// `value - z_i`.
    pub fn update_unit(&mut self, i: usize, weight: f64, value: f64) -> Result<f64> {
        let n = self.z.len();
        if i >= n {
            return Err(dim("constraint index", format!("< {n}"), i));
        }
        if !(weight > 0.0 && weight.is_finite() && value.is_finite()) {
            return Err(ControlError::Parameter(format!(
                "RLS constraint needs a finite weight > 0 and a finite value (got {weight}, {value})"
            )));
        }
        for r in 0..n {
            self.eh[r] = weight * self.e[(r, i)];
        }
        let s = 1.0 + weight * self.eh[i];
        let resid = value - self.z[i];
        self.apply(s, weight * resid);
        Ok(resid)
    }

    /// `z += E h (resid / s)`, `E -= (E h)(E h)^T / s` (E symmetric).
    fn apply(&mut self, s: f64, resid: f64) {
        let n = self.z.len();
        for r in 0..n {
            self.z[r] += self.eh[r] * resid / s;
        }
        for c in 0..n {
            let f = self.eh[c] / s;
            for r in 0..n {
                self.e[(r, c)] -= self.eh[r] * f;
            }
        }
    }
}
