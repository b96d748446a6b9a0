//! An FMI 2.0 Co-Simulation instance as a mimic [`Unit`].
//!
//! Lifecycle as FMI 2.0 (Sec. 4.2.4) gives it: `fmi2Instantiate` (type
//! `fmi2CoSimulation`), the start values, `fmi2SetupExperiment`,
//! `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2DoStep`*,
//! `fmi2Terminate`, `fmi2FreeInstance`. A `fmi2Discard` from `fmi2DoStep` is asked about
//! with `fmi2GetBooleanStatus(fmi2Terminated)`: true means the FMU wants the simulation to
//! end (mimic's terminate request); otherwise `fmi2GetRealStatus(fmi2LastSuccessfulTime)`
//! gives the discarded step's end. FMI 2.0 has no early return.

use super::states::States;
use super::{Phase, VarMap, check_int, for_runs, secs, time_of};
use crate::ffi::fmi2::{self as c, Api, CallbackFunctions, Component, STATE_NAMES};
use crate::log::{LogSink, calloc, free, mimic_fmi2_logger};
use mimic_cosim::{Duration, InitConfig, ModelDescription, StepOutcome, Time, Unit, UnitError, UnitResult, ValueRef, VarType};
use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::sync::Arc;

pub use super::fmi3::Setup;

#[derive(Default)]
struct Scratch {
    vrs: Vec<u32>,
    ints: Vec<c_int>,
    ptrs: Vec<*const c_char>,
    cstrings: Vec<CString>,
}

/// An FMI 2.0 instance.
pub struct Fmi2Unit {
    desc: ModelDescription,
    map: Vec<VarMap>,
    api: Arc<Api>,
    setup: Setup,
    sink: Box<LogSink>,
    /// Must outlive the component: FMI 2.0 lets the FMU keep the pointer.
    callbacks: Box<CallbackFunctions>,
    component: Component,
    phase: Phase,
    states: States,
    scratch: Scratch,
}

// SAFETY: as for Fmi3Unit: one thread at a time.
unsafe impl Send for Fmi2Unit {}

unsafe extern "C" fn allocate(n: usize, size: usize) -> *mut c_void {
    // SAFETY: libc calloc.
    unsafe { calloc(n, size) }
}
unsafe extern "C" fn release(p: *mut c_void) {
    // SAFETY: memory from `allocate`.
    unsafe { free(p) }
}

impl Fmi2Unit {
    pub fn new(desc: ModelDescription, map: Vec<VarMap>, api: Arc<Api>, setup: Setup) -> Self {
        let sink = LogSink::new(&setup.instance_name);
        let callbacks = Box::new(CallbackFunctions {
            logger: mimic_fmi2_logger,
            allocate_memory: allocate,
            free_memory: release,
            step_finished: None,
            component_environment: &*sink as *const LogSink as *mut c_void,
        });
        Fmi2Unit {
            desc,
            map,
            api,
            setup,
            sink,
            callbacks,
            component: std::ptr::null_mut(),
            phase: Phase::Created,
            states: States::default(),
            scratch: Scratch::default(),
        }
    }

    fn check(&mut self, call: &'static str, status: c::Status) -> UnitResult<c::Status> {
        super::check_status(&self.sink, &mut self.phase, call, status)
    }

    fn live(&self, call: &str) -> UnitResult<()> {
        super::check_live(self.phase, call)
    }

    fn readable(&self, call: &str) -> UnitResult<()> {
        super::check_readable(self.phase, call)
    }

    fn apply_starts(&mut self) -> UnitResult<()> {
        let starts = std::mem::take(&mut self.setup.starts);
        let result = starts.iter().try_for_each(|(vr, value)| mimic_cosim::unit::set_value(self, *vr, value));
        self.setup.starts = starts;
        result
    }
}

impl Unit for Fmi2Unit {
    fn description(&self) -> &ModelDescription {
        &self.desc
    }

    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        if self.phase != Phase::Created {
            return Err(UnitError::InvalidState(format!("enter_initialization while the FMU instance is {}", self.phase.name())));
        }
        let cs = |s: &str, what: &str| CString::new(s).map_err(|_| UnitError::Failed(format!("{what} holds NUL")));
        let name = cs(&self.setup.instance_name, "instance name")?;
        let guid = cs(&self.setup.token, "guid")?;
        let location = cs(&format!("file://{}", self.setup.resource_path), "resource location")?;
        // SAFETY: arguments as FMI 2.0 specifies; `callbacks` outlives the component.
        let comp = unsafe {
            (self.api.instantiate)(
                name.as_ptr(),
                c::CO_SIMULATION,
                guid.as_ptr(),
                location.as_ptr(),
                &*self.callbacks,
                0,
                self.setup.debug_logging as c_int,
            )
        };
        if comp.is_null() {
            let msg = self.sink.take_last().unwrap_or_else(|| "no message from the FMU".into());
            return Err(UnitError::Failed(format!("fmi2Instantiate returned NULL: {msg}")));
        }
        self.component = comp;
        self.phase = Phase::Initializing;
        let tol = config.tolerance;
        let stop = config.stop;
        // SAFETY: a live component.
        let st = unsafe {
            (self.api.setup_experiment)(
                comp,
                tol.is_some() as c_int,
                tol.unwrap_or(0.0),
                secs(config.start.0),
                stop.is_some() as c_int,
                stop.map_or(0.0, |t| secs(t.0)),
            )
        };
        self.check("fmi2SetupExperiment", st)?;
        self.apply_starts()?;
        // SAFETY: a live component.
        let st = unsafe { (self.api.enter_initialization_mode)(comp) };
        self.check("fmi2EnterInitializationMode", st)?;
        Ok(())
    }

    fn exit_initialization(&mut self) -> UnitResult<()> {
        if self.phase != Phase::Initializing {
            return Err(UnitError::InvalidState(format!("exit_initialization while the FMU instance is {}", self.phase.name())));
        }
        // SAFETY: a live component.
        let st = unsafe { (self.api.exit_initialization_mode)(self.component) };
        self.check("fmi2ExitInitializationMode", st)?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    fn get_f64(&mut self, vrs: &[ValueRef], values: &mut [f64]) -> UnitResult<()> {
        self.readable("get_f64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::F64, vrs, values.len(), "get_f64", &mut sv, |_, fvrs, range| {
            let out = &mut values[range];
            // SAFETY: fvrs and out have one element per scalar.
            let st = unsafe { (self.api.get_real)(self.component, fvrs.as_ptr(), fvrs.len(), out.as_mut_ptr()) };
            self.check("fmi2GetReal", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_f64(&mut self, vrs: &[ValueRef], values: &[f64]) -> UnitResult<()> {
        self.live("set_f64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::F64, vrs, values.len(), "set_f64", &mut sv, |_, fvrs, range| {
            let vals = &values[range];
            // SAFETY: as get_f64.
            let st = unsafe { (self.api.set_real)(self.component, fvrs.as_ptr(), fvrs.len(), vals.as_ptr()) };
            self.check("fmi2SetReal", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn get_i64(&mut self, vrs: &[ValueRef], values: &mut [i64]) -> UnitResult<()> {
        self.readable("get_i64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::I64, vrs, values.len(), "get_i64", &mut sv, |_, fvrs, range| {
            let out = &mut values[range];
            self.scratch.ints.resize(out.len(), 0);
            // SAFETY: as get_f64.
            let st = unsafe { (self.api.get_integer)(self.component, fvrs.as_ptr(), fvrs.len(), self.scratch.ints.as_mut_ptr()) };
            for (o, &x) in out.iter_mut().zip(&self.scratch.ints) {
                *o = x as i64;
            }
            self.check("fmi2GetInteger", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_i64(&mut self, vrs: &[ValueRef], values: &[i64]) -> UnitResult<()> {
        self.live("set_i64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let name = vrs.first().and_then(|vr| self.desc.variables.get(vr.0 as usize)).map_or("?".to_string(), |v| v.name.clone());
        let r = for_runs(&map, VarType::I64, vrs, values.len(), "set_i64", &mut sv, |ty, fvrs, range| {
            let vals = &values[range];
            self.scratch.ints.clear();
            for &x in vals {
                check_int(&name, ty, x)?;
                self.scratch.ints.push(x as c_int);
            }
            // SAFETY: as get_f64.
            let st = unsafe { (self.api.set_integer)(self.component, fvrs.as_ptr(), fvrs.len(), self.scratch.ints.as_ptr()) };
            self.check("fmi2SetInteger", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn get_bool(&mut self, vrs: &[ValueRef], values: &mut [bool]) -> UnitResult<()> {
        self.readable("get_bool")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::Bool, vrs, values.len(), "get_bool", &mut sv, |_, fvrs, range| {
            let out = &mut values[range];
            self.scratch.ints.resize(out.len(), 0);
            // SAFETY: fmi2Boolean is a C int.
            let st = unsafe { (self.api.get_boolean)(self.component, fvrs.as_ptr(), fvrs.len(), self.scratch.ints.as_mut_ptr()) };
            for (o, &x) in out.iter_mut().zip(&self.scratch.ints) {
                *o = x != 0;
            }
            self.check("fmi2GetBoolean", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_bool(&mut self, vrs: &[ValueRef], values: &[bool]) -> UnitResult<()> {
        self.live("set_bool")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::Bool, vrs, values.len(), "set_bool", &mut sv, |_, fvrs, range| {
            self.scratch.ints.clear();
            self.scratch.ints.extend(values[range].iter().map(|&b| b as c_int));
            // SAFETY: as get_bool.
            let st = unsafe { (self.api.set_boolean)(self.component, fvrs.as_ptr(), fvrs.len(), self.scratch.ints.as_ptr()) };
            self.check("fmi2SetBoolean", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn get_str(&mut self, vrs: &[ValueRef], values: &mut [String]) -> UnitResult<()> {
        self.readable("get_str")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::Str, vrs, values.len(), "get_str", &mut sv, |_, fvrs, range| {
            let out = &mut values[range];
            self.scratch.ptrs.clear();
            self.scratch.ptrs.resize(out.len(), std::ptr::null());
            // SAFETY: one pointer per scalar, valid until the next call.
            let st = unsafe { (self.api.get_string)(self.component, fvrs.as_ptr(), fvrs.len(), self.scratch.ptrs.as_mut_ptr()) };
            self.check("fmi2GetString", st)?;
            for (o, &p) in out.iter_mut().zip(&self.scratch.ptrs) {
                o.clear();
                if !p.is_null() {
                    // SAFETY: a NUL-terminated string owned by the FMU.
                    o.push_str(&unsafe { CStr::from_ptr(p) }.to_string_lossy());
                }
            }
            Ok(())
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_str(&mut self, vrs: &[ValueRef], values: &[String]) -> UnitResult<()> {
        self.live("set_str")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::Str, vrs, values.len(), "set_str", &mut sv, |_, fvrs, range| {
            self.scratch.cstrings.clear();
            for s in &values[range] {
                self.scratch
                    .cstrings
                    .push(CString::new(s.as_str()).map_err(|_| UnitError::Failed(format!("string {s:?} holds a NUL byte")))?);
            }
            self.scratch.ptrs.clear();
            self.scratch.ptrs.extend(self.scratch.cstrings.iter().map(|c| c.as_ptr()));
            // SAFETY: pointers valid for the call.
            let st = unsafe { (self.api.set_string)(self.component, fvrs.as_ptr(), fvrs.len(), self.scratch.ptrs.as_ptr()) };
            self.check("fmi2SetString", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn do_step(&mut self, t: Time, step: Duration) -> UnitResult<StepOutcome> {
        if self.phase != Phase::Stepping {
            return Err(UnitError::InvalidState(format!("do_step while the FMU instance is {}", self.phase.name())));
        }
        let no_rollback = !self.desc.capabilities.can_get_and_set_state as c_int;
        // SAFETY: a live component.
        let st = unsafe { (self.api.do_step)(self.component, secs(t.0), secs(step.0), no_rollback) };
        let st = self.check("fmi2DoStep", st)?;
        if st != c::DISCARD {
            return Ok(StepOutcome::Complete);
        }
        let end = Time(t.0 + step.0);
        let mut last = secs(end.0);
        // SAFETY: status queries after a discarded step.
        let st = unsafe { (self.api.get_real_status)(self.component, c::LAST_SUCCESSFUL_TIME, &mut last) };
        if st != c::OK {
            last = secs(t.0);
        }
        let reached = time_of(last).clamp(t, end);
        let mut terminated: c_int = 0;
        // SAFETY: as above.
        let st = unsafe { (self.api.get_boolean_status)(self.component, c::TERMINATED, &mut terminated) };
        if st == c::OK && terminated != 0 {
            if let Some(m) = self.sink.take_last() {
                tracing::info!(target: "mimic::fmu", "{}: terminated at {}: {m}", self.setup.instance_name, reached);
            }
            return Ok(StepOutcome::Terminate { at: if reached > t { reached } else { end } });
        }
        Ok(StepOutcome::Discard { last_successful_time: reached })
    }

    fn save_state(&mut self, slot: usize) -> UnitResult<()> {
        self.live("save_state")?;
        let (api, mut states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.save(self.component, api.state.as_ref(), STATE_NAMES.no_state, &mut |n, st| self.check(n, st), slot);
        self.states = states;
        r
    }

    fn restore_state(&mut self, slot: usize) -> UnitResult<()> {
        self.live("restore_state")?;
        let (api, mut states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.restore(self.component, api.state.as_ref(), STATE_NAMES.no_state, &mut |n, st| self.check(n, st), slot);
        self.states = states;
        r
    }

    fn serialize_state(&mut self, slot: usize) -> UnitResult<Vec<u8>> {
        self.live("serialize_state")?;
        let (api, states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.serialize(self.component, api.serialize.as_ref(), &STATE_NAMES, &mut |n, st| self.check(n, st), slot);
        self.states = states;
        r
    }

    fn deserialize_state(&mut self, slot: usize, bytes: &[u8]) -> UnitResult<()> {
        self.live("deserialize_state")?;
        let (api, mut states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.deserialize(
            self.component,
            (api.state.as_ref(), api.serialize.as_ref()),
            &STATE_NAMES,
            &mut |n, st| self.check(n, st),
            slot,
            bytes,
        );
        self.states = states;
        r
    }

    fn terminate(&mut self) -> UnitResult<()> {
        match self.phase {
            Phase::Initializing | Phase::Stepping => {
                // SAFETY: a live component.
                let st = unsafe { (self.api.terminate)(self.component) };
                self.phase = Phase::Terminated;
                self.check("fmi2Terminate", st).map(drop)
            }
            _ => Ok(()),
        }
    }
}

impl Drop for Fmi2Unit {
    fn drop(&mut self) {
        if self.component.is_null() || self.phase == Phase::Fatal {
            return;
        }
        self.states.free_all(self.component, self.api.state.as_ref());
        // SAFETY: freed once.
        unsafe { (self.api.free_instance)(self.component) };
        self.component = std::ptr::null_mut();
    }
}
