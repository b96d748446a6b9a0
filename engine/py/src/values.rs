//! Variable values between Python and the master: a scalar as `float`/`int`/`bool`/`str`/
//! `bytes`, an array variable as a numpy array of its shape (a list for strings and bytes).

use mimic_cosim::steering::VarHandle;
use mimic_cosim::{Value, VarType};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyFloat, PyInt, PyList, PyString};

/// A value read from a variable, as Python sees it.
pub fn to_py<'py>(py: Python<'py>, h: &VarHandle, v: Value) -> PyResult<Bound<'py, PyAny>> {
    let shape = h.shape().to_vec();
    if shape.is_empty() {
        return Ok(match v {
            Value::F64(x) => PyFloat::new(py, x[0]).into_any(),
            Value::I64(x) => x[0].into_pyobject(py)?.into_any(),
            Value::Bool(x) => PyBool::new(py, x[0]).to_owned().into_any(),
            Value::Str(x) => PyString::new(py, &x[0]).into_any(),
            Value::Bytes(x) => PyBytes::new(py, &x[0]).into_any(),
        });
    }
    Ok(match v {
        Value::F64(x) => PyArray1::from_vec(py, x).reshape(shape)?.into_any(),
        Value::I64(x) => PyArray1::from_vec(py, x).reshape(shape)?.into_any(),
        Value::Bool(x) => PyArray1::from_vec(py, x).reshape(shape)?.into_any(),
        Value::Str(x) => PyList::new(py, x)?.into_any(),
        Value::Bytes(x) => PyList::new(py, x.iter().map(|b| PyBytes::new(py, b)))?.into_any(),
    })
}

/// What a Python value is, in a message: "bool", "str", "list of 3 float", ...
fn describe(v: &Bound<'_, PyAny>) -> String {
    v.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "an unknown object".into())
}

/// The elements of a Python scalar or sequence (numpy arrays flattened), each checked by `one`.
fn elements<T>(v: &Bound<'_, PyAny>, one: &dyn Fn(&Bound<'_, PyAny>) -> Option<T>) -> Option<Vec<T>> {
    if let Some(x) = one(v) {
        return Some(vec![x]);
    }
    if v.is_instance_of::<PyString>() || v.is_instance_of::<PyBytes>() {
        return None;
    }
    let flat = if v.hasattr("ravel").unwrap_or(false) { v.call_method0("ravel").ok()? } else { v.clone() };
    let mut out = Vec::new();
    for item in flat.try_iter().ok()? {
        out.push(one(&item.ok()?)?);
    }
    Some(out)
}

fn as_f64(v: &Bound<'_, PyAny>) -> Option<f64> {
    // bool is an int in Python; a boolean is not a number here.
    if v.is_instance_of::<PyBool>() || v.get_type().name().is_ok_and(|n| n == "bool_") {
        return None;
    }
    if v.is_instance_of::<PyFloat>()
        || v.is_instance_of::<PyInt>()
        || v.hasattr("__float__").unwrap_or(false) && !v.hasattr("__len__").unwrap_or(true)
    {
        return v.extract::<f64>().ok();
    }
    None
}

fn as_i64(v: &Bound<'_, PyAny>) -> Option<i64> {
    if v.is_instance_of::<PyBool>() || v.is_instance_of::<PyFloat>() {
        return None;
    }
    if v.is_instance_of::<PyInt>() || v.hasattr("__index__").unwrap_or(false) {
        return v.extract::<i64>().ok();
    }
    None
}

fn as_bool(v: &Bound<'_, PyAny>) -> Option<bool> {
    if v.is_instance_of::<PyBool>() || v.get_type().name().is_ok_and(|n| n == "bool_") {
        return v.is_truthy().ok();
    }
    None
}

/// A Python value for the variable of `h`, or a message saying what was expected.
pub fn from_py(h: &VarHandle, v: &Bound<'_, PyAny>) -> Result<Value, String> {
    let converted = match h.ty {
        VarType::F64 => elements(v, &as_f64).map(Value::F64),
        VarType::I64 => elements(v, &as_i64).map(Value::I64),
        VarType::Bool => elements(v, &as_bool).map(Value::Bool),
        VarType::Str => elements(v, &|x: &Bound<'_, PyAny>| x.extract::<String>().ok()).map(Value::Str),
        VarType::Bytes => elements(v, &|x: &Bound<'_, PyAny>| x.cast::<PyBytes>().ok().map(|b| b.as_bytes().to_vec())).map(Value::Bytes),
    };
    let expected = if h.shape().is_empty() { format!("a {} scalar", h.ty) } else { format!("{} with {} elements", h.ty, h.len()) };
    match converted {
        Some(value) if value.len() == h.len() => Ok(value),
        Some(value) => Err(format!("'{}' is {expected}; got {} elements", h.reference, value.len())),
        None => Err(format!("'{}' is {expected}; got {}", h.reference, describe(v))),
    }
}
