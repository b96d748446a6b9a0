//! Serving Python units over Zenoh with the Rust transport (one codec, one protocol).

use crate::py_unit::PyUnit;
use crate::{MimicError, SystemFileError, registry_with};
use mimic_transport::{DEFAULT_ENDPOINT, Role, ZenohSettings};
use mimic_wire::keys::UnitKeys;
use pyo3::prelude::*;
use std::path::PathBuf;

fn transport_err(e: impl std::fmt::Display) -> PyErr {
    MimicError::new_err(e.to_string())
}

/// `mimic.serve(unit, system, name, endpoint=None)`: serves a `mimic.Unit` object as unit
/// `name` of system `system` until the master terminates it. The session connects to
/// `endpoint` (default: the embedded peer endpoint on loopback).
#[pyfunction]
#[pyo3(signature = (unit, system, name, endpoint=None))]
pub fn serve(py: Python<'_>, unit: Bound<'_, PyAny>, system: &str, name: &str, endpoint: Option<String>) -> PyResult<()> {
    let class: String = unit.get_type().name()?.extract()?;
    let instance = PyUnit::wrap(unit, &class).map_err(|e| SystemFileError::new_err(format!("{class}.{e}")))?;
    let settings = ZenohSettings { endpoint: endpoint.unwrap_or_else(|| DEFAULT_ENDPOINT.into()), ..Default::default() };
    let keys = UnitKeys::new(system, name).map_err(transport_err)?;
    // The GIL is released while connecting too: the master may be this interpreter.
    let instance: Box<dyn mimic_cosim::Unit> = Box::new(instance);
    py.detach(|| mimic_transport::open(&settings, Role::Server).and_then(|session| mimic_transport::serve(&session, &keys, instance)))
        .map_err(transport_err)?;
    Ok(())
}

/// Serves unit `unit` of the system file at `path` (its own kind and parameters; Python
/// units in-process), with the file's Zenoh settings: for run `run` only when given (a
/// child its master started), else for the first master that claims it. Used by
/// `python -m mimic_adapters`.
#[pyfunction]
#[pyo3(signature = (path, unit, run=None))]
pub fn serve_system_unit(py: Python<'_>, path: PathBuf, unit: &str, run: Option<String>) -> PyResult<()> {
    let settings = ZenohSettings::from_system_file(&path).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    let registry = registry_with(settings.clone(), Role::Server);
    let (system, instance) =
        mimic_cosim::system::instantiate_unit(&path, &registry, unit).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    let keys = UnitKeys::new(&system, unit)
        .and_then(|k| match &run {
            Some(r) => k.for_run(r),
            None => Ok(k),
        })
        .map_err(transport_err)?;
    // The GIL is released while connecting too: the master may be this interpreter.
    py.detach(|| mimic_transport::open(&settings, Role::Server).and_then(|session| mimic_transport::serve(&session, &keys, instance)))
        .map_err(transport_err)?;
    Ok(())
}
