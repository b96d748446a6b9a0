//! LQR/LTE state augmentation (thesis (3.15)-(3.16)).
//!
//! For an `m`-th order finite difference the LQR state holds the present and `m` past states
//! and the local path property `delta`:
//!
//! ```text
//! s_k = (p_k, p_{k-1}, ..., p_{k-m}, delta_k),    delta_{k+1} = sum_{j=0}^{m} E_j p_{k-j}
//! s_{k+1} = A' s_k + B' u_k                                                        (3.15)
//! Q' = diag(Q, ..., Q, F),   R' = R                                                (3.16)
//! ```
//!
//! Reading: the thesis prints `A` on every history block and the past inputs `u_{k-j}` in the
//! input vector (so that block `j` becomes `A p_{k-j} + B u_{k-j} = p_{k-j+1}`); only `u_k`
//! is free at time `k`, so we write the same dynamics with the shift `p_{k-j+1}` copied from
//! the block above and the single input `u_k`. `E_j = e_j I` (second order: `e = (1, -2, 1)`).
//! The controller tracks a dynamically consistent reference: the error
//! `s_k - s^_k` follows `A'` and `B' (u_k - u^_k)`, and the finite-horizon gain of
//! [`crate::lqr::finite_horizon`] on `(A', B', Q', R')` gives `u_k = u^_k + K_0 (s_k - s^_k)`.

use crate::error::{ControlError, Result, dim};
use crate::lqr::finite_horizon;
use nalgebra::DMatrix;

/// `(A', B', Q', R')`.
pub type AugmentedSystem = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);

/// The augmented system `(A', B', Q', R')` of (3.15)-(3.16) for coefficients `e`
/// (`m + 1` values, `E_j = e_j I`) and path-property weight `F` (nx x nx).
pub fn augment(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    f: &DMatrix<f64>,
    e: &[f64],
) -> Result<AugmentedSystem> {
    let (nx, nu) = (a.nrows(), b.ncols());
    if e.len() < 2 {
        return Err(dim("finite-difference coefficients e", "m + 1 >= 2", e.len()));
    }
    if a.shape() != (nx, nx) || b.nrows() != nx || q.shape() != (nx, nx) || f.shape() != (nx, nx) {
        return Err(dim(
            "A / B / Q / F",
            format!("{nx}x{nx} / {nx}x{nu} / {nx}x{nx} / {nx}x{nx}"),
            format!(
                "{}x{} / {}x{} / {}x{} / {}x{}",
                a.nrows(),
                a.ncols(),
                b.nrows(),
                b.ncols(),
                q.nrows(),
                q.ncols(),
                f.nrows(),
                f.ncols()
            ),
        ));
    }
    if e.iter().any(|x| !x.is_finite()) {
        return Err(ControlError::NonFinite("finite-difference coefficients e"));
    }
    let h = e.len(); // history blocks p_k .. p_{k-m}
    let ns = (h + 1) * nx;
    let mut aa = DMatrix::zeros(ns, ns);
    let mut bb = DMatrix::zeros(ns, nu);
    let mut qq = DMatrix::zeros(ns, ns);
    aa.view_mut((0, 0), (nx, nx)).copy_from(a);
    bb.view_mut((0, 0), (nx, nu)).copy_from(b);
    for j in 1..h {
        for i in 0..nx {
            aa[(j * nx + i, (j - 1) * nx + i)] = 1.0;
        }
    }
    for (j, ej) in e.iter().enumerate() {
        for i in 0..nx {
            aa[(h * nx + i, j * nx + i)] = *ej;
        }
    }
    for j in 0..h {
        qq.view_mut((j * nx, j * nx), (nx, nx)).copy_from(q);
    }
    qq.view_mut((h * nx, h * nx), (nx, nx)).copy_from(f);
    Ok((aa, bb, qq, r.clone()))
}

/// State-augmented LQR: the first gain `K_0` of a finite horizon on (3.15)-(3.16).
#[derive(Debug, Clone)]
pub struct StateAugmentedLqr {
    k0: DMatrix<f64>,
    e: Vec<f64>,
    nx: usize,
}

impl StateAugmentedLqr {
    /// Gains for `horizon >= 1` steps (allocating, once; the system is LTI).
    pub fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        f: &DMatrix<f64>,
        e: &[f64],
        horizon: usize,
    ) -> Result<StateAugmentedLqr> {
        let (aa, bb, qq, rr) = augment(a, b, q, r, f, e)?;
        let lqr = finite_horizon(&aa, &bb, &qq, &rr, &qq, horizon)?;
        Ok(StateAugmentedLqr { k0: lqr.gains[0].clone(), e: e.to_vec(), nx: a.nrows() })
    }

    /// Augmented state size `(m + 2) nx`.
    pub fn state_len(&self) -> usize {
        (self.e.len() + 1) * self.nx
    }

    /// History length the caller keeps: `m + 2` states, newest first (`p_k .. p_{k-m-1}`).
    pub fn history_len(&self) -> usize {
        self.e.len() + 1
    }

    /// The augmented state `s_k` from `history` (`(m + 2) nx` values, newest first):
    /// blocks `p_k .. p_{k-m}` and `delta_k = sum_j e_j p_{k-1-j}`. No allocation.
    pub fn augmented_state(&self, history: &[f64], s: &mut [f64]) -> Result<()> {
        let (nx, h) = (self.nx, self.e.len());
        if history.len() != (h + 1) * nx || s.len() != (h + 1) * nx {
            return Err(dim("history / augmented state", (h + 1) * nx, format!("{} / {}", history.len(), s.len())));
        }
        s[..h * nx].copy_from_slice(&history[..h * nx]);
        for i in 0..nx {
            s[h * nx + i] = (0..h).map(|j| self.e[j] * history[(j + 1) * nx + i]).sum();
        }
        Ok(())
    }

    /// `u = u^ + K_0 (s - s^)` into `u`. No allocation.
    pub fn control(&self, s: &[f64], s_ref: &[f64], u_ref: &[f64], u: &mut [f64]) -> Result<()> {
        let (nu, ns) = (self.k0.nrows(), self.k0.ncols());
        if s.len() != ns || s_ref.len() != ns || u_ref.len() != nu || u.len() != nu {
            return Err(dim(
                "s / s_ref / u_ref / u",
                format!("{ns} / {ns} / {nu} / {nu}"),
                format!("{} / {} / {} / {}", s.len(), s_ref.len(), u_ref.len(), u.len()),
            ));
        }
        if s.iter().chain(s_ref).chain(u_ref).any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("augmented state or reference"));
        }
        for i in 0..nu {
            u[i] = u_ref[i] + (0..ns).map(|c| self.k0[(i, c)] * (s[c] - s_ref[c])).sum::<f64>();
        }
        Ok(())
    }

    /// The gain `K_0` (nu x (m + 2) nx).
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.k0
    }
}
