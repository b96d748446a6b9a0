//! Why a run stopped: [`RunError`], with the unit, the call and the time it happened at.

use crate::time::Time;
use crate::unit::UnitError;

/// Why a run (or one step of it) stopped. Every variant carries what a user needs to find
/// the cause; after any of them, [`crate::Master::finish`] still flushes the recorders and
/// terminates the units.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A unit call returned an error.
    #[error("unit '{unit}' failed in {call} at t = {at} (last completed communication point: {last_completed}): {error}")]
    Unit {
        /// The unit's instance name.
        unit: String,
        /// The call that failed (`"do_step"`, `"set inputs"`, `"enter_initialization"`, ...).
        call: &'static str,
        /// The time of the call (the start of the failed step).
        at: Time,
        /// The last communication point the whole system completed.
        last_completed: Time,
        /// What the unit reported.
        error: UnitError,
    },
    /// A unit reported a NaN or infinite f64 output (after initialization or a step).
    #[error("unit '{unit}': output '{variable}' is {value} after the step to {at} (last completed communication point: {last_completed})")]
    NotFinite {
        /// The unit's instance name.
        unit: String,
        /// The output, `var` or `var[i]`.
        variable: String,
        /// The value it had.
        value: f64,
        /// The time the output was read at.
        at: Time,
        /// The last communication point the whole system completed.
        last_completed: Time,
    },
    /// A unit discarded a step ([`crate::StepOutcome::Discard`]) under a fixed-step
    /// algorithm, which cannot retry.
    #[error(
        "unit '{unit}' discarded the step from {at}; the {algorithm} algorithm cannot retry a step (use algorithm = \"variable\" with units that can save state)"
    )]
    Discarded {
        /// The unit's instance name.
        unit: String,
        /// The start of the discarded step.
        at: Time,
        /// The algorithm's name ([`crate::Algorithm::name`]).
        algorithm: &'static str,
    },
    /// The variable-step algorithm rejected a step of `min_step` or less.
    #[error(
        "the variable-step algorithm needed a step below min_step = {min} at t = {at} (coupling error {ratio:.3e} times the tolerance)"
    )]
    StepTooSmall {
        /// The start of the rejected step.
        at: Time,
        /// The configured `min_step`.
        min: crate::time::Duration,
        /// The error estimate over the tolerance of the last attempt (4 for a discard).
        ratio: f64,
    },
    /// Creating, writing or flushing a recorder file failed.
    #[error("recorder '{file}': {source}")]
    Recorder {
        /// The file's path.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// [`crate::Master::advance`] was called at the stop time.
    #[error("the run is at its stop time {stop}; there is no further step")]
    AtStop {
        /// The stop time.
        stop: Time,
    },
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
