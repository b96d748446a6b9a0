//! The fuse between the master and each of its units.
//!
//! FMI 3.0: after a function returned `fmi3Fatal`, the only call still allowed on the
//! instance is freeing it. [`Fused`] wraps every unit of a [`crate::Master`] built from a
//! system file and enforces that rule for all the master's callers (the algorithms, the
//! steering API, [`crate::Master::terminate`]): once a call returned [`UnitError::Fatal`],
//! no further call reaches the unit. `terminate` then does nothing and succeeds, so that
//! the other units are still terminated and the run reports the fatal error itself; the
//! unit is only dropped.
//!
//! A unit that did not answer within its timeout ([`UnitError::Timeout`], a remote or
//! launched unit) blows the fuse too: its state is unknown and it may still be busy with
//! the unanswered call, so any further call (a `terminate` included) would only wait out
//! the timeout again, and waiting for a hung child process to exit would never end.
//! Dropping it kills a launched child.

use crate::description::ModelDescription;
use crate::time::{Duration, Time};
use crate::unit::{InitConfig, StepOutcome, Unit, UnitError, UnitResult};
use crate::value::ValueRef;

/// A unit behind a fuse: calls pass through until one fails with an error after which the
/// unit may not be called again ([`blows`]); from then on every call fails with
/// [`UnitError::Fatal`] naming that error, without reaching the unit, and `terminate`
/// succeeds without reaching it.
pub(crate) struct Fused {
    inner: Box<dyn Unit>,
    /// The error that blew the fuse, as text.
    blown: Option<String>,
}

/// Whether `error` leaves the unit unusable: FMI `fmi3Fatal`, or no reply in time.
fn blows(error: &UnitError) -> bool {
    matches!(error, UnitError::Fatal(_) | UnitError::Timeout { .. })
}

impl Fused {
    /// Puts `inner` behind a fuse.
    pub(crate) fn new(inner: Box<dyn Unit>) -> Self {
        Fused { inner, blown: None }
    }

    /// Runs `call` on the unit unless the fuse is blown; blows it when `call` fails with an
    /// error that leaves the unit unusable.
    #[inline]
    fn pass<T>(&mut self, call: impl FnOnce(&mut dyn Unit) -> UnitResult<T>) -> UnitResult<T> {
        if let Some(why) = &self.blown {
            return Err(UnitError::Fatal(format!("the unit is unusable since an earlier call failed ({why}); no further call reaches it")));
        }
        let result = call(self.inner.as_mut());
        if let Err(e) = &result
            && blows(e)
        {
            self.blown = Some(e.to_string());
        }
        result
    }
}

impl Unit for Fused {
    fn description(&self) -> &ModelDescription {
        self.inner.description()
    }
    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        self.pass(|u| u.enter_initialization(config))
    }
    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.pass(|u| u.exit_initialization())
    }
    fn get_f64(&mut self, vrs: &[ValueRef], values: &mut [f64]) -> UnitResult<()> {
        self.pass(|u| u.get_f64(vrs, values))
    }
    fn set_f64(&mut self, vrs: &[ValueRef], values: &[f64]) -> UnitResult<()> {
        self.pass(|u| u.set_f64(vrs, values))
    }
    fn get_i64(&mut self, vrs: &[ValueRef], values: &mut [i64]) -> UnitResult<()> {
        self.pass(|u| u.get_i64(vrs, values))
    }
    fn set_i64(&mut self, vrs: &[ValueRef], values: &[i64]) -> UnitResult<()> {
        self.pass(|u| u.set_i64(vrs, values))
    }
    fn get_bool(&mut self, vrs: &[ValueRef], values: &mut [bool]) -> UnitResult<()> {
        self.pass(|u| u.get_bool(vrs, values))
    }
    fn set_bool(&mut self, vrs: &[ValueRef], values: &[bool]) -> UnitResult<()> {
        self.pass(|u| u.set_bool(vrs, values))
    }
    fn get_str(&mut self, vrs: &[ValueRef], values: &mut [String]) -> UnitResult<()> {
        self.pass(|u| u.get_str(vrs, values))
    }
    fn set_str(&mut self, vrs: &[ValueRef], values: &[String]) -> UnitResult<()> {
        self.pass(|u| u.set_str(vrs, values))
    }
    fn get_bytes(&mut self, vrs: &[ValueRef], values: &mut [Vec<u8>]) -> UnitResult<()> {
        self.pass(|u| u.get_bytes(vrs, values))
    }
    fn set_bytes(&mut self, vrs: &[ValueRef], values: &[Vec<u8>]) -> UnitResult<()> {
        self.pass(|u| u.set_bytes(vrs, values))
    }
    fn do_step(&mut self, current_time: Time, step: Duration) -> UnitResult<StepOutcome> {
        self.pass(|u| u.do_step(current_time, step))
    }
    fn start_step(&mut self, current_time: Time, step: Duration) -> UnitResult<Option<StepOutcome>> {
        self.pass(|u| u.start_step(current_time, step))
    }
    fn finish_step(&mut self) -> UnitResult<StepOutcome> {
        self.pass(|u| u.finish_step())
    }
    fn save_state(&mut self, slot: usize) -> UnitResult<()> {
        self.pass(|u| u.save_state(slot))
    }
    fn restore_state(&mut self, slot: usize) -> UnitResult<()> {
        self.pass(|u| u.restore_state(slot))
    }
    fn serialize_state(&mut self, slot: usize) -> UnitResult<Vec<u8>> {
        self.pass(|u| u.serialize_state(slot))
    }
    fn deserialize_state(&mut self, slot: usize, bytes: &[u8]) -> UnitResult<()> {
        self.pass(|u| u.deserialize_state(slot, bytes))
    }
    /// Terminates the unit, or, with the fuse blown, does nothing: the unit is only dropped.
    fn terminate(&mut self) -> UnitResult<()> {
        if self.blown.is_some() {
            return Ok(());
        }
        self.pass(|u| u.terminate())
    }
}
