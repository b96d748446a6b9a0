//! What a master asks of a unit: one variant per lifecycle call, plus a combined step.

use mimic_cosim::{Duration, InitConfig, Time};
use serde::{Deserialize, Serialize};

use crate::typed::{Assign, TypedRefs};

/// A request from the master to a unit. The variant order is the wire tag (u32): never
/// reorder, only append, and bump [`crate::PROTOCOL_VERSION`] on any change.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Request {
    /// Tag 0. Opens a session with the unit `unit` of system `system` for the master's run
    /// `run` (a random id the master draws at start); answered by [`crate::Reply::Hello`].
    /// An unclaimed server that answers it serves that run only, on the run's own keys
    /// ([`crate::keys::UnitKeys::for_run`]), until the run's master terminates it or is gone.
    Hello { protocol_version: u32, system: String, unit: String, run: String },
    /// Tag 1. Asks for the model description again; answered by [`crate::Reply::Description`].
    Describe,
    /// Tag 2. `enter_initialization`.
    EnterInitialization { start_ns: Time, stop_ns: Option<Time>, tolerance: Option<f64>, early_return_allowed: bool },
    /// Tag 3. `exit_initialization`.
    ExitInitialization,
    /// Tag 4. `get_*` of every listed variable; answered by [`crate::Reply::Values`].
    Get(TypedRefs),
    /// Tag 5. `set_*` of every listed variable.
    Set(Assign),
    /// Tag 6. Sets `inputs`, calls `do_step(t_ns, dt_ns)`, then reads `outputs`: one round
    /// trip per communication step; answered by [`crate::Reply::StepDone`].
    Step { inputs: Assign, t_ns: Time, dt_ns: Duration, outputs: TypedRefs },
    /// Tag 7. `save_state(slot)`.
    SaveState { slot: u32 },
    /// Tag 8. `restore_state(slot)`.
    RestoreState { slot: u32 },
    /// Tag 9. `serialize_state(slot)`; answered by [`crate::Reply::State`].
    SerializeState { slot: u32 },
    /// Tag 10. `deserialize_state(slot, bytes)`.
    DeserializeState {
        slot: u32,
        #[serde(with = "crate::bytes::one")]
        bytes: Vec<u8>,
    },
    /// Tag 11. `terminate`.
    Terminate,
}

impl Request {
    /// Every variant's name, in tag order.
    pub const NAMES: [&'static str; 12] = [
        "Hello",
        "Describe",
        "EnterInitialization",
        "ExitInitialization",
        "Get",
        "Set",
        "Step",
        "SaveState",
        "RestoreState",
        "SerializeState",
        "DeserializeState",
        "Terminate",
    ];

    /// This variant's wire tag.
    pub fn tag(&self) -> u32 {
        match self {
            Request::Hello { .. } => 0,
            Request::Describe => 1,
            Request::EnterInitialization { .. } => 2,
            Request::ExitInitialization => 3,
            Request::Get(_) => 4,
            Request::Set(_) => 5,
            Request::Step { .. } => 6,
            Request::SaveState { .. } => 7,
            Request::RestoreState { .. } => 8,
            Request::SerializeState { .. } => 9,
            Request::DeserializeState { .. } => 10,
            Request::Terminate => 11,
        }
    }

    /// This variant's name (as in [`Request::NAMES`] and the JSON of the test vectors).
    pub fn name(&self) -> &'static str {
        Self::NAMES[self.tag() as usize]
    }

    /// The unit call this request performs, for error messages such as
    /// [`mimic_cosim::UnitError::Timeout`].
    pub fn call(&self) -> &'static str {
        match self {
            Request::Hello { .. } => "hello",
            Request::Describe => "description",
            Request::EnterInitialization { .. } => "enter_initialization",
            Request::ExitInitialization => "exit_initialization",
            Request::Get(_) => "get",
            Request::Set(_) => "set",
            Request::Step { .. } => "do_step",
            Request::SaveState { .. } => "save_state",
            Request::RestoreState { .. } => "restore_state",
            Request::SerializeState { .. } => "serialize_state",
            Request::DeserializeState { .. } => "deserialize_state",
            Request::Terminate => "terminate",
        }
    }

    /// The `EnterInitialization` request for `config`.
    pub fn enter_initialization(config: &InitConfig) -> Self {
        Request::EnterInitialization {
            start_ns: config.start,
            stop_ns: config.stop,
            tolerance: config.tolerance,
            early_return_allowed: config.early_return_allowed,
        }
    }

    /// The init configuration carried by an `EnterInitialization` request.
    pub fn init_config(&self) -> Option<InitConfig> {
        match *self {
            Request::EnterInitialization { start_ns, stop_ns, tolerance, early_return_allowed } => {
                Some(InitConfig { start: start_ns, stop: stop_ns, tolerance, early_return_allowed })
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn init_config_round_trips_through_the_request() {
        let c = InitConfig { start: Time(5), stop: Some(Time(9)), tolerance: None, early_return_allowed: true };
        let r = Request::enter_initialization(&c);
        assert_eq!(r.init_config(), Some(c));
        assert_eq!(r.call(), "enter_initialization");
        assert_eq!(Request::Terminate.init_config(), None);
        assert_eq!(Request::Terminate.name(), "Terminate");
    }
}
