//! An FMI 3.0 Co-Simulation instance as a mimic [`Unit`].
//!
//! Lifecycle as FMI 3.0 (Sec. 4.2) gives it: `fmi3InstantiateCoSimulation` (at
//! `enter_initialization`, when the master has said whether early return is allowed), the
//! start values of the system file, `fmi3EnterInitializationMode`,
//! `fmi3ExitInitializationMode`, `fmi3DoStep`*, `fmi3Terminate`, `fmi3FreeInstance`.
//! After `fmi3Fatal` no function of the instance is called again, not even
//! `fmi3FreeInstance`.

use super::states::States;
use super::{Phase, VarMap, check_int, for_runs, secs, time_of};
use crate::ffi::fmi3::{self as c, Api, Instance, STATE_NAMES};
use crate::log::{LogSink, log3};
use crate::model::FmiType;
use mimic_cosim::{Duration, InitConfig, ModelDescription, StepOutcome, Time, Unit, UnitError, UnitResult, Value, ValueRef, VarType};
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::Arc;

/// How to instantiate.
#[derive(Clone, Debug)]
pub struct Setup {
    pub instance_name: String,
    pub token: String,
    /// Absolute path of the FMU's `resources/` directory, with a trailing `/`.
    pub resource_path: String,
    pub debug_logging: bool,
    /// Start values to set before `fmi3EnterInitializationMode`.
    pub starts: Vec<(ValueRef, Value)>,
}

/// Buffers reused by every call (no allocation on the stepping path once warm).
#[derive(Default)]
struct Scratch {
    vrs: Vec<u32>,
    f32: Vec<f32>,
    i8: Vec<i8>,
    u8: Vec<u8>,
    i16: Vec<i16>,
    u16: Vec<u16>,
    i32: Vec<i32>,
    u32: Vec<u32>,
    u64: Vec<u64>,
    ptrs: Vec<*const c_char>,
    bins: Vec<*const u8>,
    sizes: Vec<usize>,
    cstrings: Vec<CString>,
}

/// An FMI 3.0 instance.
pub struct Fmi3Unit {
    desc: ModelDescription,
    map: Vec<VarMap>,
    api: Arc<Api>,
    setup: Setup,
    sink: Box<LogSink>,
    instance: Instance,
    phase: Phase,
    states: States,
    scratch: Scratch,
    /// After an early return: mimic's time of it (nearest nanosecond) and the FMU's exact
    /// `lastSuccessfulTime`. The next step from that time starts at the exact value, so
    /// the FMU continues from where it stopped, as FMPy's loop does.
    early_at: Option<(Time, f64)>,
    /// `early_at` as it was when each state slot was saved.
    slot_early: Vec<Option<(Time, f64)>>,
}

// SAFETY: the instance is used by one thread at a time (the unit is owned, `&mut self`
// everywhere); FMI 3.0 allows an instance to be called from different threads in turn.
unsafe impl Send for Fmi3Unit {}

impl Fmi3Unit {
    pub fn new(desc: ModelDescription, map: Vec<VarMap>, api: Arc<Api>, setup: Setup) -> Self {
        let sink = LogSink::new(&setup.instance_name);
        Fmi3Unit {
            desc,
            map,
            api,
            setup,
            sink,
            instance: std::ptr::null_mut(),
            phase: Phase::Created,
            states: States::default(),
            scratch: Scratch::default(),
            early_at: None,
            slot_early: Vec::new(),
        }
    }

    fn name(&self, vr: ValueRef) -> &str {
        self.desc.variables.get(vr.0 as usize).map_or("?", |v| v.name.as_str())
    }

    /// Maps an FMI status to mimic's: Warning is logged and passes; Discard is the
    /// caller's to handle (returned as `Ok(DISCARD)`); Error and Fatal carry the FMU's last
    /// log message, and Fatal closes the instance for good.
    fn check(&mut self, call: &'static str, status: c::Status) -> UnitResult<c::Status> {
        super::check_status(&self.sink, &mut self.phase, call, status)
    }

    fn live(&self, call: &str) -> UnitResult<()> {
        super::check_live(self.phase, call)
    }

    fn readable(&self, call: &str) -> UnitResult<()> {
        super::check_readable(self.phase, call)
    }

    fn instantiate(&mut self, early_return: bool) -> UnitResult<()> {
        let name = CString::new(self.setup.instance_name.as_str()).map_err(|_| UnitError::Failed("instance name holds NUL".into()))?;
        let token = CString::new(self.setup.token.as_str()).map_err(|_| UnitError::Failed("instantiation token holds NUL".into()))?;
        let res = CString::new(self.setup.resource_path.as_str()).map_err(|_| UnitError::Failed("resource path holds NUL".into()))?;
        let env = &*self.sink as *const LogSink as *mut c_void;
        // SAFETY: arguments as FMI 3.0 specifies; the strings live across the call, `env`
        // outlives the instance (it is freed after fmi3FreeInstance in Drop).
        let inst = unsafe {
            (self.api.instantiate)(
                name.as_ptr(),
                token.as_ptr(),
                res.as_ptr(),
                false,
                self.setup.debug_logging,
                false,
                early_return,
                std::ptr::null(),
                0,
                env,
                Some(log3),
                None,
            )
        };
        if inst.is_null() {
            let msg = self.sink.take_last().unwrap_or_else(|| "no message from the FMU".into());
            return Err(UnitError::Failed(format!("fmi3InstantiateCoSimulation returned NULL: {msg}")));
        }
        self.instance = inst;
        Ok(())
    }

    fn apply_starts(&mut self) -> UnitResult<()> {
        let starts = std::mem::take(&mut self.setup.starts);
        let result = starts.iter().try_for_each(|(vr, value)| mimic_cosim::unit::set_value(self, *vr, value));
        self.setup.starts = starts;
        result
    }
}

macro_rules! get_via {
    ($self:ident, $fun:ident, $buf:ident, $vrs:expr, $out:expr, $conv:expr) => {{
        let n = $out.len();
        $self.scratch.$buf.resize(n, Default::default());
        // SAFETY: vrs and values are valid for their lengths; n is the element count.
        let st = unsafe { ($self.api.$fun)($self.instance, $vrs.as_ptr(), $vrs.len(), $self.scratch.$buf.as_mut_ptr(), n) };
        for (o, x) in $out.iter_mut().zip(&$self.scratch.$buf) {
            *o = $conv(*x);
        }
        st
    }};
}

macro_rules! set_via {
    ($self:ident, $fun:ident, $buf:ident, $t:ty, $vrs:expr, $vals:expr, $name:expr, $ty:expr) => {{
        $self.scratch.$buf.clear();
        for &x in $vals {
            check_int($name, $ty, x)?;
            $self.scratch.$buf.push(x as $t);
        }
        // SAFETY: as for get_via.
        unsafe { ($self.api.$fun)($self.instance, $vrs.as_ptr(), $vrs.len(), $self.scratch.$buf.as_ptr(), $vals.len()) }
    }};
}

impl Unit for Fmi3Unit {
    fn description(&self) -> &ModelDescription {
        &self.desc
    }

    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        if self.phase != Phase::Created {
            return Err(UnitError::InvalidState(format!("enter_initialization while the FMU instance is {}", self.phase.name())));
        }
        self.instantiate(config.early_return_allowed && self.desc.capabilities.can_return_early)?;
        self.phase = Phase::Initializing;
        self.apply_starts()?;
        let tol = config.tolerance;
        let stop = config.stop;
        // SAFETY: a live instance.
        let st = unsafe {
            (self.api.enter_initialization_mode)(
                self.instance,
                tol.is_some(),
                tol.unwrap_or(0.0),
                secs(config.start.0),
                stop.is_some(),
                stop.map_or(0.0, |t| secs(t.0)),
            )
        };
        self.check("fmi3EnterInitializationMode", st)?;
        Ok(())
    }

    fn exit_initialization(&mut self) -> UnitResult<()> {
        if self.phase != Phase::Initializing {
            return Err(UnitError::InvalidState(format!("exit_initialization while the FMU instance is {}", self.phase.name())));
        }
        // SAFETY: a live instance.
        let st = unsafe { (self.api.exit_initialization_mode)(self.instance) };
        self.check("fmi3ExitInitializationMode", st)?;
        self.phase = Phase::Stepping;
        Ok(())
    }

    fn get_f64(&mut self, vrs: &[ValueRef], values: &mut [f64]) -> UnitResult<()> {
        self.readable("get_f64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::F64, vrs, values.len(), "get_f64", &mut sv, |ty, fvrs, range| {
            let out = &mut values[range];
            let st = match ty {
                // SAFETY: fvrs and out are valid for their lengths.
                FmiType::Float64 => unsafe { (self.api.get_f64)(self.instance, fvrs.as_ptr(), fvrs.len(), out.as_mut_ptr(), out.len()) },
                _ => get_via!(self, get_f32, f32, fvrs, out, |x: f32| x as f64),
            };
            self.check("fmi3GetFloat64", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_f64(&mut self, vrs: &[ValueRef], values: &[f64]) -> UnitResult<()> {
        if self.phase == Phase::Created {
            return Err(UnitError::InvalidState("set_f64 before the FMU is instantiated".into()));
        }
        self.live("set_f64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::F64, vrs, values.len(), "set_f64", &mut sv, |ty, fvrs, range| {
            let vals = &values[range];
            let st = match ty {
                // SAFETY: fvrs and vals are valid for their lengths.
                FmiType::Float64 => unsafe { (self.api.set_f64)(self.instance, fvrs.as_ptr(), fvrs.len(), vals.as_ptr(), vals.len()) },
                _ => {
                    self.scratch.f32.clear();
                    self.scratch.f32.extend(vals.iter().map(|&x| x as f32));
                    // SAFETY: as above.
                    unsafe { (self.api.set_f32)(self.instance, fvrs.as_ptr(), fvrs.len(), self.scratch.f32.as_ptr(), vals.len()) }
                }
            };
            self.check("fmi3SetFloat64", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn get_i64(&mut self, vrs: &[ValueRef], values: &mut [i64]) -> UnitResult<()> {
        self.readable("get_i64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let first = vrs.first().copied();
        let r = for_runs(&map, VarType::I64, vrs, values.len(), "get_i64", &mut sv, |ty, fvrs, range| {
            let out = &mut values[range];
            let st = match ty {
                // SAFETY: fvrs and out are valid for their lengths.
                FmiType::Int64 | FmiType::Enumeration => unsafe {
                    (self.api.get_i64)(self.instance, fvrs.as_ptr(), fvrs.len(), out.as_mut_ptr(), out.len())
                },
                FmiType::Int8 => get_via!(self, get_i8, i8, fvrs, out, |x: i8| x as i64),
                FmiType::UInt8 => get_via!(self, get_u8, u8, fvrs, out, |x: u8| x as i64),
                FmiType::Int16 => get_via!(self, get_i16, i16, fvrs, out, |x: i16| x as i64),
                FmiType::UInt16 => get_via!(self, get_u16, u16, fvrs, out, |x: u16| x as i64),
                FmiType::Int32 => get_via!(self, get_i32, i32, fvrs, out, |x: i32| x as i64),
                FmiType::UInt32 => get_via!(self, get_u32, u32, fvrs, out, |x: u32| x as i64),
                _ => {
                    let st = get_via!(self, get_u64, u64, fvrs, out, |x: u64| x as i64);
                    if let Some(&big) = self.scratch.u64.iter().find(|&&x| x > i64::MAX as u64) {
                        let name = first.map_or("?".to_string(), |vr| self.name(vr).to_string());
                        return Err(UnitError::Failed(format!(
                            "UInt64 value {big} (among {name}, ...) exceeds mimic's integer lane (i64); values above {} are not supported",
                            i64::MAX
                        )));
                    }
                    st
                }
            };
            self.check("fmi3GetInt*", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_i64(&mut self, vrs: &[ValueRef], values: &[i64]) -> UnitResult<()> {
        self.live("set_i64")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let name = vrs.first().map_or("?".to_string(), |&vr| self.name(vr).to_string());
        let r = for_runs(&map, VarType::I64, vrs, values.len(), "set_i64", &mut sv, |ty, fvrs, range| {
            let vals = &values[range];
            let st = match ty {
                FmiType::Int64 => unsafe { (self.api.set_i64)(self.instance, fvrs.as_ptr(), fvrs.len(), vals.as_ptr(), vals.len()) },
                FmiType::Enumeration => {
                    // Enumerations travel as fmi3Int64 in FMI 3.0.
                    unsafe { (self.api.set_i64)(self.instance, fvrs.as_ptr(), fvrs.len(), vals.as_ptr(), vals.len()) }
                }
                FmiType::Int8 => set_via!(self, set_i8, i8, i8, fvrs, vals, &name, ty),
                FmiType::UInt8 => set_via!(self, set_u8, u8, u8, fvrs, vals, &name, ty),
                FmiType::Int16 => set_via!(self, set_i16, i16, i16, fvrs, vals, &name, ty),
                FmiType::UInt16 => set_via!(self, set_u16, u16, u16, fvrs, vals, &name, ty),
                FmiType::Int32 => set_via!(self, set_i32, i32, i32, fvrs, vals, &name, ty),
                FmiType::UInt32 => set_via!(self, set_u32, u32, u32, fvrs, vals, &name, ty),
                _ => set_via!(self, set_u64, u64, u64, fvrs, vals, &name, ty),
            };
            self.check("fmi3SetInt*", st).map(drop)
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
            // SAFETY: fmi3Boolean is C bool, layout-compatible with Rust bool.
            let st = unsafe { (self.api.get_bool)(self.instance, fvrs.as_ptr(), fvrs.len(), out.as_mut_ptr(), out.len()) };
            self.check("fmi3GetBoolean", st).map(drop)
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
            let vals = &values[range];
            // SAFETY: as get_bool.
            let st = unsafe { (self.api.set_bool)(self.instance, fvrs.as_ptr(), fvrs.len(), vals.as_ptr(), vals.len()) };
            self.check("fmi3SetBoolean", st).map(drop)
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
            // SAFETY: the FMU fills one pointer per element, valid until the next call.
            let st = unsafe { (self.api.get_str)(self.instance, fvrs.as_ptr(), fvrs.len(), self.scratch.ptrs.as_mut_ptr(), out.len()) };
            self.check("fmi3GetString", st)?;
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
            let vals = &values[range];
            self.scratch.cstrings.clear();
            for s in vals {
                self.scratch
                    .cstrings
                    .push(CString::new(s.as_str()).map_err(|_| UnitError::Failed(format!("string {s:?} holds a NUL byte")))?);
            }
            self.scratch.ptrs.clear();
            self.scratch.ptrs.extend(self.scratch.cstrings.iter().map(|c| c.as_ptr()));
            // SAFETY: pointers valid for the call.
            let st = unsafe { (self.api.set_str)(self.instance, fvrs.as_ptr(), fvrs.len(), self.scratch.ptrs.as_ptr(), vals.len()) };
            self.check("fmi3SetString", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn get_bytes(&mut self, vrs: &[ValueRef], values: &mut [Vec<u8>]) -> UnitResult<()> {
        self.readable("get_bytes")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::Bytes, vrs, values.len(), "get_bytes", &mut sv, |_, fvrs, range| {
            let out = &mut values[range];
            self.scratch.bins.clear();
            self.scratch.bins.resize(out.len(), std::ptr::null());
            self.scratch.sizes.clear();
            self.scratch.sizes.resize(out.len(), 0);
            // SAFETY: the FMU fills a pointer and a size per element.
            let st = unsafe {
                (self.api.get_binary)(
                    self.instance,
                    fvrs.as_ptr(),
                    fvrs.len(),
                    self.scratch.sizes.as_mut_ptr(),
                    self.scratch.bins.as_mut_ptr(),
                    out.len(),
                )
            };
            self.check("fmi3GetBinary", st)?;
            for ((o, &p), &n) in out.iter_mut().zip(&self.scratch.bins).zip(&self.scratch.sizes) {
                o.clear();
                if !p.is_null() && n > 0 {
                    // SAFETY: n bytes owned by the FMU.
                    o.extend_from_slice(unsafe { std::slice::from_raw_parts(p, n) });
                }
            }
            Ok(())
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn set_bytes(&mut self, vrs: &[ValueRef], values: &[Vec<u8>]) -> UnitResult<()> {
        self.live("set_bytes")?;
        let map = std::mem::take(&mut self.map);
        let mut sv = std::mem::take(&mut self.scratch.vrs);
        let r = for_runs(&map, VarType::Bytes, vrs, values.len(), "set_bytes", &mut sv, |_, fvrs, range| {
            let vals = &values[range];
            self.scratch.bins.clear();
            self.scratch.bins.extend(vals.iter().map(|b| b.as_ptr()));
            self.scratch.sizes.clear();
            self.scratch.sizes.extend(vals.iter().map(|b| b.len()));
            // SAFETY: pointers and sizes valid for the call.
            let st = unsafe {
                (self.api.set_binary)(
                    self.instance,
                    fvrs.as_ptr(),
                    fvrs.len(),
                    self.scratch.sizes.as_ptr(),
                    self.scratch.bins.as_ptr(),
                    vals.len(),
                )
            };
            self.check("fmi3SetBinary", st).map(drop)
        });
        self.scratch.vrs = sv;
        self.map = map;
        r
    }

    fn do_step(&mut self, t: Time, step: Duration) -> UnitResult<StepOutcome> {
        if self.phase != Phase::Stepping {
            return Err(UnitError::InvalidState(format!("do_step while the FMU instance is {}", self.phase.name())));
        }
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0f64);
        let end_secs = secs(t.0 + step.0);
        let (mut from, mut h) = match self.early_at.take() {
            Some((at, exact)) if at == t => (exact, end_secs - exact),
            _ => (secs(t.0), secs(step.0)),
        };
        let mut st;
        let mut repeats = 0;
        loop {
            // SAFETY: a live instance; out-pointers to locals.
            st = unsafe {
                (self.api.do_step)(
                    self.instance,
                    from,
                    h,
                    !self.desc.capabilities.can_get_and_set_state,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                )
            };
            // An early return within half a nanosecond of the step's start cannot be
            // told to the master (its time is integer nanoseconds): the FMU has handled
            // its event, so the step goes on from there.
            if st == c::OK && early && !terminate && time_of(last) <= t && last > from && repeats < 16 {
                (from, h) = (last, end_secs - last);
                repeats += 1;
                continue;
            }
            break;
        }
        let st = self.check("fmi3DoStep", st)?;
        let end = Time(t.0 + step.0);
        let reached = if early || st == c::DISCARD { time_of(last).clamp(t, end) } else { end };
        if terminate {
            if let Some(m) = self.sink.take_last() {
                tracing::info!(target: "mimic::fmu", "{}: terminateSimulation at {}: {m}", self.setup.instance_name, reached);
            }
            return Ok(StepOutcome::Terminate { at: if reached > t { reached } else { end } });
        }
        if st == c::DISCARD {
            return Ok(StepOutcome::Discard { last_successful_time: reached });
        }
        if early && reached < end {
            self.early_at = Some((reached, last));
            return Ok(StepOutcome::EarlyReturn { last_successful_time: reached });
        }
        Ok(StepOutcome::Complete)
    }

    fn save_state(&mut self, slot: usize) -> UnitResult<()> {
        self.live("save_state")?;
        mimic_cosim::check_slot(slot)?;
        if slot >= self.slot_early.len() {
            self.slot_early.resize(slot + 1, None);
        }
        self.slot_early[slot] = self.early_at;
        let (api, mut states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.save(self.instance, api.state.as_ref(), STATE_NAMES.no_state, &mut |n, st| self.check(n, st), slot);
        self.states = states;
        r
    }

    fn restore_state(&mut self, slot: usize) -> UnitResult<()> {
        self.live("restore_state")?;
        self.early_at = self.slot_early.get(slot).copied().flatten();
        let (api, mut states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.restore(self.instance, api.state.as_ref(), STATE_NAMES.no_state, &mut |n, st| self.check(n, st), slot);
        self.states = states;
        r
    }

    fn serialize_state(&mut self, slot: usize) -> UnitResult<Vec<u8>> {
        self.live("serialize_state")?;
        let (api, states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.serialize(self.instance, api.serialize.as_ref(), &STATE_NAMES, &mut |n, st| self.check(n, st), slot);
        self.states = states;
        r
    }

    fn deserialize_state(&mut self, slot: usize, bytes: &[u8]) -> UnitResult<()> {
        self.live("deserialize_state")?;
        let (api, mut states) = (self.api.clone(), std::mem::take(&mut self.states));
        let r = states.deserialize(
            self.instance,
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
                // SAFETY: a live instance.
                let st = unsafe { (self.api.terminate)(self.instance) };
                self.phase = Phase::Terminated;
                self.check("fmi3Terminate", st).map(drop)
            }
            _ => Ok(()),
        }
    }
}

impl Drop for Fmi3Unit {
    fn drop(&mut self) {
        if self.instance.is_null() || self.phase == Phase::Fatal {
            // After Fatal the standard allows no call at all: the instance is leaked.
            return;
        }
        self.states.free_all(self.instance, self.api.state.as_ref());
        // SAFETY: the instance is freed once; nothing uses it afterwards.
        unsafe { (self.api.free_instance)(self.instance) };
        self.instance = std::ptr::null_mut();
    }
}
