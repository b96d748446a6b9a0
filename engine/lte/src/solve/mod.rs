//! Solvers of the LTE least-squares problem and the common interface they share.

mod band_cholesky;
mod banded_qr;
mod closed_form;
mod eliminated;
mod givens;
mod lsq;
mod sparse_qr;
mod streamed;
mod weighted;

pub(crate) use band_cholesky::{BandCholesky, SymBand};
pub(crate) use banded_qr::BandedQr;
pub(crate) use closed_form::{Limit, solve_into as solve_closed_form_into};
pub use eliminated::{EliminatedSolver, FreeFactor};
pub(crate) use lsq::LsqFactor;
pub use lsq::{BAND_LIMIT, QrBackend};
pub(crate) use sparse_qr::SparseQr;
pub(crate) use streamed::solve_weighted_into;
pub use weighted::WeightedSolver;

use crate::constraint::ConstraintId;
use crate::error::{LteError, Result};
use crate::trajectory::Trajectory;

/// A factorized LTE problem. Targets and the operator right-hand side `Delta` may change;
/// every solve reuses the factorization (the replanning case) and does not allocate.
pub trait LteSolver {
    /// The reference trajectory the solver was built from.
    fn reference(&self) -> &Trajectory;

    /// Replaces the target of constraint `id` (length `m`).
    fn set_target(&mut self, id: ConstraintId, target: &[f64]) -> Result<()>;

    /// Current weighted operator right-hand side `Delta`, row-major `(rows, m)`.
    fn delta(&self) -> &[f64];

    /// Mutable `Delta` (ARAP rotates its rows).
    fn delta_mut(&mut self) -> &mut [f64];

    /// For every operator row, the first and last sampling point it touches.
    fn row_spans(&self) -> &[(usize, usize)];

    /// Solves into `out`, row-major `(n, m)`. Allocation free.
    fn solve_into(&mut self, out: &mut [f64]) -> Result<()>;

    /// Solves and returns a new trajectory with the reference timestamps.
    fn solve(&mut self) -> Result<Trajectory> {
        let mut out = vec![0.0; self.reference().points().len()];
        self.solve_into(&mut out)?;
        Ok(self.reference().with_points(out))
    }
}

/// Checks a target's length and values.
pub(crate) fn check_target(target: &[f64], m: usize) -> Result<()> {
    if target.len() != m {
        return Err(LteError::ShapeMismatch { what: "constraint target", expected: m, got: target.len() });
    }
    crate::error::check_finite("constraint target", target, m)
}

/// Checks an output buffer's length.
pub(crate) fn check_out(out: &[f64], expected: usize) -> Result<()> {
    if out.len() != expected {
        return Err(LteError::ShapeMismatch { what: "output buffer (n x m, row-major)", expected, got: out.len() });
    }
    Ok(())
}
