//! An LTE problem: a reference trajectory, its local path properties and constraints.

use crate::constraint::{Constraint, ConstraintId, check_conflicts, conflict};
use crate::error::{LteError, Result, check_weight};
use crate::operator::OperatorSpec;
use crate::rows::RowSystem;
use crate::solve::{EliminatedSolver, FreeFactor, LteSolver, QrBackend, WeightedSolver};
use crate::trajectory::Trajectory;

/// `min ||L P_s - Delta||` subject to `P_bar P_s = C_bar` (2.3), with `Delta = L P_ref`.
#[derive(Debug, Clone)]
pub struct LteProblem {
    reference: Trajectory,
    operator: OperatorSpec,
    constraints: Vec<Constraint>,
    /// Target buffers of constraints dropped by [`LteProblem::repin`], reused by the next.
    spare_targets: Vec<Vec<f64>>,
}

impl LteProblem {
    /// Validates the operator against the reference (weights > 0, enough points).
    pub fn new(reference: Trajectory, operator: OperatorSpec) -> Result<Self> {
        operator.validate(reference.len())?;
        Ok(Self { reference, operator, constraints: Vec::new(), spare_targets: Vec::new() })
    }

    /// Adds a constraint; rejects out-of-range indices, wrong target length, NaN/inf, duplicates
    /// and contradictions with a typed error.
    pub fn add(&mut self, c: Constraint) -> Result<ConstraintId> {
        c.coefficients(self.constraints.len(), &self.reference)?;
        check_conflicts(&self.constraints, &c)?;
        self.constraints.push(c);
        Ok(ConstraintId(self.constraints.len() - 1))
    }

    /// Convenience: positional constraint `p_index = target` (2.5).
    pub fn pin(&mut self, index: usize, target: &[f64]) -> Result<ConstraintId> {
        self.add(Constraint::Position { index, target: target.to_vec() })
    }

    /// Replaces every constraint by the positional pins `pins` (`(index, target)`; handles
    /// `ConstraintId(0)..ConstraintId(pins.len() - 1)` in this order), reusing the storage of
    /// the constraints replaced: the replanning case where the pinned points move or change in
    /// number. Nothing is allocated once the problem has held as many positional constraints.
    /// Checks like [`LteProblem::pin`] (index, target length, finiteness, duplicates and
    /// contradictions) before changing anything: on error the problem is unchanged.
    pub fn repin(&mut self, pins: &[(usize, &[f64])]) -> Result<()> {
        let (n, m) = (self.reference.len(), self.reference.dim());
        for (k, &(index, target)) in pins.iter().enumerate() {
            if target.len() != m {
                return Err(LteError::ShapeMismatch { what: "constraint target", expected: m, got: target.len() });
            }
            if let Some(d) = target.iter().position(|v| !v.is_finite()) {
                // Row `k`: the pin's place in the set.
                return Err(LteError::NonFinite {
                    what: "repin target (row: the pin's place in the set)",
                    row: k,
                    col: d,
                    value: target[d],
                });
            }
            if index >= n {
                return Err(LteError::IndexOutOfRange { what: "positional constraint point", index, len: n });
            }
            if let Some(&(_, first)) = pins[..k].iter().find(|(i, _)| *i == index) {
                return Err(conflict("positional", index, first, target));
            }
        }
        while self.constraints.len() > pins.len() {
            if let Some(Constraint::Position { target, .. }) = self.constraints.pop() {
                self.spare_targets.push(target);
            }
        }
        for (k, &(index, target)) in pins.iter().enumerate() {
            let spare = &mut self.spare_targets;
            let mut buffer = || {
                let mut t = spare.pop().unwrap_or_default();
                t.clear();
                t.extend_from_slice(target);
                t
            };
            match self.constraints.get_mut(k) {
                Some(Constraint::Position { index: i, target: t }) => {
                    *i = index;
                    t.clear();
                    t.extend_from_slice(target);
                }
                Some(other) => *other = Constraint::Position { index, target: buffer() },
                None => {
                    let target = buffer();
                    self.constraints.push(Constraint::Position { index, target });
                }
            }
        }
        Ok(())
    }

    /// The reference trajectory.
    pub fn reference(&self) -> &Trajectory {
        &self.reference
    }

    /// The operator stack.
    pub fn operator(&self) -> &OperatorSpec {
        &self.operator
    }

    /// The constraints in handle order.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// Factorizes the weighted form (2.4) with `Omega = omega I` by QR: banded Givens QR for
    /// banded row sets, faer sparse QR otherwise ([`QrBackend::Auto`]).
    pub fn weighted(&self, omega: f64) -> Result<WeightedSolver> {
        self.weighted_with(omega, QrBackend::Auto)
    }

    /// One-shot batch solve of the weighted form (2.4): the same result as
    /// `self.weighted(omega)?.solve()` (same banded square-root-free Givens QR), without
    /// keeping a factorization: operator rows are generated as they are consumed and the
    /// right-hand side is rotated with them, so only the band `R` and the output are stored.
    /// Use [`LteProblem::weighted`] when the targets will change (replanning).
    pub fn solve_weighted(&self, omega: f64) -> Result<Trajectory> {
        let mut out = vec![0.0; self.reference.points().len()];
        self.solve_weighted_into(omega, &mut out)?;
        Ok(self.reference.with_points(out))
    }

    /// [`LteProblem::solve_weighted`] into `out` (`(n, m)` row-major). For the uniform graph
    /// Laplacian or a finite difference with positional constraints the answer is computed in
    /// closed form (the correction is a discrete spline in the index, `solve/closed_form.rs`:
    /// one pass over the output, no factorization); otherwise by the streamed banded QR
    /// ([`LteProblem::solve_weighted_qr_into`]).
    pub fn solve_weighted_into(&self, omega: f64, out: &mut [f64]) -> Result<()> {
        check_weight("omega", omega)?;
        crate::solve::check_out(out, self.reference.points().len())?;
        if !crate::solve::solve_closed_form_into(self, crate::solve::Limit::Weighted(omega), out)? {
            self.solve_weighted_qr_into(omega, out)?;
        }
        Ok(())
    }

    /// The one-shot weighted solve by the streamed banded Givens QR for every operator (what
    /// [`LteProblem::solve_weighted_into`] falls back to; the benchmarks compare both). Rows
    /// wider than the streamed kernel handles (bandwidth above 4, `m > 3`) go through
    /// [`LteProblem::weighted`].
    pub fn solve_weighted_qr_into(&self, omega: f64, out: &mut [f64]) -> Result<()> {
        check_weight("omega", omega)?;
        crate::solve::check_out(out, self.reference.points().len())?;
        if !crate::solve::solve_weighted_into(self, omega, out)? {
            self.weighted(omega)?.solve_into(out)?;
        }
        Ok(())
    }

    /// One-shot solve of the exact limit `Omega -> infinity` (positional constraints met
    /// exactly): the same answer as `self.eliminated()?.solve()`, in closed form where
    /// [`LteProblem::solve_weighted_into`] has one, else through [`LteProblem::eliminated`].
    pub fn solve_exact(&self) -> Result<Trajectory> {
        let mut out = vec![0.0; self.reference.points().len()];
        self.solve_exact_into(&mut out)?;
        Ok(self.reference.with_points(out))
    }

    /// [`LteProblem::solve_exact`] into `out` (`(n, m)` row-major).
    pub fn solve_exact_into(&self, out: &mut [f64]) -> Result<()> {
        crate::solve::check_out(out, self.reference.points().len())?;
        if !crate::solve::solve_closed_form_into(self, crate::solve::Limit::Exact, out)? {
            self.eliminated()?.solve_into(out)?;
        }
        Ok(())
    }

    /// As [`LteProblem::weighted`] with a chosen QR kernel.
    pub fn weighted_with(&self, omega: f64, backend: QrBackend) -> Result<WeightedSolver> {
        check_weight("omega", omega)?;
        WeightedSolver::new(self, omega, backend)
    }

    /// Factorizes the exact limit `Omega -> infinity`: positional constraints are eliminated,
    /// other constraints are met exactly through a Schur complement, and the free part is
    /// solved by banded Givens QR ([`FreeFactor::Qr`]).
    pub fn eliminated(&self) -> Result<EliminatedSolver> {
        EliminatedSolver::new(self, FreeFactor::Qr)
    }

    /// As [`LteProblem::eliminated`] with a chosen factorization of the free part.
    pub fn eliminated_with(&self, how: FreeFactor) -> Result<EliminatedSolver> {
        EliminatedSolver::new(self, how)
    }

    /// Operator rows over all points with `Delta = L P_ref` as right-hand side.
    /// Room for the constraint rows is reserved up front so appending them does not copy.
    pub(crate) fn operator_rows(&self) -> Result<(RowSystem, Vec<(usize, usize)>)> {
        let mut sys = RowSystem::new(self.reference.len(), self.reference.dim());
        let mut spans = Vec::new();
        self.operator_rows_into(&mut sys, &mut spans)?;
        Ok((sys, spans))
    }

    /// The weighted system `[L; omega P_bar]`, `[Delta; omega C_bar]` (2.4) into `sys` (storage
    /// reused); returns the number of operator rows (they come first).
    pub(crate) fn weighted_rows_into(
        &self,
        omega: f64,
        sys: &mut RowSystem,
        spans: &mut Vec<(usize, usize)>,
        coeffs: &mut Vec<(usize, f64)>,
    ) -> Result<usize> {
        self.operator_rows_into(sys, spans)?;
        let n_op_rows = sys.nrows();
        for (id, c) in self.constraints.iter().enumerate() {
            c.coefficients_into(id, &self.reference, coeffs)?;
            let target = c.target();
            sys.push_with_rhs(coeffs.iter().map(|&(i, v)| (i, omega * v)), |d| omega * target[d]);
        }
        Ok(n_op_rows)
    }

    /// Operator rows into `sys` and `spans` (both cleared first, storage reused).
    pub(crate) fn operator_rows_into(&self, sys: &mut RowSystem, spans: &mut Vec<(usize, usize)>) -> Result<()> {
        sys.clear(self.reference.len(), self.reference.dim());
        spans.clear();
        // One reservation for operator and constraint rows, so appending does not copy.
        let (rows, nnz) = self.operator.row_counts(self.reference.len());
        let k = self.constraints.len();
        sys.reserve(rows + k, nnz + 3 * k);
        self.operator.append_rows(&self.reference, |i| i, sys, spans)
    }
}
