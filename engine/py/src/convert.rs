//! Conversions between Python objects and mimic parameter values.

use mimic_cosim::ParamValue;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// A system-file parameter as a Python object (bool, int, float, str, list).
pub fn param_to_py<'py>(py: Python<'py>, v: &ParamValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        ParamValue::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        ParamValue::Int(i) => i.into_pyobject(py)?.into_any(),
        ParamValue::Float(x) => x.into_pyobject(py)?.into_any(),
        ParamValue::Str(s) => s.into_pyobject(py)?.into_any(),
        ParamValue::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(param_to_py(py, item)?)?;
            }
            list.into_any()
        }
    })
}

/// All parameters except those in `skip`, as keyword arguments.
pub fn params_to_kwargs<'py>(
    py: Python<'py>,
    params: &std::collections::BTreeMap<String, ParamValue>,
    skip: &[&str],
) -> PyResult<Bound<'py, PyDict>> {
    let kw = PyDict::new(py);
    for (k, v) in params {
        if !skip.contains(&k.as_str()) {
            kw.set_item(k, param_to_py(py, v)?)?;
        }
    }
    Ok(kw)
}

/// A Python value as a unit parameter: bool, int, float, str, or a list/tuple of those
/// (numpy arrays through `.tolist()`). Anything else is a `TypeError` naming the key.
pub fn py_to_param(key: &str, v: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    if let Ok(b) = v.cast::<pyo3::types::PyBool>() {
        return Ok(ParamValue::Bool(b.is_true()));
    }
    if v.is_instance_of::<pyo3::types::PyInt>() {
        return Ok(ParamValue::Int(v.extract::<i64>()?));
    }
    if v.is_instance_of::<pyo3::types::PyFloat>() {
        return Ok(ParamValue::Float(v.extract::<f64>()?));
    }
    if v.is_instance_of::<pyo3::types::PyString>() {
        return Ok(ParamValue::Str(v.extract::<String>()?));
    }
    if v.hasattr("tolist")? && !v.is_instance_of::<PyList>() {
        return py_to_param(key, &v.call_method0("tolist")?);
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<pyo3::types::PyTuple>() {
        let items: Vec<ParamValue> = v.try_iter()?.map(|item| py_to_param(key, &item?)).collect::<PyResult<_>>()?;
        return Ok(ParamValue::Array(items));
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "parameter '{key}': {} is not a bool, int, float, str or list of those",
        v.get_type().name()?
    )))
}

/// A Python value as TOML for a system document: what [`py_to_param`] accepts, plus dicts
/// (as tables, for `zenoh = {...}`). `None` is refused: TOML has no null.
pub fn py_to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, item) in d.iter() {
            let k: String = k.extract()?;
            t.insert(k.clone(), py_to_toml(&format!("{key}.{k}"), &item)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_none() {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!("'{key}': None is not a value (leave the argument out instead)")));
    }
    Ok(param_to_toml(py_to_param(key, v)?))
}

fn param_to_toml(p: ParamValue) -> toml::Value {
    match p {
        ParamValue::Bool(b) => toml::Value::Boolean(b),
        ParamValue::Int(i) => toml::Value::Integer(i),
        ParamValue::Float(x) => toml::Value::Float(x),
        ParamValue::Str(s) => toml::Value::String(s),
        ParamValue::Array(items) => toml::Value::Array(items.into_iter().map(param_to_toml).collect()),
    }
}
