//! FMUs as mimic units: the description mimic sees, the mapping from mimic's dense value
//! references to the FMU's own, and the two instance kinds (FMI 2.0 and 3.0).

pub mod fmi2;
pub mod fmi3;
mod states;

use crate::model::{FmiType, FmuModel, FmuVariable};
use mimic_cosim::{Capabilities, Causality, ModelDescription, Time, UnitError, UnitResult, ValueRef, VarType, Variable};
use std::ops::Range;

/// Where one mimic variable lives in the FMU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VarMap {
    pub fmu_vr: u32,
    pub ty: FmiType,
    pub len: usize,
}

/// The description mimic shows for an FMU (variables in file order, dense value
/// references) and the map back to the FMU's value references.
pub fn describe(model: &FmuModel) -> (ModelDescription, Vec<VarMap>) {
    let variables: Vec<Variable> = model.variables.iter().enumerate().map(|(i, v)| variable(i, v)).collect();
    let map = model.variables.iter().map(|v| VarMap { fmu_vr: v.vr, ty: v.ty, len: v.len() }).collect();
    let desc = ModelDescription {
        model_name: model.model_name.clone(),
        description: model.description.clone(),
        instantiation_token: model.token.clone(),
        capabilities: Capabilities {
            can_get_and_set_state: model.cosim.can_get_and_set_state,
            can_serialize_state: model.cosim.can_serialize_state && model.cosim.can_get_and_set_state,
            can_handle_variable_step_size: model.cosim.can_handle_variable_step_size,
            can_return_early: model.cosim.can_return_early,
        },
        variables,
        default_step_ns: model.default_experiment.step.and_then(|s| mimic_cosim::time::nanos_from_secs(s).ok()),
    };
    (desc, map)
}

fn variable(i: usize, v: &FmuVariable) -> Variable {
    Variable {
        name: v.name.clone(),
        vr: ValueRef(i as u32),
        ty: v.ty.lane(),
        dims: v.dims.clone(),
        causality: v.causality,
        variability: v.variability,
        initial: v.initial,
        start: v.start.clone(),
        unit: v.unit.clone(),
        min: v.min,
        max: v.max,
        description: v.description.clone(),
        depends_on: if v.causality == Causality::Output { v.depends_on.iter().map(|&j| ValueRef(j as u32)).collect() } else { Vec::new() },
    }
}

/// FMI time (seconds) from mimic time (integer nanoseconds): `ns / 1e9`, correctly
/// rounded, so a step of `"10ms"` is exactly the double nearest 0.01, as a user writes it.
#[inline]
pub fn secs(ns: u64) -> f64 {
    ns as f64 / 1e9
}

/// mimic time from FMI seconds (nearest nanosecond).
#[inline]
pub fn time_of(secs: f64) -> Time {
    Time((secs * 1e9).round().max(0.0) as u64)
}

/// Walks `vrs` in runs of consecutive variables with the same FMI type, filling
/// `scratch` with the FMU's value references of the run and calling `f(type, run,
/// element range)`. Checks each reference against the lane and the element count against
/// `n_values`.
pub(crate) fn for_runs(
    map: &[VarMap],
    lane: VarType,
    vrs: &[ValueRef],
    n_values: usize,
    what: &'static str,
    scratch: &mut Vec<u32>,
    mut f: impl FnMut(FmiType, &[u32], Range<usize>) -> UnitResult<()>,
) -> UnitResult<()> {
    let lookup = |vr: ValueRef| -> UnitResult<VarMap> {
        match map.get(vr.0 as usize) {
            Some(m) if m.ty.lane() == lane => Ok(*m),
            _ => Err(UnitError::UnknownValueReference { vr, ty: lane }),
        }
    };
    let total: usize = vrs.iter().map(|&vr| lookup(vr).map(|m| m.len)).sum::<UnitResult<usize>>()?;
    if total != n_values {
        return Err(UnitError::WrongLength { what, expected: total, got: n_values });
    }
    let mut i = 0;
    let mut offset = 0;
    while i < vrs.len() {
        let ty = lookup(vrs[i])?.ty;
        scratch.clear();
        let mut n = 0;
        while i < vrs.len() {
            let m = lookup(vrs[i])?;
            if m.ty != ty {
                break;
            }
            scratch.push(m.fmu_vr);
            n += m.len;
            i += 1;
        }
        f(ty, scratch, offset..offset + n)?;
        offset += n;
    }
    Ok(())
}

/// The lifecycle of an instance, for refusing calls out of order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Phase {
    /// Built, not yet instantiated (instantiation waits for `enter_initialization`, which
    /// tells whether early return is allowed).
    Created,
    Initializing,
    Stepping,
    Terminated,
    /// The FMU returned Fatal: no further call may reach it (FMI 2.0 / 3.0, 2.1.3).
    Fatal,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Created => "not initialized",
            Phase::Initializing => "initializing",
            Phase::Stepping => "stepping",
            Phase::Terminated => "terminated",
            Phase::Fatal => "failed fatally",
        }
    }
}

/// An FMI status as a result, the same in FMI 2.0 and 3.0 (OK 0, Warning 1, Discard 2,
/// Error 3, Fatal 4; FMI 2.0's Pending 5): OK and Discard pass (Discard is the step's to
/// handle); Warning is logged with the FMU's message and passes; Error and Fatal carry the
/// FMU's last log message, and Fatal closes the instance for good (`phase`).
pub(crate) fn check_status(sink: &crate::log::LogSink, phase: &mut Phase, call: &'static str, status: i32) -> UnitResult<i32> {
    let last = || sink.take_last().unwrap_or_else(|| "no message from the FMU".into());
    match status {
        0 | 2 => Ok(status),
        1 => {
            if let Some(m) = sink.take_last() {
                tracing::warn!(target: "mimic::fmu", "{}: {call} returned Warning: {m}", sink.instance);
            }
            Ok(status)
        }
        4 => {
            *phase = Phase::Fatal;
            Err(UnitError::Fatal(format!("{call} returned Fatal: {}", last())))
        }
        3 => Err(UnitError::Failed(format!("{call} returned Error: {}", last()))),
        5 => Err(UnitError::Failed(format!("{call} returned Pending (asynchronous doStep is not supported): {}", last()))),
        other => Err(UnitError::Failed(format!("{call} returned status {other}: {}", last()))),
    }
}

/// Refuses a call unless the instance is initializing or stepping.
pub(crate) fn check_live(phase: Phase, call: &str) -> UnitResult<()> {
    match phase {
        Phase::Initializing | Phase::Stepping => Ok(()),
        p => Err(UnitError::InvalidState(format!("{call} while the FMU instance is {}", p.name()))),
    }
}

/// Like [`check_live`], and also after `fmi3Terminate` / `fmi2Terminate`: FMI allows the
/// getters in the Terminated state (FMI 3.0 Sec. 4.2.4, FMI 2.0 Sec. 4.2.4), so a master can
/// read the final values.
pub(crate) fn check_readable(phase: Phase, call: &str) -> UnitResult<()> {
    match phase {
        Phase::Terminated => Ok(()),
        p => check_live(p, call),
    }
}

/// Checks that an integer from the i64 lane fits the FMU's type.
#[inline]
pub fn check_int(name: &str, ty: FmiType, x: i64) -> UnitResult<()> {
    let (lo, hi) = ty.int_range().expect("integer type");
    let w = x as i128;
    if w < lo || w > hi {
        return Err(UnitError::Failed(format!("variable '{name}': {x} is outside the range of {}", ty.name())));
    }
    Ok(())
}
