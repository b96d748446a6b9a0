//! numpy <-> Rust buffer conversions shared by the bindings (`classify`, `lte`).
//!
//! Arguments are float64 numpy arrays checked for type, dimensionality and dtype with one
//! wording everywhere (`TypeError` for a non-array, `ValueError` for a wrong shape or dtype);
//! a C-contiguous array is read in place, any other layout is copied once into row-major
//! order. Results go back as new arrays that take over the Rust buffer (no copy).

use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// The data of a float64 array argument: borrowed when C-contiguous, else a row-major copy.
enum Data<'py> {
    Borrowed(PyReadonlyArrayDyn<'py, f64>),
    Owned(Vec<f64>),
}

/// A checked float64 array argument and its shape.
pub struct F64Array<'py> {
    data: Data<'py>,
    shape: Vec<usize>,
}

impl F64Array<'_> {
    /// The elements in row-major (C) order.
    pub fn as_slice(&self) -> &[f64] {
        match &self.data {
            Data::Borrowed(a) => a.as_slice().expect("checked C-contiguous"),
            Data::Owned(v) => v,
        }
    }

    /// The elements in row-major order as an owned buffer (one copy at most).
    pub fn into_vec(self) -> Vec<f64> {
        match self.data {
            Data::Borrowed(a) => a.as_slice().expect("checked C-contiguous").to_vec(),
            Data::Owned(v) => v,
        }
    }

    pub fn shape(&self) -> &[usize] {
        &self.shape
    }
}

/// Checks that `obj` (the argument `name`) is a float64 numpy array with `ndim` dimensions.
/// `layout` names the expected shape in messages, e.g. `"(n_points, dim)"`.
pub fn f64_array<'py>(obj: &Bound<'py, PyAny>, name: &str, ndim: usize, layout: &str) -> PyResult<F64Array<'py>> {
    let py = obj.py();
    let Ok(arr) = obj.cast::<PyUntypedArray>() else {
        let ty = obj.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
        return Err(PyTypeError::new_err(format!("{name}: expected a numpy.ndarray of dtype float64 and shape {layout}, got {ty}")));
    };
    if arr.ndim() != ndim {
        return Err(PyValueError::new_err(format!(
            "{name}: expected a {ndim}-D array of shape {layout}, got a {}-D array of shape {}",
            arr.ndim(),
            shape_str(arr.shape())
        )));
    }
    let dtype = arr.dtype();
    if !dtype.is_equiv_to(&numpy::dtype::<f64>(py)) {
        return Err(PyValueError::new_err(format!(
            "{name}: expected dtype float64, got {}; convert with numpy.asarray({name}, dtype=numpy.float64)",
            dtype.str()?
        )));
    }
    let shape = arr.shape().to_vec();
    let ro = arr.cast::<PyArrayDyn<f64>>()?.try_readonly().map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?;
    let data = if ro.is_c_contiguous() { Data::Borrowed(ro) } else { Data::Owned(ro.as_array().iter().copied().collect()) };
    Ok(F64Array { data, shape })
}

/// A shape as Python prints it: `(5,)`, `(2, 3, 4)`.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!("({})", shape.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(", ")),
    }
}

/// A row-major `(len / cols, cols)` buffer as a new array that owns it (no copy).
pub fn vec_to_2d<'py>(py: Python<'py>, data: Vec<f64>, cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = data.len().checked_div(cols).unwrap_or(0);
    data.into_pyarray(py).reshape([rows, cols])
}

/// A row-major `(len / cols, cols)` slice copied into a new array.
pub fn slice_to_2d<'py>(py: Python<'py>, data: &[f64], cols: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows = data.len().checked_div(cols).unwrap_or(0);
    PyArray1::from_slice(py, data).reshape([rows, cols])
}
