//! What a unit answers.

use mimic_cosim::{ModelDescription, Status, StepOutcome, Time, UnitError};
use serde::{Deserialize, Serialize};

use crate::typed::TypedValues;

/// How a remote `do_step` ended (mirrors [`StepOutcome`], which has no serde form).
/// Tags: `Complete` 0, `EarlyReturn` 1, `Discard` 2, `Terminate` 3 (appended: every
/// message of the earlier three tags keeps its bytes, so the protocol version stays).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Outcome {
    Complete,
    /// Stopped early at `t_ns` (the last successful time).
    EarlyReturn {
        t_ns: Time,
    },
    /// The step was rejected; the state is that at `t_ns`.
    Discard {
        t_ns: Time,
    },
    /// The unit asks to end the simulation at `t_ns`.
    Terminate {
        t_ns: Time,
    },
}

impl From<StepOutcome> for Outcome {
    fn from(o: StepOutcome) -> Self {
        match o {
            StepOutcome::Complete => Outcome::Complete,
            StepOutcome::EarlyReturn { last_successful_time } => Outcome::EarlyReturn { t_ns: last_successful_time },
            StepOutcome::Discard { last_successful_time } => Outcome::Discard { t_ns: last_successful_time },
            StepOutcome::Terminate { at } => Outcome::Terminate { t_ns: at },
        }
    }
}

impl From<Outcome> for StepOutcome {
    fn from(o: Outcome) -> Self {
        match o {
            Outcome::Complete => StepOutcome::Complete,
            Outcome::EarlyReturn { t_ns } => StepOutcome::EarlyReturn { last_successful_time: t_ns },
            Outcome::Discard { t_ns } => StepOutcome::Discard { last_successful_time: t_ns },
            Outcome::Terminate { t_ns } => StepOutcome::Terminate { at: t_ns },
        }
    }
}

/// A reply from a unit to the master. The variant order is the wire tag (u32): never
/// reorder, only append, and bump [`crate::PROTOCOL_VERSION`] on any change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Reply {
    /// Tag 0. Answers `Hello`: the unit's version and its description.
    Hello { protocol_version: u32, description: ModelDescription },
    /// Tag 1. Answers `Describe`.
    Description(ModelDescription),
    /// Tag 2. The call succeeded and returns nothing.
    Ok,
    /// Tag 3. Answers `Get`: the values of the requested variables.
    Values(TypedValues),
    /// Tag 4. Answers `Step`: how the step ended and the requested outputs after it.
    StepDone { outcome: Outcome, outputs: TypedValues },
    /// Tag 5. Answers `SerializeState`.
    State(#[serde(with = "crate::bytes::one")] Vec<u8>),
    /// Tag 6. The call failed.
    Error { status: Status, message: String },
}

impl Reply {
    /// Every variant's name, in tag order.
    pub const NAMES: [&'static str; 7] = ["Hello", "Description", "Ok", "Values", "StepDone", "State", "Error"];

    /// This variant's wire tag.
    pub fn tag(&self) -> u32 {
        match self {
            Reply::Hello { .. } => 0,
            Reply::Description(_) => 1,
            Reply::Ok => 2,
            Reply::Values(_) => 3,
            Reply::StepDone { .. } => 4,
            Reply::State(_) => 5,
            Reply::Error { .. } => 6,
        }
    }

    /// This variant's name (as in [`Reply::NAMES`] and the JSON of the test vectors).
    pub fn name(&self) -> &'static str {
        Self::NAMES[self.tag() as usize]
    }

    /// The error reply for a failed unit call: its FMI status and its message.
    pub fn from_unit_error(e: &UnitError) -> Self {
        Reply::Error { status: e.status(), message: e.to_string() }
    }

    /// The unit error an `Error` reply stands for on the master side: `Fatal` keeps its
    /// status (the `fatal:` prefix is not repeated); every other status is a failed call.
    pub fn unit_error(&self) -> Option<UnitError> {
        match self {
            Reply::Error { status: Status::Fatal, message } => {
                Some(UnitError::Fatal(message.strip_prefix("fatal: ").unwrap_or(message).to_string()))
            }
            Reply::Error { message, .. } => Some(UnitError::Failed(message.clone())),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outcome_mirrors_step_outcome() {
        for o in [
            StepOutcome::Complete,
            StepOutcome::EarlyReturn { last_successful_time: Time(3) },
            StepOutcome::Discard { last_successful_time: Time(4) },
        ] {
            assert_eq!(StepOutcome::from(Outcome::from(o)), o);
        }
    }

    #[test]
    fn unit_errors_survive_the_error_reply() {
        let fatal = UnitError::Fatal("solver diverged".into());
        let r = Reply::from_unit_error(&fatal);
        assert_eq!(r, Reply::Error { status: Status::Fatal, message: "fatal: solver diverged".into() });
        assert_eq!(r.unit_error(), Some(fatal));
        assert_eq!(r.unit_error().unwrap().to_string(), "fatal: solver diverged");

        let e = UnitError::Unsupported("get/set state");
        let r = Reply::from_unit_error(&e);
        assert_eq!(r.unit_error(), Some(UnitError::Failed("this unit does not support get/set state".into())));
        assert_eq!(Reply::Ok.unit_error(), None);
    }
}
