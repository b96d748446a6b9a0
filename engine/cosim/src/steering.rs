//! Steering a running master between communication steps, as a master script does:
//! variables by name (`unit.var`, `unit.var[i]`), reading any of them, setting inputs and
//! tunable parameters where FMI 3.0 allows it, and saving / restoring the whole system.
//!
//! The rules are FMI's (FMI 3.0, Sec. 4.2.1, `fmi3Set{VariableType}` in Step Mode):
//! between steps a master may set *inputs* and *tunable parameters*; outputs, locals and
//! fixed parameters are the unit's own. An input fed by a connection belongs to the master's
//! coupling, so setting it by hand is refused too (the next step would overwrite it).
//!
//! A value set here holds until something else sets it (a timed event on the same input, or
//! another call): the master keeps event-driven inputs in its exchange buffers, and this
//! module writes into that buffer as well as into the unit, so both paths agree.
//!
//! [`Master::save_system_state`] saves every unit (FMI `fmi3GetFMUState`), the exchange
//! buffers, the master's clock and event position, and the recorders' file positions;
//! [`Master::restore_system_state`] puts all of it back, cutting the recordings to where
//! they stood, so a restored run continues exactly as the original did from that point.

use crate::master::Master;
use crate::master::lanes::{Elem, Lane, LanesSnapshot};
use crate::observe::recorder::RecorderMark;
use crate::observe::summary::Summary;
use crate::system::ValidationError;
use crate::system::resolve::Units;
use crate::time::Time;
use crate::unit::UnitError;
use crate::value::{Value, ValueRef, VarType};
use crate::variable::{Causality, Variability};

/// Why a steering call was refused. Each names the variable or unit it is about.
#[derive(Debug, thiserror::Error)]
pub enum SteerError {
    /// The reference does not name a variable of this system.
    #[error(transparent)]
    Reference(#[from] ValidationError),
    /// FMI does not allow setting this variable now.
    ///
    /// Only inputs and tunable parameters may be set between steps, and an input fed by a
    /// connection is the master's to set.
    #[error("'{reference}' cannot be set: {reason}")]
    NotSettable {
        /// The reference as written.
        reference: String,
        /// Why, in a sentence that names the causality or the connection.
        reason: String,
    },
    /// The value has the wrong type or number of elements.
    #[error("'{reference}' is {expected}; got {got}")]
    WrongValue {
        /// The reference as written.
        reference: String,
        /// What it takes (`"a f64 scalar"`, `"f64 with 3 elements"`).
        expected: String,
        /// What was given.
        got: String,
    },
    /// The unit refused a get or set (a non-finite value, a unit-specific check).
    #[error("'{reference}': unit '{unit}' refused the {call}")]
    Unit {
        /// The reference as written.
        reference: String,
        /// The unit's instance name.
        unit: String,
        /// `"get"` or `"set"`.
        call: &'static str,
        /// What the unit reported.
        #[source]
        error: UnitError,
    },
    /// A unit of the system cannot save its state.
    #[error("unit '{unit}' cannot save its state (its canGetAndSetFMUState is false), so the system's state cannot be saved")]
    NoState {
        /// The first unit without `canGetAndSetFMUState`.
        unit: String,
    },
    /// Saving or restoring one unit's state failed.
    #[error("unit '{unit}': {call} failed")]
    State {
        /// The unit's instance name.
        unit: String,
        /// `"save_state"` or `"restore_state"`.
        call: &'static str,
        /// What the unit reported.
        #[source]
        error: UnitError,
    },
    /// Moving a recorder's file position failed.
    #[error("recorder '{file}'")]
    Recorder {
        /// The recorder's file.
        file: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The state was saved from another master (or the recorders changed since).
    #[error("this state was saved from another simulation of system '{system}'; restore it into the simulation that saved it")]
    ForeignState {
        /// This master's system name.
        system: String,
    },
}

/// A resolved variable of a master: what [`Master::get_value`] and [`Master::set_value`] use.
#[derive(Clone, Debug)]
pub struct VarHandle {
    /// The reference as written (`unit.var` or `unit.var[i]`).
    pub reference: String,
    /// Index of the unit in the master.
    pub unit: usize,
    /// The variable's value reference in its unit.
    pub vr: ValueRef,
    /// The variable's type.
    pub ty: VarType,
    /// Dimensions of the whole variable (empty for a scalar).
    pub dims: Vec<usize>,
    /// The one element the reference names, for `unit.var[i]`.
    pub elem: Option<usize>,
    /// The variable's causality (what decides whether it may be set).
    pub causality: Causality,
    /// The variable's variability (a parameter may be set only when tunable).
    pub variability: Variability,
    /// Elements of the whole variable.
    whole_len: usize,
    /// Offset of the variable in the master's input buffer of its type, when the master
    /// writes it (connected or event-driven inputs).
    input_offset: Option<usize>,
    /// The output that feeds it, when it is connected.
    connected_from: Option<String>,
}

impl VarHandle {
    /// Elements this handle reads and writes: 1 for a scalar or one element.
    pub fn len(&self) -> usize {
        if self.elem.is_some() { 1 } else { self.whole_len }
    }
    /// Always false: a handle names at least one element.
    pub fn is_empty(&self) -> bool {
        false
    }
    /// The shape of what the handle reads: empty for a scalar or one element.
    pub fn shape(&self) -> &[usize] {
        if self.elem.is_some() { &[] } else { &self.dims }
    }
}

/// The whole system's state at one communication point, from [`Master::save_system_state`].
pub struct SystemState {
    /// Which master saved it (its id, checked on restore).
    owner: u64,
    slot: usize,
    now: Time,
    stop: Time,
    next_event: usize,
    lanes: LanesSnapshot,
    reached: Vec<Time>,
    variable_step: u64,
    magnitude: Vec<f64>,
    summary: Summary,
    recorders: Vec<RecorderMark>,
}

impl SystemState {
    /// The communication point the state was saved at.
    pub fn time(&self) -> Time {
        self.now
    }
}

/// Offset of `vr` in the lane's input buffer of unit `u`, if the master writes it.
fn lane_input_offset<T: Elem>(lane: &Lane<T>, u: usize, vr: ValueRef, len_of: impl Fn(ValueRef) -> usize) -> Option<usize> {
    let ul = lane.units.get(u)?;
    let mut off = ul.write.start;
    for &w in &ul.write_vrs {
        if w == vr {
            return Some(off);
        }
        off += len_of(w);
    }
    None
}

/// The signal offset of the first link that writes into `[off, off + len)`, if any.
fn link_into<T: Elem>(lane: &Lane<T>, off: usize, len: usize) -> Option<usize> {
    lane.links.iter().find(|l| l.dst < off + len && off < l.dst + l.len).map(|l| l.src + (off.max(l.dst) - l.dst))
}

fn put<T: Elem>(buf: &mut [T], offset: usize, items: Vec<T>) {
    for (k, x) in items.into_iter().enumerate() {
        buf[offset + k] = x;
    }
}

fn take<T: Elem>(buf: &[T], offset: usize, len: usize) -> Vec<T> {
    buf[offset..offset + len].to_vec()
}

/// Reads a whole variable from a unit.
fn read_whole(unit: &mut dyn crate::unit::Unit, vr: ValueRef, ty: VarType, len: usize) -> Result<Value, UnitError> {
    let vrs = [vr];
    Ok(match ty {
        VarType::F64 => {
            let mut v = vec![0.0; len];
            unit.get_f64(&vrs, &mut v)?;
            Value::F64(v)
        }
        VarType::I64 => {
            let mut v = vec![0; len];
            unit.get_i64(&vrs, &mut v)?;
            Value::I64(v)
        }
        VarType::Bool => {
            let mut v = vec![false; len];
            unit.get_bool(&vrs, &mut v)?;
            Value::Bool(v)
        }
        VarType::Str => {
            let mut v = vec![String::new(); len];
            unit.get_str(&vrs, &mut v)?;
            Value::Str(v)
        }
        VarType::Bytes => {
            let mut v = vec![Vec::new(); len];
            unit.get_bytes(&vrs, &mut v)?;
            Value::Bytes(v)
        }
    })
}

/// One element of a value, as a one-element value.
fn element(v: &Value, k: usize) -> Value {
    match v {
        Value::F64(x) => Value::F64(vec![x[k]]),
        Value::I64(x) => Value::I64(vec![x[k]]),
        Value::Bool(x) => Value::Bool(vec![x[k]]),
        Value::Str(x) => Value::Str(vec![x[k].clone()]),
        Value::Bytes(x) => Value::Bytes(vec![x[k].clone()]),
    }
}

/// `whole` with element `k` replaced by the single element of `one` (same types).
fn replace_element(whole: &mut Value, k: usize, one: &Value) {
    match (whole, one) {
        (Value::F64(w), Value::F64(o)) => w[k] = o[0],
        (Value::I64(w), Value::I64(o)) => w[k] = o[0],
        (Value::Bool(w), Value::Bool(o)) => w[k] = o[0],
        (Value::Str(w), Value::Str(o)) => w[k].clone_from(&o[0]),
        (Value::Bytes(w), Value::Bytes(o)) => w[k].clone_from(&o[0]),
        _ => {}
    }
}

impl Master {
    /// Resolves `unit.var` or `unit.var[i]` against the units of this master. Unknown
    /// units and variables are errors that list what exists.
    pub fn lookup(&self, reference: &str) -> Result<VarHandle, SteerError> {
        let units = Units {
            names: self.units.iter().map(|s| s.name.as_str()).collect(),
            descs: self.units.iter().map(|s| Some(s.unit.description())).collect(),
        };
        let t = units.resolve(reference)?.expect("every unit of a built master has a description");
        let desc = self.units[t.unit].unit.description();
        let v = &desc.variables[t.var];
        let len_of = |vr: ValueRef| desc.variable(vr).map_or(0, |v| v.len());
        let (input_offset, src) = match v.ty {
            VarType::F64 => self.input_and_link(&self.lanes.f64, t.unit, v.vr, v.len(), len_of),
            VarType::I64 => self.input_and_link(&self.lanes.i64, t.unit, v.vr, v.len(), len_of),
            VarType::Bool => self.input_and_link(&self.lanes.bool, t.unit, v.vr, v.len(), len_of),
            VarType::Str => self.input_and_link(&self.lanes.str, t.unit, v.vr, v.len(), len_of),
            VarType::Bytes => self.input_and_link(&self.lanes.bytes, t.unit, v.vr, v.len(), len_of),
        };
        let connected_from = src.map(|s| {
            if v.ty == VarType::F64 {
                self.f64_labels.get(s).cloned().unwrap_or_else(|| "another unit's output".into())
            } else {
                "another unit's output".into()
            }
        });
        Ok(VarHandle {
            reference: reference.to_string(),
            unit: t.unit,
            vr: v.vr,
            ty: v.ty,
            dims: v.dims.clone(),
            elem: t.elem,
            causality: v.causality,
            variability: v.variability,
            whole_len: v.len(),
            input_offset,
            connected_from,
        })
    }

    fn input_and_link<T: Elem>(
        &self,
        lane: &Lane<T>,
        u: usize,
        vr: ValueRef,
        len: usize,
        len_of: impl Fn(ValueRef) -> usize,
    ) -> (Option<usize>, Option<usize>) {
        let off = lane_input_offset(lane, u, vr, len_of);
        (off, off.and_then(|o| link_into(lane, o, len)))
    }

    fn unit_failure(&self, h: &VarHandle, call: &'static str, error: UnitError) -> SteerError {
        SteerError::Unit { reference: h.reference.clone(), unit: self.units[h.unit].name.clone(), call, error }
    }

    /// The current value of any variable, read from its unit (`fmi3Get{VariableType}`):
    /// one element for `unit.var[i]`, the whole (flattened) variable otherwise.
    pub fn get_value(&mut self, h: &VarHandle) -> Result<Value, SteerError> {
        let unit = self.units[h.unit].unit.as_mut();
        let whole = read_whole(unit, h.vr, h.ty, h.whole_len).map_err(|e| self.unit_failure(h, "get", e))?;
        Ok(match h.elem {
            Some(k) => element(&whole, k),
            None => whole,
        })
    }

    /// Sets an input or a tunable parameter between communication steps; the value holds
    /// for the following steps. Refused, naming the variable: a connected input, any other
    /// causality, a fixed parameter, a value of the wrong type or length.
    pub fn set_value(&mut self, h: &VarHandle, value: &Value) -> Result<(), SteerError> {
        let refuse = |reason: String| SteerError::NotSettable { reference: h.reference.clone(), reason };
        match (h.causality, h.variability) {
            (Causality::Input, _) => {}
            (Causality::Parameter, Variability::Tunable) => {}
            (Causality::Parameter, _) => {
                return Err(refuse("it is a fixed parameter; FMI lets a master change inputs and tunable parameters between steps (give it at load time instead: set={...})".into()));
            }
            (c, _) => {
                return Err(refuse(format!(
                    "it is {}; FMI lets a master change inputs and tunable parameters between steps",
                    c.with_article()
                )));
            }
        }
        if let Some(from) = &h.connected_from {
            return Err(refuse(format!("it is connected from '{from}'; the connection sets it at every step")));
        }
        if value.var_type() != h.ty || value.len() != h.len() {
            let expected = if h.shape().is_empty() { format!("a {} scalar", h.ty) } else { format!("{} with {} elements", h.ty, h.len()) };
            let got = if value.len() == 1 {
                format!("a {} value", value.var_type())
            } else {
                format!("{} {} values", value.len(), value.var_type())
            };
            return Err(SteerError::WrongValue { reference: h.reference.clone(), expected, got });
        }
        let whole = match h.elem {
            None => value.clone(),
            Some(k) => {
                let unit = self.units[h.unit].unit.as_mut();
                let mut w = read_whole(unit, h.vr, h.ty, h.whole_len).map_err(|e| self.unit_failure(h, "get", e))?;
                replace_element(&mut w, k, value);
                w
            }
        };
        let unit = self.units[h.unit].unit.as_mut();
        crate::unit::set_value(unit, h.vr, &whole).map_err(|e| self.unit_failure(h, "set", e))?;
        if let Some(off) = h.input_offset {
            match &whole {
                Value::F64(x) => put(&mut self.lanes.f64.inputs, off, x.clone()),
                Value::I64(x) => put(&mut self.lanes.i64.inputs, off, x.clone()),
                Value::Bool(x) => put(&mut self.lanes.bool.inputs, off, x.clone()),
                Value::Str(x) => put(&mut self.lanes.str.inputs, off, x.clone()),
                Value::Bytes(x) => put(&mut self.lanes.bytes.inputs, off, x.clone()),
            }
        }
        Ok(())
    }

    /// The value the master's exchange buffer holds for an event-driven input (what the
    /// next step will set), if the master writes this variable.
    pub fn pending_input(&self, h: &VarHandle) -> Option<Value> {
        let off = h.input_offset?;
        let n = h.whole_len;
        Some(match h.ty {
            VarType::F64 => Value::F64(take(&self.lanes.f64.inputs, off, n)),
            VarType::I64 => Value::I64(take(&self.lanes.i64.inputs, off, n)),
            VarType::Bool => Value::Bool(take(&self.lanes.bool.inputs, off, n)),
            VarType::Str => Value::Str(take(&self.lanes.str.inputs, off, n)),
            VarType::Bytes => Value::Bytes(take(&self.lanes.bytes.inputs, off, n)),
        })
    }

    /// Saves the whole system at the current communication point: every unit's state
    /// (into a fresh slot of each), the exchange buffers, the clock, the event position,
    /// the summary so far and the recorders' positions (buffered rows are flushed first).
    /// Fails, naming it, if a unit cannot save its state.
    pub fn save_system_state(&mut self) -> Result<SystemState, SteerError> {
        if let Some(s) = self.units.iter().find(|s| !s.caps.can_get_and_set_state) {
            return Err(SteerError::NoState { unit: s.name.clone() });
        }
        self.state_slots += 1;
        let slot = self.state_slots;
        for s in &mut self.units {
            s.unit.save_state(slot).map_err(|error| SteerError::State { unit: s.name.clone(), call: "save_state", error })?;
        }
        let mut recorders = Vec::with_capacity(self.recorders.len());
        for r in &mut self.recorders {
            recorders.push(r.mark().map_err(|source| SteerError::Recorder { file: r.path().display().to_string(), source })?);
        }
        let mut lanes = LanesSnapshot::default();
        self.lanes.save(&mut lanes);
        Ok(SystemState {
            owner: self.id,
            slot,
            now: self.now,
            stop: self.stop,
            next_event: self.next_event,
            lanes,
            reached: self.scratch.reached.clone(),
            variable_step: self.scratch.variable_step,
            magnitude: self.scratch.magnitude.clone(),
            summary: self.summary.clone(),
            recorders,
        })
    }

    /// Puts the system back to a state saved by [`Master::save_system_state`] of this
    /// master: units, buffers, clock, events, summary counts and recordings (cut back to
    /// their length at the save). The state stays valid and can be restored again.
    pub fn restore_system_state(&mut self, s: &SystemState) -> Result<(), SteerError> {
        if s.owner != self.id || s.recorders.len() != self.recorders.len() {
            return Err(SteerError::ForeignState { system: self.name.clone() });
        }
        for u in &mut self.units {
            u.unit.restore_state(s.slot).map_err(|error| SteerError::State { unit: u.name.clone(), call: "restore_state", error })?;
        }
        for (r, mark) in self.recorders.iter_mut().zip(&s.recorders) {
            r.rewind(mark).map_err(|source| SteerError::Recorder { file: r.path().display().to_string(), source })?;
        }
        self.lanes.restore(&s.lanes);
        self.now = s.now;
        self.stop = s.stop;
        self.next_event = s.next_event;
        self.scratch.reached.clone_from(&s.reached);
        self.scratch.variable_step = s.variable_step;
        self.scratch.magnitude.clone_from(&s.magnitude);
        self.scratch.terminate_requested = None;
        let (system, wall) = (self.summary.system.clone(), self.summary.wall_seconds);
        self.summary = s.summary.clone();
        self.summary.system = system;
        self.summary.wall_seconds = wall;
        Ok(())
    }
}
