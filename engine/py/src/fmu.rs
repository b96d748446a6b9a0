//! `mimic.fmu.inspect(path)`: what mimic sees in a third-party FMU, as plain Python data.

use crate::SystemFileError;
use mimic_cosim::Value;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

fn value<'py>(py: Python<'py>, v: &Value, scalar: bool) -> PyResult<Bound<'py, PyAny>> {
    macro_rules! out {
        ($x:expr) => {
            if scalar && $x.len() == 1 { $x[0].clone().into_pyobject(py)?.into_any() } else { $x.clone().into_pyobject(py)?.into_any() }
        };
    }
    Ok(match v {
        Value::F64(x) => out!(x),
        Value::I64(x) => out!(x),
        Value::Bool(x) => {
            if scalar && x.len() == 1 {
                pyo3::types::PyBool::new(py, x[0]).to_owned().into_any()
            } else {
                x.clone().into_pyobject(py)?.into_any()
            }
        }
        Value::Str(x) => out!(x),
        Value::Bytes(x) => {
            let items: Vec<Bound<'py, pyo3::types::PyBytes>> = x.iter().map(|b| pyo3::types::PyBytes::new(py, b)).collect();
            if scalar && items.len() == 1 { items[0].clone().into_any() } else { items.into_pyobject(py)?.into_any() }
        }
    })
}

/// The FMU's version, capabilities, default experiment and variables (each with mimic's
/// value reference, the FMU's own, its FMI type, causality, variability, start, unit and
/// array dimensions). Loads no code.
#[pyfunction]
pub fn fmu_inspect<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let (model, desc) = mimic_fmi::Fmu::inspect(&path).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    let d = PyDict::new(py);
    d.set_item("fmi_version", model.version.to_string())?;
    d.set_item("model_name", &model.model_name)?;
    d.set_item("description", &model.description)?;
    d.set_item("model_identifier", &model.cosim.model_identifier)?;
    d.set_item("instantiation_token", &model.token)?;
    d.set_item("generation_tool", &model.generation_tool)?;
    let caps = PyDict::new(py);
    caps.set_item("can_get_and_set_state", model.cosim.can_get_and_set_state)?;
    caps.set_item("can_serialize_state", model.cosim.can_serialize_state)?;
    caps.set_item("can_handle_variable_step_size", model.cosim.can_handle_variable_step_size)?;
    caps.set_item("can_return_early", model.cosim.can_return_early)?;
    d.set_item("capabilities", caps)?;
    let de = PyDict::new(py);
    de.set_item("start", model.default_experiment.start)?;
    de.set_item("stop", model.default_experiment.stop)?;
    de.set_item("step", model.default_experiment.step)?;
    de.set_item("tolerance", model.default_experiment.tolerance)?;
    d.set_item("default_experiment", de)?;
    let vars = pyo3::types::PyList::empty(py);
    for (v, m) in model.variables.iter().zip(&desc.variables) {
        let e = PyDict::new(py);
        e.set_item("name", &v.name)?;
        e.set_item("vr", m.vr.0)?;
        e.set_item("fmu_vr", v.vr)?;
        e.set_item("type", v.ty.name())?;
        e.set_item("lane", m.ty.to_string())?;
        e.set_item("causality", v.causality.fmi_name())?;
        e.set_item("variability", v.variability.fmi_name())?;
        e.set_item("initial", v.initial.map(|i| i.fmi_name()))?;
        e.set_item("dims", v.dims.clone())?;
        match &v.start {
            Some(s) => e.set_item("start", value(py, s, v.dims.is_empty())?)?,
            None => e.set_item("start", py.None())?,
        }
        e.set_item("unit", &v.unit)?;
        e.set_item("description", &v.description)?;
        vars.append(e)?;
    }
    d.set_item("variables", vars)?;
    Ok(d)
}

/// Exports a unit kind with parameters as an FMI 3.0 Co-Simulation FMU at `path`; returns
/// the modelIdentifier. `library` is `libmimic_fmu.so` (the FMU's binary).
#[pyfunction]
#[pyo3(signature = (kind, path, library, params))]
pub fn fmu_export(kind: &str, path: PathBuf, library: PathBuf, params: &Bound<'_, PyDict>) -> PyResult<String> {
    let mut parameters = std::collections::BTreeMap::new();
    for (k, v) in params.iter() {
        let key: String = k.extract()?;
        let value = crate::convert::py_to_param(&key, &v)?;
        parameters.insert(key, value);
    }
    let export =
        mimic_fmu::Export { kind: kind.to_string(), parameters, base_dir: std::env::current_dir().unwrap_or_default(), library, out: path };
    mimic_fmu::export(&export).map(|e| e.model_identifier).map_err(SystemFileError::new_err)
}
