//! The `mimic._native` extension module. The public Python API is `python/mimic/`.

mod classify;
mod convert;
mod fmu;
mod lte;
mod mesh;
mod numpy_util;
mod py_unit;
mod results;
mod serve;
mod sim;
mod system;
mod system_doc;
mod values;

use pyo3::prelude::*;

/// The module's Rust allocations (trajectory copies, solver bands, the arrays handed to numpy)
/// come from mimalloc, which keeps freed pages for reuse. With the system allocator a batch
/// solve at n = 1e5 faulted its ~1400 pages in afresh on every call (glibc trims the freed top
/// of the heap): a quarter of `mimic.lte.deform`'s time in `perf`. Python's and numpy's own
/// allocations are untouched. (polars' extension module makes the same choice.)
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

pyo3::create_exception!(_native, MimicError, pyo3::exceptions::PyException, "Root of every mimic error.");
pyo3::create_exception!(_native, SystemFileError, MimicError, "A system file that cannot be read, parsed or validated.");
pyo3::create_exception!(_native, RunError, MimicError, "A run that stopped before its stop time (a unit failed).");
pyo3::create_exception!(
    _native,
    SimulationError,
    MimicError,
    "A call on a running simulation that cannot be honoured (an unknown variable, a value FMI does not let a master set, stepping after the end)."
);

/// The registry the Python module uses: the built-in units, `kind = "python"` (in-process)
/// and remote units over a Zenoh session opened on first use.
pub(crate) fn registry_with(settings: mimic_transport::ZenohSettings, role: mimic_transport::Role) -> mimic_cosim::Registry {
    registry_for(settings, role, None)
}

/// As [`registry_with`], with the Python objects a system built in code hands to its units.
pub(crate) fn registry_for(
    settings: mimic_transport::ZenohSettings,
    role: mimic_transport::Role,
    objects: Option<py_unit::Objects>,
) -> mimic_cosim::Registry {
    let mut r = mimic_cosim::Registry::with_reference_units();
    py_unit::register(&mut r, objects);
    mimic_units::register(&mut r);
    mimic_experiments::register(&mut r);
    mimic_fmi::register(&mut r);
    mimic_transport::register(&mut r, mimic_transport::LazySession::new(settings, role));
    r
}

pub(crate) fn registry() -> mimic_cosim::Registry {
    registry_with(Default::default(), mimic_transport::Role::Master)
}

/// FMI 3.0 modelDescription.xml of a unit kind (default parameters).
#[pyfunction]
fn describe(kind: &str) -> PyResult<String> {
    let registry = registry();
    let k = registry
        .get(kind)
        .ok_or_else(|| SystemFileError::new_err(format!("unknown unit kind '{kind}'; known kinds: {}", registry.names().join(", "))))?;
    let params = mimic_cosim::Params::default();
    let ctx = mimic_cosim::UnitContext { system: "describe".into(), name: kind.into(), system_file: None };
    let unit = (k.factory)(&ctx, &params).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    Ok(mimic_cosim::xml::model_description_xml(unit.description()))
}

/// The unit kinds known to this build, with one-line summaries.
#[pyfunction]
fn kinds() -> Vec<(String, String)> {
    registry().kinds().map(|k| (k.name.clone(), k.summary.clone())).collect()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<system::System>()?;
    m.add_class::<sim::Simulation>()?;
    m.add_class::<sim::SavedState>()?;
    m.add_function(wrap_pyfunction!(describe, m)?)?;
    m.add_function(wrap_pyfunction!(kinds, m)?)?;
    m.add_function(wrap_pyfunction!(fmu::fmu_inspect, m)?)?;
    m.add_function(wrap_pyfunction!(fmu::fmu_export, m)?)?;
    m.add_function(wrap_pyfunction!(serve::serve, m)?)?;
    m.add_function(wrap_pyfunction!(serve::serve_system_unit, m)?)?;
    m.add("MimicError", m.py().get_type::<MimicError>())?;
    m.add("SystemFileError", m.py().get_type::<SystemFileError>())?;
    m.add("RunError", m.py().get_type::<RunError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    classify::register(m)?;
    lte::register(m)?;
    mesh::register(m)?;
    Ok(())
}
