//! Why a run stopped.

use crate::time::Time;
use crate::unit::UnitError;

#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("unit '{unit}' failed in {call} at t = {at} (last completed communication point: {last_completed}): {error}")]
    Unit { unit: String, call: &'static str, at: Time, last_completed: Time, error: UnitError },
    #[error("unit '{unit}': output '{variable}' is {value} after the step to {at} (last completed communication point: {last_completed})")]
    NotFinite { unit: String, variable: String, value: f64, at: Time, last_completed: Time },
    #[error("unit '{unit}' discarded the step from {at}; the {algorithm} algorithm cannot retry a step (use algorithm = \"variable\" with units that can save state)")]
    Discarded { unit: String, at: Time, algorithm: &'static str },
    #[error("the variable-step algorithm needed a step below min_step = {min} at t = {at} (coupling error {ratio:.3e} times the tolerance)")]
    StepTooSmall { at: Time, min: crate::time::Duration, ratio: f64 },
    #[error("recorder '{file}': {source}")]
    Recorder { file: String, source: std::io::Error },
    #[error("the run is at its stop time {stop}; there is no further step")]
    AtStop { stop: Time },
}

impl RunError {
    /// The unit the error names, if any.
    pub fn unit(&self) -> Option<&str> {
        match self {
            RunError::Unit { unit, .. } | RunError::NotFinite { unit, .. } | RunError::Discarded { unit, .. } => Some(unit),
            _ => None,
        }
    }
}
