//! The unit interface: FMI 3.0 co-simulation semantics in Rust.
//!
//! Lifecycle (see `fmu-spec/lifecycle.md`):
//!
//! ```text
//! instantiate (registry, with parameters)
//!   -> enter_initialization(InitConfig)   set_* / get_* allowed
//!   -> exit_initialization()
//!   -> { set_* inputs; do_step(t, dt); get_* outputs }*
//!   -> terminate()
//! ```
//!
//! Values are exchanged through typed slices of value references: `get_f64(&[vr], &mut
//! values)` fills `values` with the flattened elements of every listed variable in order
//! (an array variable contributes all its elements). Nothing on this path allocates.

use crate::description::ModelDescription;
use crate::time::{Duration, Time};
use crate::value::{Value, ValueRef, VarType};

/// What the master tells a unit when it enters initialization
/// (`fmi3EnterInitializationMode` and the `earlyReturnAllowed` flag of instantiation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitConfig {
    pub start: Time,
    pub stop: Option<Time>,
    /// Relative tolerance for the unit's own integration, when the system file sets one.
    pub tolerance: Option<f64>,
    /// Whether `do_step` may return early (`canReturnEarlyAfterIntermediateUpdate`).
    pub early_return_allowed: bool,
}

impl InitConfig {
    /// Starting at `start`: no stop time, no tolerance, no early return (what a test or a
    /// standalone unit driver usually wants; set the other fields with struct update syntax).
    pub fn at(start: Time) -> Self {
        Self {
            start,
            stop: None,
            tolerance: None,
            early_return_allowed: false,
        }
    }
}

/// How a `do_step` call ended (FMI `fmi3OK` with or without `earlyReturn`, or `fmi3Discard`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    /// Reached `t + dt`.
    Complete,
    /// Stopped at `last_successful_time < t + dt` (an event inside the step); the master
    /// shortens the communication step of the whole system to that time.
    EarlyReturn { last_successful_time: Time },
    /// The step was rejected (FMI Discard); the state is that at `last_successful_time`.
    /// The master retries with a smaller step where the algorithm allows, or stops.
    Discard { last_successful_time: Time },
    /// The unit asks to end the whole simulation at `at` (FMI 3.0 `terminateSimulation`
    /// of `fmi3DoStep`, FMI 2.0 `fmi2Terminated`): its state is valid at `at`
    /// (`t < at <= t + dt`); the master shortens the step to `at` where it can, records
    /// that point and ends the run cleanly, keeping every row.
    Terminate { at: Time },
}

/// FMI status of a failed call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

/// Why a unit call failed. Every variant maps to FMI `Error`, except `Fatal`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum UnitError {
    #[error("{0}")]
    Failed(String),
    #[error("fatal: {0}")]
    Fatal(String),
    #[error("no {ty} variable with value reference {}", vr.0)]
    UnknownValueReference { vr: ValueRef, ty: VarType },
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength { what: &'static str, expected: usize, got: usize },
    #[error("variable '{name}' received {value}, which is not a finite number")]
    NotFinite { name: String, value: f64 },
    #[error("variable '{name}' cannot be set now: it is {causality} and the unit is {phase}")]
    NotSettable { name: String, causality: &'static str, phase: &'static str },
    #[error("this unit does not support {0}")]
    Unsupported(&'static str),
    #[error("call out of order: {0}")]
    InvalidState(String),
    #[error("communication with the unit failed: {0}")]
    Communication(String),
    #[error("no reply within {timeout_ms} ms to '{call}'")]
    Timeout { call: &'static str, timeout_ms: u64 },
}

impl UnitError {
    pub fn status(&self) -> Status {
        match self {
            UnitError::Fatal(_) => Status::Fatal,
            _ => Status::Error,
        }
    }
}

pub type UnitResult<T> = Result<T, UnitError>;

/// A co-simulation unit. Object-safe; the master holds `Box<dyn Unit>`.
///
/// Implementations that keep their variables in a [`crate::store::VarStore`] forward the
/// typed accessors to it (see the reference units).
pub trait Unit: Send {
    fn description(&self) -> &ModelDescription;

    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()>;
    fn exit_initialization(&mut self) -> UnitResult<()>;

    fn get_f64(&mut self, vrs: &[ValueRef], values: &mut [f64]) -> UnitResult<()>;
    fn set_f64(&mut self, vrs: &[ValueRef], values: &[f64]) -> UnitResult<()>;
    fn get_i64(&mut self, _vrs: &[ValueRef], _values: &mut [i64]) -> UnitResult<()> {
        Err(UnitError::Unsupported("i64 variables"))
    }
    fn set_i64(&mut self, _vrs: &[ValueRef], _values: &[i64]) -> UnitResult<()> {
        Err(UnitError::Unsupported("i64 variables"))
    }
    fn get_bool(&mut self, _vrs: &[ValueRef], _values: &mut [bool]) -> UnitResult<()> {
        Err(UnitError::Unsupported("bool variables"))
    }
    fn set_bool(&mut self, _vrs: &[ValueRef], _values: &[bool]) -> UnitResult<()> {
        Err(UnitError::Unsupported("bool variables"))
    }
    /// Strings are written into `values` with `clone_from`, reusing their capacity.
    fn get_str(&mut self, _vrs: &[ValueRef], _values: &mut [String]) -> UnitResult<()> {
        Err(UnitError::Unsupported("string variables"))
    }
    fn set_str(&mut self, _vrs: &[ValueRef], _values: &[String]) -> UnitResult<()> {
        Err(UnitError::Unsupported("string variables"))
    }
    fn get_bytes(&mut self, _vrs: &[ValueRef], _values: &mut [Vec<u8>]) -> UnitResult<()> {
        Err(UnitError::Unsupported("bytes variables"))
    }
    fn set_bytes(&mut self, _vrs: &[ValueRef], _values: &[Vec<u8>]) -> UnitResult<()> {
        Err(UnitError::Unsupported("bytes variables"))
    }

    /// Advances from `current_time` by `step` with the inputs set before the call held
    /// constant (zero-order hold).
    fn do_step(&mut self, current_time: Time, step: Duration) -> UnitResult<StepOutcome>;

    /// Split-phase `do_step` for units that run elsewhere: sends the step and returns at
    /// once (`Ok(None)`), so that the master can start every unit of a Jacobi step before
    /// waiting for any; [`Unit::finish_step`] then waits for the outcome. The default steps
    /// at once and returns the outcome (`Ok(Some(..))`).
    fn start_step(&mut self, current_time: Time, step: Duration) -> UnitResult<Option<StepOutcome>> {
        self.do_step(current_time, step).map(Some)
    }
    /// Waits for the step begun by [`Unit::start_step`] when it returned `Ok(None)`.
    fn finish_step(&mut self) -> UnitResult<StepOutcome> {
        Err(UnitError::InvalidState("finish_step without a step in flight".into()))
    }

    /// Saves the complete state into `slot` (FMI `fmi3GetFMUState`); slots are reused, so
    /// saving into a used slot allocates nothing. Requires `can_get_and_set_state`.
    fn save_state(&mut self, _slot: usize) -> UnitResult<()> {
        Err(UnitError::Unsupported("get/set state"))
    }
    /// Restores the state saved in `slot` (FMI `fmi3SetFMUState`).
    fn restore_state(&mut self, _slot: usize) -> UnitResult<()> {
        Err(UnitError::Unsupported("get/set state"))
    }
    /// The state in `slot` as bytes (FMI `fmi3SerializeFMUState`).
    fn serialize_state(&mut self, _slot: usize) -> UnitResult<Vec<u8>> {
        Err(UnitError::Unsupported("state serialization"))
    }
    /// Loads bytes from [`Unit::serialize_state`] into `slot`.
    fn deserialize_state(&mut self, _slot: usize, _bytes: &[u8]) -> UnitResult<()> {
        Err(UnitError::Unsupported("state serialization"))
    }

    fn terminate(&mut self) -> UnitResult<()> {
        Ok(())
    }
}

/// Sets one variable to an owned value through the typed setter of its type
/// (`set_f64` for [`Value::F64`], ...): for start values and replayed inputs, not for the
/// stepping path, which uses the typed slices directly.
pub fn set_value(unit: &mut dyn Unit, vr: ValueRef, value: &Value) -> UnitResult<()> {
    match value {
        Value::F64(x) => unit.set_f64(&[vr], x),
        Value::I64(x) => unit.set_i64(&[vr], x),
        Value::Bool(x) => unit.set_bool(&[vr], x),
        Value::Str(x) => unit.set_str(&[vr], x),
        Value::Bytes(x) => unit.set_bytes(&[vr], x),
    }
}
