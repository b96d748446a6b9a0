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
