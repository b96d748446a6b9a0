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
    /// The system file (for an SSP archive: the one generated from it, removed on drop).
    path: PathBuf,
    generated: bool,
    name: String,
    units: Vec<String>,
    algorithm: String,
    master: Mutex<Option<Master>>,
}

fn load_master(path: &Path) -> PyResult<Master> {
    let settings = mimic_transport::ZenohSettings::from_system_file(path).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    system::load(path, &registry_with(settings, mimic_transport::Role::Master)).map_err(|e| SystemFileError::new_err(e.to_string()))
}

/// Translates an SSP archive into a system file in the temporary directory (every
/// component recorded); its warnings become Python warnings.
fn generate_from_ssp(py: Python<'_>, archive: &Path, opts: &mimic_fmi::ssp::SspOptions) -> PyResult<PathBuf> {
    let t = mimic_fmi::ssp::translate(archive, opts).map_err(|e| SystemFileError::new_err(e.to_string()))?;
    for w in &t.warnings {
        PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &std::ffi::CString::new(w.as_str()).unwrap_or_default(), 1)?;
    }
    let stem = archive.file_stem().and_then(|s| s.to_str()).unwrap_or("system");
    let path = std::env::temp_dir().join(format!("mimic-ssp-{stem}-{}-{}.toml", std::process::id(), RUNS.fetch_add(1, Ordering::Relaxed)));
    std::fs::write(&path, t.toml).map_err(|e| SystemFileError::new_err(format!("{}: {e}", path.display())))?;
    Ok(path)
}

impl Drop for System {
    fn drop(&mut self) {
        if self.generated {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[pymethods]
impl System {
    /// Loads and validates a TOML system file, or an SSP archive (`.ssp`, translated as by
    /// `mimic run x.ssp`; `step`, `algorithm`, `stop` as the command line's flags); raises
    /// `SystemFileError` naming every problem.
    #[staticmethod]
    #[pyo3(signature = (path, step=None, algorithm=None, stop=None))]
    fn load(py: Python<'_>, path: PathBuf, step: Option<Bound<'_, PyAny>>, algorithm: Option<String>, stop: Option<Bound<'_, PyAny>>) -> PyResult<Self> {
        let text = |v: Option<Bound<'_, PyAny>>| v.map(|v| v.str().map(|s| s.to_string())).transpose();
        let (step, stop) = (text(step)?, text(stop)?);
        let is_ssp = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        let path = if is_ssp {
            let opts = mimic_fmi::ssp::SspOptions { step, algorithm, stop, name: None, record_all: true };
            generate_from_ssp(py, &path, &opts)?
        } else if step.is_some() || algorithm.is_some() || stop.is_some() {
            return Err(pyo3::exceptions::PyValueError::new_err("step, algorithm and stop apply to SSP archives (.ssp); a system file says them in [system]"));
        } else {
            path
        };
        let master = match load_master(&path) {
            Ok(m) => m,
            Err(e) => {
                if is_ssp {
                    let _ = std::fs::remove_file(&path);
                }
                return Err(e);
            }
        };
        Ok(System {
            generated: is_ssp,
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
