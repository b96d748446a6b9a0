//! The weighted LTE solve (2.4): `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]` by banded
//! Givens QR (no normal equations, so large `omega` does not square the condition number).

use super::{LsqFactor, LteSolver, QrBackend, check_out, check_target};
use crate::error::{LteError, Result};
use crate::problem::{ConstraintId, LteProblem};
use crate::trajectory::Trajectory;

/// Factorized weighted problem. Rows: operator rows first, then one row per constraint.
#[derive(Debug)]
pub struct WeightedSolver {
    reference: Trajectory,
    qr: LsqFactor,
    /// Full right-hand side `(rows, m)`: `[Delta; omega C_bar]`.
    rhs: Vec<f64>,
    spans: Vec<(usize, usize)>,
    n_op_rows: usize,
    omega: f64,
}

impl WeightedSolver {
    pub(crate) fn new(problem: &LteProblem, omega: f64, backend: QrBackend) -> Result<Self> {
        let (mut sys, spans) = problem.operator_rows()?;
        let n_op_rows = sys.nrows();
        for (id, c) in problem.constraints().iter().enumerate() {
            let coeffs = c.coefficients(id, problem.reference())?;
            let t: Vec<f64> = c.target().iter().map(|v| omega * v).collect();
            sys.push(coeffs.into_iter().map(|(i, v)| (i, omega * v)), &t);
        }
        let qr = LsqFactor::factor(&sys, backend, &|c| c)?;
        Ok(Self {
            reference: problem.reference().clone(),
            qr,
            rhs: sys.rhs,
            spans,
            n_op_rows,
            omega,
        })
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
        let count = self.rhs.len() / m - self.n_op_rows;
        if id.0 >= count {
            return Err(LteError::UnknownConstraint { id: id.0, count });
        }
        check_target(target, m)?;
        let row = self.n_op_rows + id.0;
        for (dst, &v) in self.rhs[row * m..(row + 1) * m].iter_mut().zip(target) {
            *dst = self.omega * v;
        }
        Ok(())
    }

    fn delta(&self) -> &[f64] {
        &self.rhs[..self.n_op_rows * self.reference.dim()]
    }

    fn delta_mut(&mut self) -> &mut [f64] {
        let k = self.n_op_rows * self.reference.dim();
        &mut self.rhs[..k]
    }

    fn row_spans(&self) -> &[(usize, usize)] {
        &self.spans
    }

    fn solve_into(&mut self, out: &mut [f64]) -> Result<()> {
        check_out(out, self.reference.points().len())?;
        self.qr.solve(&self.rhs, out)
    }
}
