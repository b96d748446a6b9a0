//! FMU states by mimic slot, for both FMI versions: `save_state(slot)` is
//! `fmi*GetFMUState` into the slot's state (reused, so a second save allocates nothing),
//! `restore_state` is `fmi*SetFMUState`, serialization goes through the slot's state, and
//! every state is freed with its instance.

use crate::ffi::{SerializeApi, StateApi};
use mimic_cosim::{UnitError, UnitResult};
use std::ffi::c_void;

/// Maps an FMI status to a result the way the owning unit does (logging, Fatal).
pub(crate) type Check<'a> = &'a mut dyn FnMut(&'static str, i32) -> UnitResult<i32>;

/// The saved states of one instance, one per slot (null: nothing saved).
#[derive(Default)]
pub(crate) struct States {
    slots: Vec<*mut c_void>,
}

fn need<'a>(state: Option<&'a StateApi>, what: &'static str) -> UnitResult<&'a StateApi> {
    state.ok_or(UnitError::Unsupported(what))
}

impl States {
    fn grow(&mut self, slot: usize) -> UnitResult<()> {
        mimic_cosim::check_slot(slot)?;
        if slot >= self.slots.len() {
            self.slots.resize(slot + 1, std::ptr::null_mut());
        }
        Ok(())
    }

    fn saved(&self, slot: usize) -> UnitResult<*mut c_void> {
        match self.slots.get(slot).copied() {
            Some(s) if !s.is_null() => Ok(s),
            _ => Err(UnitError::InvalidState(format!("no state saved in slot {slot}"))),
        }
    }

    pub fn save(
        &mut self,
        instance: *mut c_void,
        api: Option<&StateApi>,
        no_state: &'static str,
        check: Check,
        slot: usize,
    ) -> UnitResult<()> {
        let api = need(api, no_state)?;
        self.grow(slot)?;
        // SAFETY: a live instance; a non-null slot holds a state it made, which it reuses.
        let st = unsafe { (api.get)(instance, &mut self.slots[slot]) };
        check(api.names.get, st).map(drop)
    }

    pub fn restore(
        &mut self,
        instance: *mut c_void,
        api: Option<&StateApi>,
        no_state: &'static str,
        check: Check,
        slot: usize,
    ) -> UnitResult<()> {
        let api = need(api, no_state)?;
        let s = self.saved(slot)?;
        // SAFETY: a state this instance produced.
        let st = unsafe { (api.set)(instance, s) };
        check(api.names.set, st).map(drop)
    }

    pub fn serialize(
        &self,
        instance: *mut c_void,
        api: Option<&SerializeApi>,
        names: &crate::ffi::StateNames,
        check: Check,
        slot: usize,
    ) -> UnitResult<Vec<u8>> {
        let ser = api.ok_or(UnitError::Unsupported(names.no_serialize))?;
        let s = self.saved(slot)?;
        let mut size = 0usize;
        // SAFETY: a state of this instance; then a buffer of the size the FMU asked for.
        let st = unsafe { (ser.size)(instance, s, &mut size) };
        check(names.size, st)?;
        let mut bytes = vec![0u8; size];
        let st = unsafe { (ser.serialize)(instance, s, bytes.as_mut_ptr(), size) };
        check(names.serialize, st)?;
        Ok(bytes)
    }

    pub fn deserialize(
        &mut self,
        instance: *mut c_void,
        api: (Option<&StateApi>, Option<&SerializeApi>),
        names: &crate::ffi::StateNames,
        check: Check,
        slot: usize,
        bytes: &[u8],
    ) -> UnitResult<()> {
        let (Some(state), Some(ser)) = api else { return Err(UnitError::Unsupported(names.no_serialize)) };
        self.grow(slot)?;
        if !self.slots[slot].is_null() {
            // SAFETY: a state of this instance, freed once.
            let st = unsafe { (state.free)(instance, &mut self.slots[slot]) };
            self.slots[slot] = std::ptr::null_mut();
            check(names.free, st)?;
        }
        let mut s: *mut c_void = std::ptr::null_mut();
        // SAFETY: bytes are valid for the call; the FMU writes a new state into `s`.
        let st = unsafe { (ser.deserialize)(instance, bytes.as_ptr(), bytes.len(), &mut s) };
        check(names.deserialize, st)?;
        self.slots[slot] = s;
        Ok(())
    }

    /// Frees every state (before `fmi*FreeInstance`).
    pub fn free_all(&mut self, instance: *mut c_void, api: Option<&StateApi>) {
        let Some(api) = api else { return };
        for s in &mut self.slots {
            if !s.is_null() {
                // SAFETY: states of this instance, each freed once.
                unsafe { (api.free)(instance, s) };
            }
        }
        self.slots.clear();
    }
}
