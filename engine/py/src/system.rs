//! `mimic.System`: load a system file, run it, get the recordings as numpy arrays.

use crate::{RunError, SystemFileError, registry_with, results};
use mimic_cosim::{Master, system};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

static RUNS: AtomicU64 = AtomicU64::new(0);

/// A validated system, ready to run.
#[pyclass(module = "mimic._native")]
pub struct System {
    path: PathBuf,
    name: String,
    units: Vec<String>,
    algorithm: String,
    master: Mutex<Option<Master>>,
}

fn load_master(path: &Path) -> PyResult<Master> {
    let settings = mimic_transport::ZenohSettings::from_system_file(path).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    system::load(path, &registry_with(settings, mimic_transport::Role::Master)).map_err(|e| SystemFileError::new_err(e.to_string()))
}

#[pymethods]
impl System {
    /// Loads and validates a TOML system file; raises `SystemFileError` naming every problem.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let master = load_master(&path)?;
        Ok(System {
            name: master.name().to_string(),
            units: master.unit_names().iter().map(|s| s.to_string()).collect(),
            algorithm: master.algorithm().name().to_string(),
            path,
            master: Mutex::new(Some(master)),
        })
    }

    #[getter]
    fn name(&self) -> &str {
        &self.name
    }
    #[getter]
    fn units(&self) -> Vec<String> {
        self.units.clone()
    }
    #[getter]
    fn algorithm(&self) -> &str {
        &self.algorithm
    }

    /// Runs to the stop time. Recorders write under `out` (a fresh temporary directory by
    /// default). Returns `{"summary": {...}, "recordings": {file: {column: ndarray}}, "out": path}`.
    /// Raises `RunError` when a unit fails; the rows recorded until then stay on disk.
    #[pyo3(signature = (out=None, progress=false))]
    fn run<'py>(&self, py: Python<'py>, out: Option<PathBuf>, progress: bool) -> PyResult<Bound<'py, PyDict>> {
        let mut master = match self.master.lock().expect("not poisoned").take() {
            Some(m) => m,
            None => load_master(&self.path)?,
        };
        let out = out.unwrap_or_else(|| {
            std::env::temp_dir().join(format!("mimic-{}-{}-{}", self.name, std::process::id(), RUNS.fetch_add(1, Ordering::Relaxed)))
        });
        let result = py.detach(|| master.run(&out, progress));
        let summary = match result {
            Ok(s) => s,
            Err(e) => {
                return Err(RunError::new_err(format!("{e} (rows recorded so far are in {})", out.display())));
            }
        };
        let dict = PyDict::new(py);
        let s = PyDict::new(py);
        s.set_item("steps", summary.steps)?;
        s.set_item("rejected_steps", summary.rejected_steps)?;
        s.set_item("early_returns", summary.early_returns)?;
        s.set_item("end_time", summary.end_time.as_secs_f64())?;
        s.set_item("wall_seconds", summary.wall_seconds)?;
        s.set_item("real_time_factor", summary.real_time_factor)?;
        dict.set_item("summary", s)?;
        let recs = PyDict::new(py);
        for file in master.recorder_files() {
            let key = file.display().to_string();
            recs.set_item(key, results::read_recording(py, &out.join(file))?)?;
        }
        dict.set_item("recordings", recs)?;
        dict.set_item("out", out.display().to_string())?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        format!("System('{}', units={:?}, algorithm='{}')", self.name, self.units, self.algorithm)
    }
}
