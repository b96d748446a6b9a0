//! One FMU instance: the mimic unit behind it, the FMI 3.0 state machine, the logger and
//! the buffers that `fmi3GetString` / `fmi3GetBinary` hand out.
//!
//! Parameters are the factory's arguments in mimic (a unit may fold them into its
//! equations when it is built), so an `fmi3Set*` of a parameter before or during
//! initialization rebuilds the unit with the new value and replays the inputs set so far;
//! a set of an input is passed to the unit at once (so a bad value is refused by that call)
//! and kept, to be replayed after `fmi3EnterInitializationMode` and after a rebuild.

use crate::config::UnitConfig;
use crate::registry::registry;
use mimic_cosim::{
    Causality, Duration, InitConfig, ModelDescription, ParamValue, Params, Time, Unit, UnitContext, Value, ValueRef, VarType,
};
use std::collections::HashSet;
use std::ffi::{CString, c_char, c_void};
use std::path::PathBuf;
use std::sync::Mutex;

/// `fmi3LogMessageCallback`.
pub type LogMessage = unsafe extern "C" fn(env: *mut c_void, status: i32, category: *const c_char, message: *const c_char);

pub const OK: i32 = 0;
pub const WARNING: i32 = 1;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;

/// The FMI 3.0 Co-Simulation states mimic distinguishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Initialization,
    Step,
    Terminated,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::Initialization => "Initialization Mode",
            Phase::Step => "Step Mode",
            Phase::Terminated => "Terminated",
        }
    }
}

/// Addresses of live instances: a pointer not in the set is refused (fmi3Error), so a
/// freed or foreign pointer never reaches `&mut Instance`.
pub static LIVE: Mutex<Option<HashSet<usize>>> = Mutex::new(None);

pub fn register(p: *mut Instance) {
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).get_or_insert_with(HashSet::new).insert(p as usize);
}
pub fn unregister(p: *mut Instance) -> bool {
    let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    let removed = live.as_mut().is_some_and(|s| s.remove(&(p as usize)));
    // With the last instance gone the table itself goes: a library that is unloaded
    // (dlclose) after its instances are freed leaves nothing allocated behind.
    if live.as_ref().is_some_and(|s| s.is_empty()) {
        *live = None;
    }
    removed
}
pub fn is_live(p: *mut c_void) -> bool {
    LIVE.lock().unwrap_or_else(|e| e.into_inner()).as_ref().is_some_and(|s| s.contains(&(p as usize)))
}

/// A saved state (`fmi3FMUState` points at one of these).
pub struct SavedState {
    pub slot: usize,
}

pub struct Instance {
    pub name: String,
    config: UnitConfig,
    resources: PathBuf,
    pub unit: Box<dyn Unit>,
    pub desc: ModelDescription,
    pub phase: Phase,
    logger: Option<LogMessage>,
    env: *mut c_void,
    logging_on: bool,
    pub early_return_allowed: bool,
    init: Option<InitConfig>,
    /// Inputs set so far (replayed after a rebuild).
    inputs: Vec<(ValueRef, Value)>,
    pub time: Time,
    pub strings: Vec<CString>,
    pub str_scratch: Vec<String>,
    pub bins: Vec<Vec<u8>>,
    /// Time of the state in each slot.
    pub slot_time: Vec<Option<Time>>,
    pub free_slots: Vec<usize>,
    pub serialized: Vec<u8>,
    /// Addresses of this instance's live `SavedState`s.
    pub live_states: HashSet<usize>,
}

fn build(config: &UnitConfig, resources: &std::path::Path, name: &str) -> Result<Box<dyn Unit>, String> {
    if let Some(why) = crate::registry::not_exportable(&config.kind) {
        return Err(format!("unit kind '{}' is not exportable: {why}", config.kind));
    }
    let reg = registry();
    let kind = reg.get(&config.kind).ok_or_else(|| format!("unknown unit kind '{}' in {}", config.kind, crate::config::FILE))?;
    let params = Params::new(config.parameters.clone(), resources.to_path_buf());
    let ctx = UnitContext { system: "fmu".into(), name: name.into(), system_file: None };
    let unit = (kind.factory)(&ctx, &params).map_err(|e| format!("'{}': {e}", config.kind))?;
    if let Some(key) = params.unread().first() {
        return Err(format!("'{}': unknown parameter '{key}'; accepted: {}", config.kind, params.asked().join(", ")));
    }
    Ok(unit)
}

impl Instance {
    pub fn new(
        name: &str,
        resources: PathBuf,
        logger: Option<LogMessage>,
        env: *mut c_void,
        logging_on: bool,
        early_return_allowed: bool,
    ) -> Result<Instance, String> {
        let config = UnitConfig::read(&resources)?;
        let unit = build(&config, &resources, name)?;
        let desc = unit.description().clone();
        Ok(Instance {
            name: name.into(),
            config,
            resources,
            unit,
            desc,
            phase: Phase::Instantiated,
            logger,
            env,
            logging_on,
            early_return_allowed,
            init: None,
            inputs: Vec::new(),
            time: Time(0),
            strings: Vec::new(),
            str_scratch: Vec::new(),
            bins: Vec::new(),
            slot_time: Vec::new(),
            free_slots: Vec::new(),
            serialized: Vec::new(),
            live_states: HashSet::new(),
        })
    }

    /// `fmi3SetDebugLogging`.
    pub fn set_logging(&mut self, on: bool) {
        self.logging_on = on;
    }

    /// Sends a message to the importer's logger (errors always, the rest with loggingOn).
    pub fn log(&self, status: i32, category: &str, message: &str) {
        if status < WARNING && !self.logging_on {
            return;
        }
        let Some(cb) = self.logger else { return };
        let cat = CString::new(category).unwrap_or_default();
        let msg = CString::new(message.replace('\0', " ")).unwrap_or_default();
        // SAFETY: the importer's callback with its own environment pointer.
        unsafe { cb(self.env, status, cat.as_ptr(), msg.as_ptr()) };
    }

    /// Logs `message` as an error and returns fmi3Error.
    pub fn fail(&self, message: &str) -> i32 {
        self.log(ERROR, "logStatusError", &format!("{}: {message}", self.name));
        ERROR
    }

    /// Rebuilds the unit from the configuration (after a parameter changed, or at reset).
    pub fn rebuild(&mut self) -> Result<(), String> {
        self.unit = build(&self.config, &self.resources, &self.name)?;
        self.desc = self.unit.description().clone();
        if let Some(init) = self.init {
            self.initialize_and_replay(init)?;
        }
        Ok(())
    }

    /// The unit's `enter_initialization`, then the inputs set so far.
    fn initialize_and_replay(&mut self, init: InitConfig) -> Result<(), String> {
        self.unit.enter_initialization(&init).map_err(|e| e.to_string())?;
        for (vr, v) in &self.inputs {
            mimic_cosim::unit::set_value(self.unit.as_mut(), *vr, v).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    pub fn enter_initialization(&mut self, init: InitConfig) -> Result<(), String> {
        self.init = Some(init);
        self.time = init.start;
        self.initialize_and_replay(init)?;
        self.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi3Reset`: back to Instantiated with the exported parameters.
    pub fn reset(&mut self, original: &UnitConfig) -> Result<(), String> {
        self.config = original.clone();
        self.init = None;
        self.inputs.clear();
        self.rebuild()?;
        self.phase = Phase::Instantiated;
        self.time = Time(0);
        // The rebuilt unit has no saved states, but the importer may still hold (and later
        // set or free) states taken before the reset: their slots stay reserved, emptied,
        // so that a new state never shares a slot with an old one.
        for t in &mut self.slot_time {
            *t = None;
        }
        Ok(())
    }

    pub fn exported_config(&self) -> Result<UnitConfig, String> {
        UnitConfig::read(&self.resources)
    }

    /// The time variable's value reference (after the unit's own, as `mimic describe` writes).
    pub fn time_vr(&self) -> u32 {
        self.desc.variables.len() as u32
    }

    /// Sets of values by value reference, routed by causality and state: parameters (before
    /// Step Mode) rebuild the unit; everything else goes to the unit, buffered while
    /// Instantiated.
    pub fn set(&mut self, vrs: &[ValueRef], value: Value, ty: VarType) -> Result<(), String> {
        if self.phase == Phase::Terminated {
            return Err("set after fmi3Terminate".into());
        }
        let mut at = 0;
        let mut parameter_changed = false;
        let mut direct: Vec<(ValueRef, Value)> = Vec::new();
        for &vr in vrs {
            let Some(var) = self.desc.variable(vr) else {
                if vr.0 == self.time_vr() {
                    return Err("the independent variable 'time' cannot be set".into());
                }
                return Err(format!("no {ty} variable with value reference {}", vr.0));
            };
            if var.ty != ty {
                return Err(format!("value reference {} is '{}', a {} variable, not {ty}", vr.0, var.name, var.ty));
            }
            let n = var.len();
            let part = slice(&value, at, n).ok_or_else(|| format!("too few values for '{}' ({n} element(s))", var.name))?;
            at += n;
            let is_param = matches!(var.causality, Causality::Parameter | Causality::StructuralParameter);
            if is_param && self.phase != Phase::Step {
                self.config.parameters.insert(var.name.clone(), to_param(&part, var.is_array()));
                parameter_changed = true;
            } else if is_param {
                return Err(format!("parameter '{}' is fixed: it can be set before Step Mode only", var.name));
            } else {
                direct.push((vr, part));
            }
        }
        if at != value.len() {
            return Err(format!("{} values given for variables of {at} element(s) in all", value.len()));
        }
        if parameter_changed {
            self.rebuild()?;
        }
        for (vr, v) in direct {
            // Applied at once, also while Instantiated, so that a bad value (NaN, an output
            // or local variable) is refused by this call, not later by
            // fmi3EnterInitializationMode; kept to be replayed after a rebuild.
            mimic_cosim::unit::set_value(self.unit.as_mut(), vr, &v).map_err(|e| e.to_string())?;
            if self.phase != Phase::Step {
                self.inputs.retain(|(r, _)| *r != vr);
                self.inputs.push((vr, v));
            }
        }
        Ok(())
    }

    pub fn new_slot(&mut self) -> usize {
        if let Some(s) = self.free_slots.pop() {
            return s;
        }
        self.slot_time.push(None);
        self.slot_time.len() - 1
    }

    pub fn step(&mut self, t: f64, h: f64) -> Result<mimic_cosim::StepOutcome, String> {
        let t = Time(nanos(t)?);
        let h = Duration(nanos(h)?);
        if h.0 == 0 {
            return Err("communicationStepSize must be > 0".into());
        }
        let r = self.unit.do_step(t, h).map_err(|e| e.to_string())?;
        self.time = match r {
            mimic_cosim::StepOutcome::Complete => Time(t.0 + h.0),
            mimic_cosim::StepOutcome::EarlyReturn { last_successful_time } | mimic_cosim::StepOutcome::Discard { last_successful_time } => {
                last_successful_time
            }
            mimic_cosim::StepOutcome::Terminate { at } => at,
        };
        Ok(r)
    }
}

/// Seconds to nanoseconds (nearest); negative or non-finite times are refused.
pub fn nanos(secs: f64) -> Result<u64, String> {
    if !secs.is_finite() || !(0.0..=1.8e10).contains(&secs) {
        return Err(format!("time {secs} s is not a valid simulation time"));
    }
    Ok((secs * 1e9).round() as u64)
}

fn slice(v: &Value, at: usize, n: usize) -> Option<Value> {
    Some(match v {
        Value::F64(x) => Value::F64(x.get(at..at + n)?.to_vec()),
        Value::I64(x) => Value::I64(x.get(at..at + n)?.to_vec()),
        Value::Bool(x) => Value::Bool(x.get(at..at + n)?.to_vec()),
        Value::Str(x) => Value::Str(x.get(at..at + n)?.to_vec()),
        Value::Bytes(x) => Value::Bytes(x.get(at..at + n)?.to_vec()),
    })
}

fn to_param(v: &Value, array: bool) -> ParamValue {
    let items: Vec<ParamValue> = match v {
        Value::F64(x) => x.iter().map(|&f| ParamValue::Float(f)).collect(),
        Value::I64(x) => x.iter().map(|&i| ParamValue::Int(i)).collect(),
        Value::Bool(x) => x.iter().map(|&b| ParamValue::Bool(b)).collect(),
        Value::Str(x) => x.iter().map(|s| ParamValue::Str(s.clone())).collect(),
        Value::Bytes(x) => x.iter().map(|b| ParamValue::Str(b.iter().map(|c| format!("{c:02x}")).collect())).collect(),
    };
    if array || items.len() != 1 { ParamValue::Array(items) } else { items.into_iter().next().expect("one item") }
}
