//! The `fmu` unit kind: `kind = "fmu"`, `fmu = "models/plant.fmu"` (relative to the
//! system file), optional `instance` (the FMU's instance name; default: the unit's
//! name), `debug_logging`, and start values by variable name, in `parameters` or beside
//! them: `parameters = { k = 2.0, "x0" = 1.0 }`.

use crate::fmu::Fmu;
use crate::model::FmuVariable;
use mimic_cosim::{
    Causality, FactoryError, Initial, ParamError, ParamValue, Params, Registry, Unit, UnitContext, Value, ValueRef, VarType, Variability,
};

/// Keys of an `fmu` unit that are not FMU variables.
pub const RESERVED: [&str; 3] = ["fmu", "instance", "debug_logging"];

/// Registers `fmu`.
pub fn register(r: &mut Registry) {
    r.register_with_setup("fmu", "a third-party FMI 2.0 / 3.0 Co-Simulation FMU: fmu = \"path.fmu\", start values by variable name", build);
}

fn build(ctx: &UnitContext, p: &Params) -> Result<Box<dyn Unit>, FactoryError> {
    let path = p
        .path("fmu")?
        .ok_or(ParamError::Missing { key: "fmu".into(), what: "the path of the .fmu archive, relative to the system file" })?;
    let instance = p.str_or("instance", &ctx.name)?;
    let debug = p.bool_or("debug_logging", false)?;
    let fmu = Fmu::open(&path).map_err(|e| FactoryError::setup("cannot load the FMU", e))?;
    let starts = starts(&fmu, p)?;
    Ok(fmu.instantiate(&instance, starts, debug))
}

/// Whether a start value may be given to `v` (FMI: variability not constant and `initial`
/// exact or approx, which parameters and inputs have by default).
fn settable(v: &FmuVariable) -> bool {
    if v.variability == Variability::Constant {
        return false;
    }
    match v.initial {
        Some(Initial::Exact) | Some(Initial::Approx) => true,
        Some(Initial::Calculated) => false,
        None => matches!(v.causality, Causality::Parameter | Causality::StructuralParameter | Causality::Input),
    }
}

fn starts(fmu: &Fmu, p: &Params) -> Result<Vec<(ValueRef, Value)>, ParamError> {
    let mut out = Vec::new();
    for (key, value) in p.all() {
        if RESERVED.contains(&key.as_str()) || key == "remote" {
            continue;
        }
        let Some(i) = fmu.model.variables.iter().position(|v| &v.name == key) else {
            let accepted: Vec<&str> = fmu.model.variables.iter().filter(|v| settable(v)).map(|v| v.name.as_str()).collect();
            return Err(ParamError::Unknown {
                key: key.clone(),
                accepted: format!(
                    "{} (the variables of {} that take a start value) and {}",
                    accepted.join(", "),
                    fmu.extracted.archive.display(),
                    RESERVED.join(", ")
                ),
            });
        };
        let v = &fmu.model.variables[i];
        if !settable(v) {
            return Err(ParamError::Invalid {
                key: key.clone(),
                value: format!("{value:?}"),
                reason: format!(
                    "'{}' is a {} {} variable; FMI allows start values only where initial is exact or approx",
                    v.name,
                    v.variability.fmi_name(),
                    v.causality.fmi_name()
                ),
            });
        }
        out.push((ValueRef(i as u32), value_for(key, v, value)?));
    }
    // An input whose FMU start value does not fit mimic's lane needs one from the system.
    for (i, v) in fmu.model.variables.iter().enumerate() {
        if v.causality == Causality::Input && v.start.is_none() && v.start_text.is_some() && !out.iter().any(|(vr, _)| vr.0 as usize == i) {
            return Err(ParamError::Invalid {
                key: v.name.clone(),
                value: v.start_text.clone().unwrap_or_default(),
                reason: format!(
                    "the FMU's start value of input '{}' ({}) lies beyond mimic's integer lane (i64, at most {}); give '{}' a start value in parameters, or connect it",
                    v.name,
                    v.ty.name(),
                    i64::MAX,
                    v.name
                ),
            });
        }
    }
    Ok(out)
}

/// Converts a TOML value to the variable's lane, checking count, type and range.
pub fn value_for(key: &str, v: &FmuVariable, value: &ParamValue) -> Result<Value, ParamError> {
    let items: Vec<&ParamValue> = match value {
        ParamValue::Array(a) => a.iter().collect(),
        one => vec![one],
    };
    if items.len() != v.len() {
        return Err(ParamError::Invalid {
            key: key.into(),
            value: format!("{value:?}"),
            reason: format!("'{}' has {} element(s), the value gives {}", v.name, v.len(), items.len()),
        });
    }
    let wrong = |expected: &'static str, got: &ParamValue| ParamError::WrongType {
        key: key.into(),
        expected,
        got: match got {
            ParamValue::Bool(_) => "a boolean",
            ParamValue::Int(_) => "an integer",
            ParamValue::Float(_) => "a float",
            ParamValue::Str(_) => "a string",
            ParamValue::Array(_) => "an array",
        },
    };
    Ok(match v.ty.lane() {
        VarType::F64 => Value::F64(
            items
                .iter()
                .map(|x| match x {
                    ParamValue::Float(f) => Ok(*f),
                    ParamValue::Int(i) => Ok(*i as f64),
                    o => Err(wrong("a number", o)),
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::I64 => Value::I64(
            items
                .iter()
                .map(|x| match x {
                    ParamValue::Int(i) => {
                        crate::unit::check_int(&v.name, v.ty, *i).map_err(|e| ParamError::Invalid {
                            key: key.into(),
                            value: i.to_string(),
                            reason: e.to_string(),
                        })?;
                        Ok(*i)
                    }
                    o => Err(wrong("an integer", o)),
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::Bool => Value::Bool(
            items
                .iter()
                .map(|x| match x {
                    ParamValue::Bool(b) => Ok(*b),
                    o => Err(wrong("a boolean", o)),
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::Str => Value::Str(
            items
                .iter()
                .map(|x| match x {
                    ParamValue::Str(s) => Ok(s.clone()),
                    o => Err(wrong("a string", o)),
                })
                .collect::<Result<_, _>>()?,
        ),
        VarType::Bytes => Value::Bytes(
            items
                .iter()
                .map(|x| match x {
                    ParamValue::Str(s) => crate::model::parse_hex(s).ok_or_else(|| ParamError::Invalid {
                        key: key.into(),
                        value: s.clone(),
                        reason: "binary values are written as hex text, e.g. \"0a0b\"".into(),
                    }),
                    o => Err(wrong("a hex string", o)),
                })
                .collect::<Result<_, _>>()?,
        ),
    })
}
