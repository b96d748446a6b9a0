//! The weighted LTE solve (2.4): `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]` by banded
//! Givens QR (no normal equations, so large `omega` does not square the condition number).

use super::{LsqFactor, LteSolver, QrBackend, check_out, check_target};
use crate::constraint::ConstraintId;
use crate::error::{LteError, Result, check_weight};
use crate::problem::LteProblem;
use crate::rows::RowSystem;
use crate::trajectory::Trajectory;

/// Factorized weighted problem. Rows: operator rows first, then one row per constraint.
#[derive(Debug)]
pub struct WeightedSolver {
    reference: Trajectory,
    qr: LsqFactor,
    /// The weighted rows; `sys.rhs` is the full right-hand side `(rows, m)`:
    /// `[Delta; omega C_bar]`. Kept so `refactor` can reuse the storage.
    sys: RowSystem,
    spans: Vec<(usize, usize)>,
    /// Scratch for one constraint row's coefficients (kept so `refactor` does not allocate).
    coeffs: Vec<(usize, f64)>,
    n_op_rows: usize,
    omega: f64,
    backend: QrBackend,
    /// False after a failed `refactor`.
    valid: bool,
}

impl WeightedSolver {
    pub(crate) fn new(problem: &LteProblem, omega: f64, backend: QrBackend) -> Result<Self> {
        let mut sys = RowSystem::new(0, 1);
        let mut spans = Vec::new();
        let mut coeffs = Vec::with_capacity(3);
        let n_op_rows = problem.weighted_rows_into(omega, &mut sys, &mut spans, &mut coeffs)?;
        let qr = LsqFactor::factor(&sys, backend, &|c| c)?;
        Ok(Self { reference: problem.reference().clone(), qr, sys, spans, coeffs, n_op_rows, omega, backend, valid: true })
    }

    /// Refactorizes for a new problem (other reference, operator or constraint set, same or
    /// other size) and weight, reusing this solver's storage: the planning case where the
    /// constraint set changes every cycle. Handles from the new problem apply afterwards. On
    /// error the solver holds no factorization and `solve_into` returns `NotFactorized`.
    pub fn refactor(&mut self, problem: &LteProblem, omega: f64) -> Result<()> {
        check_weight("omega", omega)?;
        self.valid = false;
        self.n_op_rows = problem.weighted_rows_into(omega, &mut self.sys, &mut self.spans, &mut self.coeffs)?;
        self.qr.refactor(&self.sys, self.backend, &|c| c)?;
        self.reference.assign_from(problem.reference());
        self.omega = omega;
        self.valid = true;
        Ok(())
    }

    /// The QR kernel chosen (`Banded` or `Sparse`).
    pub fn backend(&self) -> QrBackend {
        self.qr.backend()
    }

    /// The constraint weight `omega`.
    pub fn omega(&self) -> f64 {
        self.omega
    }
}

impl LteSolver for WeightedSolver {
    fn reference(&self) -> &Trajectory {
        &self.reference
    }

    fn set_target(&mut self, id: ConstraintId, target: &[f64]) -> Result<()> {
        let m = self.reference.dim();
        let count = self.sys.rhs.len() / m - self.n_op_rows;
        if id.0 >= count {
            return Err(LteError::UnknownConstraint { id: id.0, count });
        }
        check_target(target, m)?;
        let row = self.n_op_rows + id.0;
        for (dst, &v) in self.sys.rhs[row * m..(row + 1) * m].iter_mut().zip(target) {
            *dst = self.omega * v;
        }
        Ok(())
    }

    fn delta(&self) -> &[f64] {
        &self.sys.rhs[..self.n_op_rows * self.reference.dim()]
    }

    fn delta_mut(&mut self) -> &mut [f64] {
        let k = self.n_op_rows * self.reference.dim();
        &mut self.sys.rhs[..k]
    }

    fn row_spans(&self) -> &[(usize, usize)] {
        &self.spans
    }

    fn solve_into(&mut self, out: &mut [f64]) -> Result<()> {
        if !self.valid {
            return Err(LteError::NotFactorized);
        }
        check_out(out, self.reference.points().len())?;
        self.qr.solve(&self.sys.rhs, out)
    }
}
