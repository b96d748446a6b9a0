//! The one error type of the crate.

use thiserror::Error;

/// Everything that can go wrong in `mimic-lte`. Messages name the culprit and what was expected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LteError {
    /// A coordinate, timestamp or target is NaN or infinite.
    #[error("{what} has a non-finite value {value} at row {row}, column {col}; expected a finite number")]
    NonFinite { what: &'static str, row: usize, col: usize, value: f64 },
    /// A buffer does not have the length its shape implies.
    #[error("{what} has length {got}; expected {expected}")]
    ShapeMismatch { what: &'static str, expected: usize, got: usize },
    /// The dimension m must be at least 1.
    #[error("dimension m = {m} is invalid; expected m >= 1")]
    InvalidDimension { m: usize },
    /// Too few sampling points for the requested operator or method.
    #[error("{what} needs at least {needed} sampling points; the trajectory has {n}")]
    TooFewPoints { what: &'static str, needed: usize, n: usize },
    /// Timestamps must increase strictly.
    #[error("timestamps must increase strictly: t[{index}] = {current} follows t[{}] = {previous}", index - 1)]
    NonIncreasingTime { index: usize, previous: f64, current: f64 },
    /// A sampling-point (or agent) index points outside the trajectory.
    #[error("{what} index {index} is out of range; expected 0 <= index < {len}")]
    IndexOutOfRange { what: &'static str, index: usize, len: usize },
    /// A weight is zero, negative or not finite.
    #[error("weight {what} = {value} is invalid; expected a finite value > 0")]
    InvalidWeight { what: &'static str, value: f64 },
    /// The same constraint was given twice with the same target.
    #[error("duplicate {kind} constraint at sampling point {index}; give each constraint once")]
    DuplicateConstraint { kind: &'static str, index: usize },
    /// The same constraint was given twice with different targets.
    #[error("contradictory {kind} constraints at sampling point {index}: targets differ in dimension {dim} ({first} vs {second})")]
    ContradictoryConstraints { kind: &'static str, index: usize, dim: usize, first: f64, second: f64 },
    /// A constraint row has no coefficient or a coefficient that is not finite.
    #[error("constraint {id} is malformed: {reason}")]
    MalformedConstraint { id: usize, reason: &'static str },
    /// The stacked system does not determine every unknown (e.g. L2 alone with fewer than two pins).
    #[error(
        "the system does not determine unknown {column} (sampling point {point}); add positional constraints or an L0 term to the operator"
    )]
    Underdetermined { column: usize, point: usize },
    /// Hard (eliminated) constraints are linearly dependent on each other or on the pins.
    #[error(
        "hard constraint {id} is linearly dependent on the pinned points or on other hard constraints; drop it or use the weighted solver"
    )]
    DependentConstraints { id: usize },
    /// An operator or method argument is out of its valid range.
    #[error("{what} = {value} is invalid; expected {expected}")]
    InvalidParameter { what: &'static str, value: f64, expected: &'static str },
    /// Several trajectories that must share a shape do not.
    #[error("agent {agent} has {got} (n, m) = {got_shape:?}; expected {expected:?} like agent 0")]
    AgentShapeMismatch { agent: usize, got: &'static str, got_shape: (usize, usize), expected: (usize, usize) },
    /// The last refactorization failed, so there is nothing to solve with.
    #[error("the solver has no valid factorization (its last refactor failed); refactor successfully before solving")]
    NotFactorized,
    /// A constraint handle does not belong to this solver.
    #[error("constraint handle {id} is unknown; the solver has {count} constraints")]
    UnknownConstraint { id: usize, count: usize },
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, LteError>;

/// Checks that every value of a row-major `(rows, cols)` buffer is finite.
pub(crate) fn check_finite(what: &'static str, data: &[f64], cols: usize) -> Result<()> {
    // Branch-free scan by blocks (vectorizes); the culprit is located only on failure.
    const BLOCK: usize = 64;
    let Some(block) = data.chunks(BLOCK).position(|c| !c.iter().fold(true, |ok, v| ok & v.is_finite())) else {
        return Ok(());
    };
    for (k, &v) in data.iter().enumerate().skip(block * BLOCK) {
        if !v.is_finite() {
            return Err(LteError::NonFinite { what, row: k / cols.max(1), col: k % cols.max(1), value: v });
        }
    }
    Ok(())
}

/// Checks one weight: finite and strictly positive.
pub(crate) fn check_weight(what: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 { Ok(()) } else { Err(LteError::InvalidWeight { what, value }) }
}
