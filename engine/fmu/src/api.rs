//! The FMI 3.0 C API for Co-Simulation, implemented over a mimic unit.
//!
//! Every function checks its instance pointer against the set of live instances (a freed,
//! null or foreign pointer gets `fmi3Error`, never a dereference), checks its array
//! pointers, and runs under `catch_unwind`: a panic in a unit is logged and returned as
//! `fmi3Error`; it never crosses the C boundary. Functions of the standard that a
//! Co-Simulation FMU without event mode does not offer (Model Exchange, Scheduled
//! Execution, clocks, derivatives, configuration mode) exist, log why, and return
//! `fmi3Error`.

// These are C entry points: their contract is the FMI 3.0 standard, which a Rust `unsafe`
// marker cannot express to a C caller; every pointer argument is checked (null, sizes,
// live instance, live state) before it is dereferenced.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use crate::instance::{self, DISCARD, ERROR, Instance, OK, Phase, SavedState};
use mimic_cosim::{InitConfig, StepOutcome, Time, ValueRef, VarType};
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

type Status = i32;

fn panic_text(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| p.downcast_ref::<String>().cloned()).unwrap_or_else(|| "panic".into())
}

/// Runs `f` on a live instance; `call` names the function in messages.
fn with(inst: *mut c_void, call: &str, f: impl FnOnce(&mut Instance) -> Status) -> Status {
    if inst.is_null() || !instance::is_live(inst) {
        not_live(call, inst);
        return ERROR;
    }
    // SAFETY: the pointer is a live instance made by fmi3InstantiateCoSimulation; FMI
    // forbids concurrent calls on one instance.
    let i = unsafe { &mut *(inst as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| f(i))) {
        Ok(s) => s,
        Err(p) => i.fail(&format!("{call}: internal error: {}", panic_text(p))),
    }
}

/// A call on a pointer that is not a live instance has no logger to report to (the logger
/// belongs to the instance): the message goes to the process's stderr.
fn not_live(call: &str, inst: *mut c_void) {
    let what = if inst.is_null() {
        "the instance is NULL".to_string()
    } else {
        format!("{inst:p} is not a live instance of this FMU (freed, or not returned by fmi3InstantiateCoSimulation)")
    };
    let _ = catch_unwind(|| eprintln!("mimic-fmu: {call}: {what}"));
}

fn phase_in(i: &Instance, call: &str, allowed: &[Phase]) -> Result<(), Status> {
    if allowed.contains(&i.phase) { Ok(()) } else { Err(i.fail(&format!("{call} is not allowed in {}", i.phase.name()))) }
}

/// A slice from a C array, refusing NULL with a nonzero length.
unsafe fn arr<'a, T>(i: &Instance, call: &str, what: &str, p: *const T, n: usize) -> Result<&'a [T], Status> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(i.fail(&format!("{call}: {what} is NULL")));
    }
    // SAFETY: the importer passes n valid elements (FMI 3.0).
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn arr_mut<'a, T>(i: &Instance, call: &str, what: &str, p: *mut T, n: usize) -> Result<&'a mut [T], Status> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(i.fail(&format!("{call}: {what} is NULL")));
    }
    // SAFETY: as arr.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn vrs<'a>(p: *const u32, n: usize) -> &'a [ValueRef] {
    if n == 0 {
        return &[];
    }
    // SAFETY: ValueRef is repr(transparent) over u32; checked non-null by the caller.
    unsafe { std::slice::from_raw_parts(p as *const ValueRef, n) }
}

/// Every value reference names a variable of type `ty` (the independent variable counts as
/// a Float64 output where `time_readable`): a clear message for an unknown reference or a
/// wrong type, before the unit sees the call.
fn check_refs(i: &Instance, refs: &[ValueRef], ty: VarType, time_readable: bool) -> Result<(), String> {
    for r in refs {
        match i.desc.variable(*r) {
            Some(v) if v.ty == ty => {}
            Some(v) => {
                return Err(format!(
                    "value reference {} is '{}', a {} variable, not {}",
                    r.0,
                    v.name,
                    v.ty.fmi_element(),
                    ty.fmi_element()
                ));
            }
            None if r.0 == i.time_vr() && ty == VarType::F64 && time_readable => {}
            None if r.0 == i.time_vr() && ty == VarType::F64 => return Err("the independent variable 'time' cannot be set".into()),
            None if r.0 == i.time_vr() => {
                return Err(format!(
                    "value reference {} is the independent variable 'time', a Float64 variable, not {}",
                    r.0,
                    ty.fmi_element()
                ));
            }
            None => return Err(format!("no {} variable with value reference {}", ty.fmi_element(), r.0)),
        }
    }
    Ok(())
}

macro_rules! try_s {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(s) => return s,
        }
    };
}

// ---- instance lifecycle ---------------------------------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetDebugLogging(inst: *mut c_void, logging_on: bool, _n: usize, _categories: *const *const c_char) -> Status {
    with(inst, "fmi3SetDebugLogging", |i| {
        i.set_logging(logging_on);
        OK
    })
}

/// # Safety
/// Called by an FMI importer with the arguments FMI 3.0 specifies.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instance_name: *const c_char,
    token: *const c_char,
    resource_path: *const c_char,
    _visible: bool,
    logging_on: bool,
    event_mode_used: bool,
    early_return_allowed: bool,
    _required: *const u32,
    n_required: usize,
    env: *mut c_void,
    logger: Option<instance::LogMessage>,
    _intermediate: *mut c_void,
) -> *mut c_void {
    let made = catch_unwind(AssertUnwindSafe(|| {
        let text = |p: *const c_char| {
            if p.is_null() {
                None
            } else {
                // SAFETY: NUL-terminated strings from the importer.
                Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
            }
        };
        let name = text(instance_name).unwrap_or_else(|| "fmu".into());
        let say = |msg: &str| {
            if let Some(cb) = logger {
                let cat = CString::new("logStatusError").unwrap_or_default();
                let m = CString::new(format!("{name}: {msg}")).unwrap_or_default();
                // SAFETY: the importer's callback.
                unsafe { cb(env, ERROR, cat.as_ptr(), m.as_ptr()) };
            }
        };
        if event_mode_used {
            say("event mode is not supported (hasEventMode=\"false\"): instantiate with eventModeUsed = false");
            return std::ptr::null_mut();
        }
        if n_required > 0 {
            say("intermediate variable access is not supported");
            return std::ptr::null_mut();
        }
        let Some(res) = text(resource_path) else {
            say("resourcePath is NULL: the FMU reads its unit from resources/mimic-unit.toml");
            return std::ptr::null_mut();
        };
        match Instance::new(&name, res.into(), logger, env, logging_on, early_return_allowed) {
            // A token from another modelDescription.xml (another kind, other parameters) is
            // refused: the importer would read variables this instance does not have.
            Ok(inst) if text(token).is_some_and(|t| !t.is_empty() && t != inst.desc.instantiation_token) => {
                say(&format!(
                    "instantiationToken '{}' does not match this FMU's '{}' (a modelDescription.xml of another export?)",
                    text(token).unwrap_or_default(),
                    inst.desc.instantiation_token
                ));
                std::ptr::null_mut()
            }
            Ok(inst) => {
                let p = Box::into_raw(Box::new(inst));
                instance::register(p);
                p as *mut c_void
            }
            Err(e) => {
                say(&e);
                std::ptr::null_mut()
            }
        }
    }));
    made.unwrap_or(std::ptr::null_mut())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeInstance(inst: *mut c_void) {
    // FMI 3.0: a NULL instance is ignored.
    if inst.is_null() {
        return;
    }
    if !instance::unregister(inst as *mut Instance) {
        not_live("fmi3FreeInstance", inst);
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: made by Box::into_raw in fmi3InstantiateCoSimulation, unregistered above
        // so no later call can reach it.
        let boxed = unsafe { Box::from_raw(inst as *mut Instance) };
        for &s in &boxed.live_states {
            // SAFETY: each live state was made by Box::into_raw and is freed once.
            drop(unsafe { Box::from_raw(s as *mut SavedState) });
        }
        drop(boxed);
    }));
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    inst: *mut c_void,
    tolerance_defined: bool,
    tolerance: f64,
    start: f64,
    stop_defined: bool,
    stop: f64,
) -> Status {
    with(inst, "fmi3EnterInitializationMode", |i| {
        try_s!(phase_in(i, "fmi3EnterInitializationMode", &[Phase::Instantiated]));
        let start = try_s!(instance::nanos(start).map_err(|e| i.fail(&e)));
        let stop = if stop_defined { Some(Time(try_s!(instance::nanos(stop).map_err(|e| i.fail(&e))))) } else { None };
        let init = InitConfig {
            start: Time(start),
            stop,
            tolerance: tolerance_defined.then_some(tolerance),
            early_return_allowed: i.early_return_allowed,
        };
        match i.enter_initialization(init) {
            Ok(()) => OK,
            Err(e) => i.fail(&format!("fmi3EnterInitializationMode: {e}")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(inst: *mut c_void) -> Status {
    with(inst, "fmi3ExitInitializationMode", |i| {
        try_s!(phase_in(i, "fmi3ExitInitializationMode", &[Phase::Initialization]));
        match i.unit.exit_initialization() {
            Ok(()) => {
                i.phase = Phase::Step;
                OK
            }
            Err(e) => i.fail(&format!("fmi3ExitInitializationMode: {e}")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(inst: *mut c_void) -> Status {
    with(inst, "fmi3Terminate", |i| {
        try_s!(phase_in(i, "fmi3Terminate", &[Phase::Step, Phase::Initialization]));
        i.phase = Phase::Terminated;
        match i.unit.terminate() {
            Ok(()) => OK,
            Err(e) => i.fail(&format!("fmi3Terminate: {e}")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(inst: *mut c_void) -> Status {
    with(inst, "fmi3Reset", |i| {
        let original = try_s!(i.exported_config().map_err(|e| i.fail(&e)));
        match i.reset(&original) {
            Ok(()) => OK,
            Err(e) => i.fail(&format!("fmi3Reset: {e}")),
        }
    })
}

#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub extern "C" fn fmi3DoStep(
    inst: *mut c_void,
    current: f64,
    step: f64,
    _no_set_prior: bool,
    event_handling_needed: *mut bool,
    terminate_simulation: *mut bool,
    early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    with(inst, "fmi3DoStep", |i| {
        try_s!(phase_in(i, "fmi3DoStep", &[Phase::Step]));
        if event_handling_needed.is_null() || terminate_simulation.is_null() || early_return.is_null() || last_successful_time.is_null() {
            return i.fail("fmi3DoStep: an output argument is NULL");
        }
        let outcome = try_s!(i.step(current, step).map_err(|e| i.fail(&format!("fmi3DoStep at t = {current}: {e}"))));
        let last = i.time.as_secs_f64();
        // SAFETY: checked non-null above.
        unsafe {
            *event_handling_needed = false;
            *terminate_simulation = matches!(outcome, StepOutcome::Terminate { .. });
            *early_return = matches!(outcome, StepOutcome::EarlyReturn { .. });
            *last_successful_time = last;
        }
        if matches!(outcome, StepOutcome::Discard { .. }) { DISCARD } else { OK }
    })
}

// ---- values ---------------------------------------------------------------------------

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetFloat64(inst: *mut c_void, vr: *const u32, nvr: usize, values: *mut f64, n: usize) -> Status {
    with(inst, "fmi3GetFloat64", |i| {
        try_s!(phase_in(i, "fmi3GetFloat64", &[Phase::Initialization, Phase::Step, Phase::Terminated]));
        try_s!(unsafe { arr(i, "fmi3GetFloat64", "valueReferences", vr, nvr) });
        let out = try_s!(unsafe { arr_mut(i, "fmi3GetFloat64", "values", values, n) });
        let refs = vrs(vr, nvr);
        try_s!(check_refs(i, refs, VarType::F64, true).map_err(|e| i.fail(&format!("fmi3GetFloat64: {e}"))));
        let tvr = i.time_vr();
        let r = if refs.iter().any(|r| r.0 == tvr) {
            get_with_time(i, refs, out)
        } else {
            i.unit.get_f64(refs, out).map_err(|e| e.to_string())
        };
        match r {
            Ok(()) => OK,
            Err(e) => i.fail(&format!("fmi3GetFloat64: {e}")),
        }
    })
}

fn get_with_time(i: &mut Instance, refs: &[ValueRef], out: &mut [f64]) -> Result<(), String> {
    let tvr = i.time_vr();
    let mut at = 0;
    for &r in refs {
        if r.0 == tvr {
            *out.get_mut(at).ok_or("too few values")? = i.time.as_secs_f64();
            at += 1;
            continue;
        }
        let n = i.desc.variable(r).map_or(1, |v| v.len());
        let dst = out.get_mut(at..at + n).ok_or("too few values")?;
        i.unit.get_f64(&[r], dst).map_err(|e| e.to_string())?;
        at += n;
    }
    if at != out.len() {
        return Err(format!("nValues = {} but the variables have {at} element(s)", out.len()));
    }
    Ok(())
}

macro_rules! get_plain {
    ($name:ident, $t:ty, $method:ident, $lane:expr) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(inst: *mut c_void, vr: *const u32, nvr: usize, values: *mut $t, n: usize) -> Status {
            with(inst, stringify!($name), |i| {
                try_s!(phase_in(i, stringify!($name), &[Phase::Initialization, Phase::Step, Phase::Terminated]));
                try_s!(unsafe { arr(i, stringify!($name), "valueReferences", vr, nvr) });
                let out = try_s!(unsafe { arr_mut(i, stringify!($name), "values", values, n) });
                try_s!(check_refs(i, vrs(vr, nvr), $lane, true).map_err(|e| i.fail(&format!("{}: {e}", stringify!($name)))));
                match i.unit.$method(vrs(vr, nvr), out) {
                    Ok(()) => OK,
                    Err(e) => i.fail(&format!("{}: {e}", stringify!($name))),
                }
            })
        }
    };
}

get_plain!(fmi3GetInt64, i64, get_i64, VarType::I64);
get_plain!(fmi3GetBoolean, bool, get_bool, VarType::Bool);

macro_rules! set_plain {
    ($name:ident, $t:ty, $method:ident, $lane:expr, $wrap:expr) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(inst: *mut c_void, vr: *const u32, nvr: usize, values: *const $t, n: usize) -> Status {
            with(inst, stringify!($name), |i| {
                try_s!(unsafe { arr(i, stringify!($name), "valueReferences", vr, nvr) });
                let vals = try_s!(unsafe { arr(i, stringify!($name), "values", values, n) });
                let refs = vrs(vr, nvr);
                try_s!(check_refs(i, refs, $lane, false).map_err(|e| i.fail(&format!("{}: {e}", stringify!($name)))));
                let r = if i.phase == Phase::Step {
                    i.unit.$method(refs, vals).map_err(|e| e.to_string())
                } else {
                    i.set(refs, $wrap(vals), $lane)
                };
                match r {
                    Ok(()) => OK,
                    Err(e) => i.fail(&format!("{}: {e}", stringify!($name))),
                }
            })
        }
    };
}

set_plain!(fmi3SetFloat64, f64, set_f64, VarType::F64, |v: &[f64]| mimic_cosim::Value::F64(v.to_vec()));
set_plain!(fmi3SetInt64, i64, set_i64, VarType::I64, |v: &[i64]| mimic_cosim::Value::I64(v.to_vec()));
set_plain!(fmi3SetBoolean, bool, set_bool, VarType::Bool, |v: &[bool]| mimic_cosim::Value::Bool(v.to_vec()));

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetString(inst: *mut c_void, vr: *const u32, nvr: usize, values: *mut *const c_char, n: usize) -> Status {
    with(inst, "fmi3GetString", |i| {
        try_s!(phase_in(i, "fmi3GetString", &[Phase::Initialization, Phase::Step, Phase::Terminated]));
        try_s!(unsafe { arr(i, "fmi3GetString", "valueReferences", vr, nvr) });
        let out = try_s!(unsafe { arr_mut(i, "fmi3GetString", "values", values, n) });
        try_s!(check_refs(i, vrs(vr, nvr), VarType::Str, true).map_err(|e| i.fail(&format!("fmi3GetString: {e}"))));
        let mut scratch = std::mem::take(&mut i.str_scratch);
        scratch.resize(n, String::new());
        let r = i.unit.get_str(vrs(vr, nvr), &mut scratch);
        if let Err(e) = r {
            i.str_scratch = scratch;
            return i.fail(&format!("fmi3GetString: {e}"));
        }
        i.strings = scratch.iter().map(|s| CString::new(s.replace('\0', " ")).unwrap_or_default()).collect();
        for (o, s) in out.iter_mut().zip(&i.strings) {
            *o = s.as_ptr();
        }
        i.str_scratch = scratch;
        OK
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetString(inst: *mut c_void, vr: *const u32, nvr: usize, values: *const *const c_char, n: usize) -> Status {
    with(inst, "fmi3SetString", |i| {
        try_s!(unsafe { arr(i, "fmi3SetString", "valueReferences", vr, nvr) });
        let ptrs = try_s!(unsafe { arr(i, "fmi3SetString", "values", values, n) });
        if ptrs.iter().any(|p| p.is_null()) {
            return i.fail("fmi3SetString: a string is NULL");
        }
        // SAFETY: NUL-terminated strings from the importer.
        let strings: Vec<String> = ptrs.iter().map(|&p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()).collect();
        let refs = vrs(vr, nvr);
        try_s!(check_refs(i, refs, VarType::Str, false).map_err(|e| i.fail(&format!("fmi3SetString: {e}"))));
        let r = if i.phase == Phase::Step {
            i.unit.set_str(refs, &strings).map_err(|e| e.to_string())
        } else {
            i.set(refs, mimic_cosim::Value::Str(strings), VarType::Str)
        };
        match r {
            Ok(()) => OK,
            Err(e) => i.fail(&format!("fmi3SetString: {e}")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetBinary(
    inst: *mut c_void,
    vr: *const u32,
    nvr: usize,
    sizes: *mut usize,
    values: *mut *const u8,
    n: usize,
) -> Status {
    with(inst, "fmi3GetBinary", |i| {
        try_s!(phase_in(i, "fmi3GetBinary", &[Phase::Initialization, Phase::Step, Phase::Terminated]));
        try_s!(unsafe { arr(i, "fmi3GetBinary", "valueReferences", vr, nvr) });
        let out = try_s!(unsafe { arr_mut(i, "fmi3GetBinary", "values", values, n) });
        let sz = try_s!(unsafe { arr_mut(i, "fmi3GetBinary", "valueSizes", sizes, n) });
        try_s!(check_refs(i, vrs(vr, nvr), VarType::Bytes, true).map_err(|e| i.fail(&format!("fmi3GetBinary: {e}"))));
        let mut bins = std::mem::take(&mut i.bins);
        bins.resize(n, Vec::new());
        if let Err(e) = i.unit.get_bytes(vrs(vr, nvr), &mut bins) {
            i.bins = bins;
            return i.fail(&format!("fmi3GetBinary: {e}"));
        }
        for ((o, s), b) in out.iter_mut().zip(sz.iter_mut()).zip(&bins) {
            *o = b.as_ptr();
            *s = b.len();
        }
        i.bins = bins;
        OK
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetBinary(
    inst: *mut c_void,
    vr: *const u32,
    nvr: usize,
    sizes: *const usize,
    values: *const *const u8,
    n: usize,
) -> Status {
    with(inst, "fmi3SetBinary", |i| {
        try_s!(unsafe { arr(i, "fmi3SetBinary", "valueReferences", vr, nvr) });
        let ptrs = try_s!(unsafe { arr(i, "fmi3SetBinary", "values", values, n) });
        let sz = try_s!(unsafe { arr(i, "fmi3SetBinary", "valueSizes", sizes, n) });
        let mut bins = Vec::with_capacity(n);
        for (&p, &len) in ptrs.iter().zip(sz) {
            bins.push(try_s!(unsafe { arr(i, "fmi3SetBinary", "a binary value", p, len) }).to_vec());
        }
        let refs = vrs(vr, nvr);
        try_s!(check_refs(i, refs, VarType::Bytes, false).map_err(|e| i.fail(&format!("fmi3SetBinary: {e}"))));
        let r = if i.phase == Phase::Step {
            i.unit.set_bytes(refs, &bins).map_err(|e| e.to_string())
        } else {
            i.set(refs, mimic_cosim::Value::Bytes(bins), VarType::Bytes)
        };
        match r {
            Ok(()) => OK,
            Err(e) => i.fail(&format!("fmi3SetBinary: {e}")),
        }
    })
}

/// The types mimic units never have: any value reference is unknown.
macro_rules! no_such_type {
    ($get:ident, $set:ident, $t:ty, $tyname:literal) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $get(inst: *mut c_void, vr: *const u32, nvr: usize, _values: *mut $t, _n: usize) -> Status {
            no_type(inst, stringify!($get), $tyname, vr, nvr)
        }
        #[unsafe(no_mangle)]
        pub extern "C" fn $set(inst: *mut c_void, vr: *const u32, nvr: usize, _values: *const $t, _n: usize) -> Status {
            no_type(inst, stringify!($set), $tyname, vr, nvr)
        }
    };
}

fn no_type(inst: *mut c_void, call: &str, ty: &str, vr: *const u32, nvr: usize) -> Status {
    with(inst, call, |i| {
        if nvr == 0 {
            return OK;
        }
        let first = if vr.is_null() { "NULL".to_string() } else { unsafe { *vr }.to_string() };
        i.fail(&format!("{call}: this FMU has no {ty} variables (value reference {first})"))
    })
}

no_such_type!(fmi3GetFloat32, fmi3SetFloat32, f32, "Float32");
no_such_type!(fmi3GetInt8, fmi3SetInt8, i8, "Int8");
no_such_type!(fmi3GetUInt8, fmi3SetUInt8, u8, "UInt8");
no_such_type!(fmi3GetInt16, fmi3SetInt16, i16, "Int16");
no_such_type!(fmi3GetUInt16, fmi3SetUInt16, u16, "UInt16");
no_such_type!(fmi3GetInt32, fmi3SetInt32, i32, "Int32");
no_such_type!(fmi3GetUInt32, fmi3SetUInt32, u32, "UInt32");
no_such_type!(fmi3GetUInt64, fmi3SetUInt64, u64, "UInt64");
no_such_type!(fmi3GetClock, fmi3SetClock, bool, "Clock");

// ---- FMU state ------------------------------------------------------------------------

fn state_of(i: &Instance, call: &str, s: *mut c_void) -> Result<usize, Status> {
    if s.is_null() || !i.live_states.contains(&(s as usize)) {
        return Err(i.fail(&format!("{call}: not an FMU state of this instance")));
    }
    // SAFETY: a live SavedState of this instance.
    Ok(unsafe { &*(s as *const SavedState) }.slot)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetFMUState(inst: *mut c_void, state: *mut *mut c_void) -> Status {
    with(inst, "fmi3GetFMUState", |i| {
        if state.is_null() {
            return i.fail("fmi3GetFMUState: FMUState is NULL");
        }
        try_s!(phase_in(i, "fmi3GetFMUState", &[Phase::Initialization, Phase::Step, Phase::Terminated]));
        // SAFETY: checked non-null.
        let existing = unsafe { *state };
        let slot = if existing.is_null() { i.new_slot() } else { try_s!(state_of(i, "fmi3GetFMUState", existing)) };
        if let Err(e) = i.unit.save_state(slot) {
            if existing.is_null() {
                i.free_slots.push(slot);
            }
            return i.fail(&format!("fmi3GetFMUState: {e}"));
        }
        i.slot_time[slot] = Some(i.time);
        if existing.is_null() {
            let p = Box::into_raw(Box::new(SavedState { slot })) as *mut c_void;
            i.live_states.insert(p as usize);
            // SAFETY: checked non-null.
            unsafe { *state = p };
        }
        OK
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetFMUState(inst: *mut c_void, state: *mut c_void) -> Status {
    with(inst, "fmi3SetFMUState", |i| {
        let slot = try_s!(state_of(i, "fmi3SetFMUState", state));
        match i.unit.restore_state(slot) {
            Ok(()) => {
                i.time = i.slot_time[slot].unwrap_or(i.time);
                if i.phase == Phase::Terminated {
                    i.phase = Phase::Step;
                }
                OK
            }
            Err(e) => i.fail(&format!("fmi3SetFMUState: {e}")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3FreeFMUState(inst: *mut c_void, state: *mut *mut c_void) -> Status {
    with(inst, "fmi3FreeFMUState", |i| {
        if state.is_null() {
            return i.fail("fmi3FreeFMUState: FMUState is NULL");
        }
        // SAFETY: checked non-null.
        let s = unsafe { *state };
        if s.is_null() {
            return OK;
        }
        let slot = try_s!(state_of(i, "fmi3FreeFMUState", s));
        i.live_states.remove(&(s as usize));
        i.free_slots.push(slot);
        i.slot_time[slot] = None;
        // SAFETY: a live SavedState, freed once; the importer's pointer is cleared.
        unsafe {
            drop(Box::from_raw(s as *mut SavedState));
            *state = std::ptr::null_mut();
        }
        OK
    })
}

fn serialized(i: &mut Instance, call: &str, state: *mut c_void) -> Result<Vec<u8>, Status> {
    let slot = state_of(i, call, state)?;
    let body = i.unit.serialize_state(slot).map_err(|e| i.fail(&format!("{call}: {e}")))?;
    let mut bytes = Vec::with_capacity(16 + body.len());
    bytes.extend_from_slice(b"mimicST1");
    bytes.extend_from_slice(&i.slot_time[slot].unwrap_or(i.time).0.to_le_bytes());
    bytes.extend_from_slice(&body);
    Ok(bytes)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SerializedFMUStateSize(inst: *mut c_void, state: *mut c_void, size: *mut usize) -> Status {
    with(inst, "fmi3SerializedFMUStateSize", |i| {
        if size.is_null() {
            return i.fail("fmi3SerializedFMUStateSize: size is NULL");
        }
        let bytes = try_s!(serialized(i, "fmi3SerializedFMUStateSize", state));
        // SAFETY: checked non-null.
        unsafe { *size = bytes.len() };
        i.serialized = bytes;
        OK
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3SerializeFMUState(inst: *mut c_void, state: *mut c_void, buffer: *mut u8, size: usize) -> Status {
    with(inst, "fmi3SerializeFMUState", |i| {
        let bytes = try_s!(serialized(i, "fmi3SerializeFMUState", state));
        if size < bytes.len() {
            return i.fail(&format!("fmi3SerializeFMUState: the buffer holds {size} bytes, the state needs {}", bytes.len()));
        }
        let out = try_s!(unsafe { arr_mut(i, "fmi3SerializeFMUState", "serializedState", buffer, bytes.len()) });
        out.copy_from_slice(&bytes);
        OK
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3DeserializeFMUState(inst: *mut c_void, buffer: *const u8, size: usize, state: *mut *mut c_void) -> Status {
    with(inst, "fmi3DeserializeFMUState", |i| {
        if state.is_null() {
            return i.fail("fmi3DeserializeFMUState: FMUState is NULL");
        }
        let bytes = try_s!(unsafe { arr(i, "fmi3DeserializeFMUState", "serializedState", buffer, size) });
        if bytes.len() < 16 || &bytes[..8] != b"mimicST1" {
            return i.fail("fmi3DeserializeFMUState: not a state serialized by this FMU");
        }
        let time = Time(u64::from_le_bytes(bytes[8..16].try_into().expect("8 bytes")));
        let slot = i.new_slot();
        if let Err(e) = i.unit.deserialize_state(slot, &bytes[16..]) {
            i.free_slots.push(slot);
            return i.fail(&format!("fmi3DeserializeFMUState: {e}"));
        }
        i.slot_time[slot] = Some(time);
        let p = Box::into_raw(Box::new(SavedState { slot })) as *mut c_void;
        i.live_states.insert(p as usize);
        // SAFETY: checked non-null.
        unsafe { *state = p };
        OK
    })
}

// ---- what this FMU does not offer -----------------------------------------------------

macro_rules! unsupported {
    ($($name:ident: $why:literal),* $(,)?) => {$(
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(inst: *mut c_void) -> Status {
            with(inst, stringify!($name), |i| i.fail(concat!(stringify!($name), ": ", $why)))
        }
    )*};
}

unsupported! {
    fmi3EnterEventMode: "event mode is not supported (hasEventMode=\"false\")",
    fmi3EnterStepMode: "event mode is not supported, so Step Mode is entered by fmi3ExitInitializationMode",
    fmi3GetNumberOfVariableDependencies: "variable dependencies are not provided",
    fmi3GetVariableDependencies: "variable dependencies are not provided",
    fmi3GetDirectionalDerivative: "directional derivatives are not provided",
    fmi3GetAdjointDerivative: "adjoint derivatives are not provided",
    fmi3EnterConfigurationMode: "structural parameters are fixed at export",
    fmi3ExitConfigurationMode: "structural parameters are fixed at export",
    fmi3GetIntervalDecimal: "clocks are not supported",
    fmi3GetIntervalFraction: "clocks are not supported",
    fmi3GetShiftDecimal: "clocks are not supported",
    fmi3GetShiftFraction: "clocks are not supported",
    fmi3SetIntervalDecimal: "clocks are not supported",
    fmi3SetIntervalFraction: "clocks are not supported",
    fmi3SetShiftDecimal: "clocks are not supported",
    fmi3SetShiftFraction: "clocks are not supported",
    fmi3EvaluateDiscreteStates: "event mode is not supported",
    fmi3UpdateDiscreteStates: "event mode is not supported",
    fmi3EnterContinuousTimeMode: "Model Exchange is not supported",
    fmi3CompletedIntegratorStep: "Model Exchange is not supported",
    fmi3SetTime: "Model Exchange is not supported",
    fmi3SetContinuousStates: "Model Exchange is not supported",
    fmi3GetContinuousStateDerivatives: "Model Exchange is not supported",
    fmi3GetEventIndicators: "Model Exchange is not supported",
    fmi3GetContinuousStates: "Model Exchange is not supported",
    fmi3GetNominalsOfContinuousStates: "Model Exchange is not supported",
    fmi3GetNumberOfEventIndicators: "Model Exchange is not supported",
    fmi3GetNumberOfContinuousStates: "Model Exchange is not supported",
    fmi3GetOutputDerivatives: "output derivatives are not provided",
    fmi3ActivateModelPartition: "Scheduled Execution is not supported",
}

/// Model Exchange and Scheduled Execution instantiation: refused (NULL).
#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateModelExchange() -> *mut c_void {
    std::ptr::null_mut()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi3InstantiateScheduledExecution() -> *mut c_void {
    std::ptr::null_mut()
}
