//! The one error type of the crate.

use thiserror::Error;

/// Everything that can go wrong in `mimic-plan`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// An obstacle parameter is NaN, infinite, negative or of the wrong dimension.
    #[error("invalid obstacle: {reason}")]
    InvalidObstacle { reason: &'static str },
    /// A planner parameter is out of range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter { name: &'static str, value: f64, reason: &'static str },
    /// Obstacle and trajectory dimensions disagree, or the dimension is not 2 or 3.
    #[error("dimension mismatch: expected {expected}, got {got}")]
    DimensionMismatch { expected: usize, got: usize },
    /// A fixed start or goal point lies inside an obstacle (no collision-free path exists).
    #[error("the fixed {which} point lies inside an obstacle (signed distance {distance})")]
    EndpointInCollision { which: &'static str, distance: f64 },
    /// The planner found no path to the goal within its iteration budget.
    #[error("no solution within {iterations} iterations ({nodes} tree nodes)")]
    NoSolution { iterations: usize, nodes: usize },
    /// The LTE layer rejected the problem.
    #[error("LTE: {0}")]
    Lte(#[from] mimic_lte::LteError),
}

/// `Result` with [`PlanError`].
pub type Result<T> = std::result::Result<T, PlanError>;
