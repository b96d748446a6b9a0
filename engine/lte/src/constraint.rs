//! Constraints as linear rows `P_bar P = C_bar` (Sec. 2.4): positional (2.5), finite-difference
//! (velocity, acceleration; Sec. 2.5 "Interpretation") and general linear rows.

use crate::error::{LteError, Result, check_finite};
use crate::trajectory::Trajectory;

/// Handle of a constraint inside a problem and the solvers built from it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ConstraintId(pub usize);

/// One constraint on a single trajectory; every target has `m` entries.
#[derive(Debug, Clone, PartialEq)]
pub enum Constraint {
    /// `p_i = c` (2.5).
    Position { index: usize, target: Vec<f64> },
    /// Backward-difference velocity `(p_i - p_{i-1}) / (t_i - t_{i-1}) = v` (2.7 scaled by the
    /// time step, Sec. 2.5). Needs `index >= 1`.
    Velocity { index: usize, target: Vec<f64> },
    /// Three-point acceleration at `i` (`1 <= i <= n-2`), exact for quadratics on non-uniform
    /// grids: `2 [ (p_{i+1}-p_i)/h_2 - (p_i-p_{i-1})/h_1 ] / (h_1 + h_2) = a`, which is
    /// `(p_{i+1} - 2 p_i + p_{i-1}) / dt^2` (2.9) for equitemporal points.
    Acceleration { index: usize, target: Vec<f64> },
    /// A general row `sum_k coeff_k p_{point_k} = target`; points ascending and distinct.
    Linear { entries: Vec<(usize, f64)>, target: Vec<f64> },
}

impl Constraint {
    /// Short name used in error messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Constraint::Position { .. } => "positional",
            Constraint::Velocity { .. } => "velocity",
            Constraint::Acceleration { .. } => "acceleration",
            Constraint::Linear { .. } => "linear",
        }
    }

    /// The target `(m,)`.
    pub fn target(&self) -> &[f64] {
        match self {
            Constraint::Position { target, .. }
            | Constraint::Velocity { target, .. }
            | Constraint::Acceleration { target, .. }
            | Constraint::Linear { target, .. } => target,
        }
    }

    /// The sampling point a point-wise constraint refers to.
    pub(crate) fn index(&self) -> Option<usize> {
        match self {
            Constraint::Position { index, .. } | Constraint::Velocity { index, .. } | Constraint::Acceleration { index, .. } => {
                Some(*index)
            }
            Constraint::Linear { .. } => None,
        }
    }

    /// The row coefficients `(point, value)` in ascending point order, validated against `traj`.
    pub(crate) fn coefficients(&self, id: usize, traj: &Trajectory) -> Result<Vec<(usize, f64)>> {
        let mut out = Vec::with_capacity(3);
        self.coefficients_into(id, traj, &mut out)?;
        Ok(out)
    }

    /// [`Constraint::coefficients`] into `out` (cleared first; no allocation once `out` has
    /// room: the refactorization path of a replanning solver).
    pub(crate) fn coefficients_into(&self, id: usize, traj: &Trajectory, out: &mut Vec<(usize, f64)>) -> Result<()> {
        out.clear();
        let n = traj.len();
        let t = traj.times();
        let m = traj.dim();
        if self.target().len() != m {
            return Err(LteError::ShapeMismatch { what: "constraint target", expected: m, got: self.target().len() });
        }
        check_finite("constraint target", self.target(), m)?;
        let range = |index: usize, lo: usize, hi_excl: usize, what| {
            if index < lo || index >= hi_excl { Err(LteError::IndexOutOfRange { what, index, len: hi_excl }) } else { Ok(()) }
        };
        match *self {
            Constraint::Position { index, .. } => {
                range(index, 0, n, "positional constraint point")?;
                out.push((index, 1.0));
            }
            Constraint::Velocity { index, .. } => {
                if n < 2 {
                    return Err(LteError::TooFewPoints { what: "velocity constraint", needed: 2, n });
                }
                range(index, 1, n, "velocity constraint point (needs 1 <= index)")?;
                let h = t[index] - t[index - 1];
                out.extend_from_slice(&[(index - 1, -1.0 / h), (index, 1.0 / h)]);
            }
            Constraint::Acceleration { index, .. } => {
                if n < 3 {
                    return Err(LteError::TooFewPoints { what: "acceleration constraint", needed: 3, n });
                }
                range(index, 1, n - 1, "acceleration constraint point (needs 1 <= index)")?;
                let h1 = t[index] - t[index - 1];
                let h2 = t[index + 1] - t[index];
                let s = 2.0 / (h1 + h2);
                out.extend_from_slice(&[(index - 1, s / h1), (index, -s * (1.0 / h1 + 1.0 / h2)), (index + 1, s / h2)]);
            }
            Constraint::Linear { ref entries, .. } => {
                if entries.is_empty() {
                    return Err(LteError::MalformedConstraint { id, reason: "a linear constraint needs at least one coefficient" });
                }
                for (k, &(p, v)) in entries.iter().enumerate() {
                    range(p, 0, n, "linear constraint point")?;
                    if !v.is_finite() {
                        return Err(LteError::MalformedConstraint { id, reason: "coefficients must be finite" });
                    }
                    if k > 0 && p <= entries[k - 1].0 {
                        return Err(LteError::MalformedConstraint { id, reason: "points must be ascending and distinct" });
                    }
                }
                out.extend_from_slice(entries);
            }
        }
        Ok(())
    }
}

/// Rejects duplicate (same kind, same point, same target) and contradictory (same kind and
/// point, different target) point-wise constraints. `existing` are already accepted.
pub(crate) fn check_conflicts(existing: &[Constraint], new: &Constraint) -> Result<()> {
    let Some(index) = new.index() else {
        return Ok(());
    };
    for c in existing {
        if std::mem::discriminant(c) == std::mem::discriminant(new) && c.index() == Some(index) {
            return Err(conflict(new.kind(), index, c.target(), new.target()));
        }
    }
    Ok(())
}

/// The error for two `kind` constraints at the same point: contradictory (naming the first
/// dimension where the targets differ) or duplicate.
pub(crate) fn conflict(kind: &'static str, index: usize, first: &[f64], second: &[f64]) -> LteError {
    match first.iter().zip(second).position(|(a, b)| a != b) {
        Some(dim) => LteError::ContradictoryConstraints { kind, index, dim, first: first[dim], second: second[dim] },
        None => LteError::DuplicateConstraint { kind, index },
    }
}
