//! Typed errors of the volleyball units: why a throw gets no hit, and bad geometry.

use thiserror::Error;

/// Why the hit planner answers "no hit" for a throw (counted, never a crash). The numeric
/// [`NoHit::code`] is what the unit outputs as `no_hit_reason`.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum NoHit {
    /// The predicted flight never crosses the hit circle on the allowed arc inside the
    /// workspace within the look-ahead horizon.
    #[error("the puck does not cross the hit circle on the reachable arc within {horizon_s} s")]
    NoCrossing { horizon_s: f64 },
    /// The crossing comes sooner than the shortest hitting motion allows.
    #[error("the puck reaches the hit point in {available_s:.3} s, the shortest hitting motion takes {needed_s:.3} s")]
    TooLate { available_s: f64, needed_s: f64 },
    /// The impact model (A.2) has no solution: the plate would not approach the puck.
    #[error("the plate cannot reach the outgoing velocity: relative normal velocity {relative_normal:.3} m/s is not an approach")]
    NoApproach { relative_normal: f64 },
    /// The outgoing parabola through the two waypoints does not exist from this hit point.
    #[error("no outgoing parabola from ({x:.3}, {y:.3}) through both waypoints")]
    NoOutgoingParabola { x: f64, y: f64 },
    /// The required plate speed exceeds the limit.
    #[error("the hit needs a plate speed of {speed:.2} m/s, the limit is {limit:.2} m/s")]
    PlateTooFast { speed: f64, limit: f64 },
    /// The arm cannot follow the deformed motion (out of reach or a joint limit).
    #[error("the deformed motion leaves the arm's reach or joint limits at t = {t:.3} s (joint {joint})")]
    Kinematics { t: f64, joint: usize },
    /// The convex-hull collision avoidance did not clear the workspace boundary.
    #[error("the convex hulls still cross the workspace boundary by {penetration:.4} m after {iterations} shifts")]
    Boundary { penetration: f64, iterations: usize },
}

impl NoHit {
    /// Stable numeric code (1-based) for the `no_hit_reason` output.
    pub fn code(&self) -> i64 {
        match self {
            NoHit::NoCrossing { .. } => 1,
            NoHit::TooLate { .. } => 2,
            NoHit::NoApproach { .. } => 3,
            NoHit::NoOutgoingParabola { .. } => 4,
            NoHit::PlateTooFast { .. } => 5,
            NoHit::Kinematics { .. } => 6,
            NoHit::Boundary { .. } => 7,
        }
    }
}

/// Bad configuration of the volleyball planner or tracker.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VolleyError {
    #[error("{what} must be finite, got {value}")]
    NotFinite { what: &'static str, value: f64 },
    #[error("{what} must be {expected}, got {value}")]
    OutOfRange { what: &'static str, expected: &'static str, value: f64 },
    #[error("{what} needs {expected} values, got {got}")]
    WrongLength { what: &'static str, expected: usize, got: usize },
    #[error("the reference: {0}")]
    Reference(String),
}

pub type Result<T> = std::result::Result<T, VolleyError>;

/// `Ok(x)` if finite, else [`VolleyError::NotFinite`] naming `what`.
pub(crate) fn finite(what: &'static str, x: f64) -> Result<f64> {
    if x.is_finite() { Ok(x) } else { Err(VolleyError::NotFinite { what, value: x }) }
}
