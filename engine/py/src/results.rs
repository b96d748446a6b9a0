//! Recorded CSV files back as numpy arrays: `{"time": array, "mass.x": array, ...}`.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::path::Path;

/// Reads a recorder file. Column names drop the `[unit]` suffix; numeric columns become
/// float64 arrays, others lists of strings.
pub fn read_recording<'py>(py: Python<'py>, path: &Path) -> PyResult<Bound<'py, PyDict>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| crate::RunError::new_err(format!("cannot read the recording {}: {e}", path.display())))?;
    let mut lines = text.lines();
    let header: Vec<String> =
        lines.next().unwrap_or_default().split(',').map(|h| h.split(" [").next().unwrap_or(h).trim_matches('"').to_string()).collect();
    let mut columns: Vec<Vec<&str>> = vec![Vec::new(); header.len()];
    for line in lines {
        for (c, field) in line.split(',').enumerate().take(header.len()) {
            columns[c].push(field);
        }
    }
    let out = PyDict::new(py);
    for (name, col) in header.iter().zip(columns) {
        let numbers: Result<Vec<f64>, _> = col.iter().map(|s| s.parse::<f64>()).collect();
        let key = if name == "time" { "time" } else { name.as_str() };
        match numbers {
            Ok(v) => out.set_item(key, PyArray1::from_vec(py, v))?,
            Err(_) => out.set_item(key, PyList::new(py, col)?)?,
        }
    }
    Ok(out)
}
