//! `mimic.System`: a system loaded from a file (or an SSP archive) or built in code,
//! changed with `set`, validated by the same loader as `mimic run`, then started
//! (`start()`, a `mimic.Simulation` to step) or run to the end (`run()`).

use crate::convert::py_to_toml;
use crate::py_unit::{Objects, object_key};
use crate::sim::Simulation;
use crate::system_doc::{Doc, DocFile};
use crate::{SystemFileError, registry_for};
use mimic_cosim::{Master, system};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyType};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

static RUNS: AtomicU64 = AtomicU64::new(0);

struct Inner {
    doc: Doc,
    /// The file the system was loaded from, used as is while nothing changed (so messages
    /// name its own lines).
    file: Option<PathBuf>,
    changed: bool,
    /// A master built by `load`/`validate`, used by the next `start`/`run`.
    master: Option<(Master, Option<Arc<DocFile>>)>,
}

/// A system: units, connections, recorders, events and the `[system]` settings.
#[pyclass(module = "mimic._native")]
pub struct System {
    inner: Mutex<Inner>,
    objects: Objects,
    /// A file generated from an SSP archive, removed with the system.
    generated: Option<PathBuf>,
}

impl Drop for System {
    fn drop(&mut self) {
        if let Some(p) = &self.generated {
            let _ = std::fs::remove_file(p);
        }
    }
}

fn file_err(e: impl std::fmt::Display) -> PyErr {
    SystemFileError::new_err(e.to_string())
}

/// `name(arg, ..., key=value, ...)` with Python reprs, as messages show a call.
fn call_text(name: &str, args: &[&Bound<'_, PyAny>], kwargs: &[(&str, &Bound<'_, PyAny>)]) -> String {
    let repr = |v: &Bound<'_, PyAny>| v.repr().map(|r| r.to_string()).unwrap_or_else(|_| "?".into());
    let mut parts: Vec<String> = args.iter().map(|a| repr(a)).collect();
    parts.extend(kwargs.iter().filter(|(_, v)| !v.is_none()).map(|(k, v)| format!("{k}={}", repr(v))));
    format!("{name}({})", parts.join(", "))
}

/// Translates an SSP archive into a system file in the temporary directory (every
/// component recorded); its warnings become Python warnings.
fn generate_from_ssp(py: Python<'_>, archive: &Path, opts: &mimic_fmi::ssp::SspOptions) -> PyResult<PathBuf> {
    let t = mimic_fmi::ssp::translate(archive, opts).map_err(file_err)?;
    for w in &t.warnings {
        PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyUserWarning>(), &std::ffi::CString::new(w.as_str()).unwrap_or_default(), 1)?;
    }
    let stem = archive.file_stem().and_then(|s| s.to_str()).unwrap_or("system");
    let path = std::env::temp_dir().join(format!("mimic-ssp-{stem}-{}-{}.toml", std::process::id(), RUNS.fetch_add(1, Ordering::Relaxed)));
    std::fs::write(&path, t.toml).map_err(|e| SystemFileError::new_err(format!("{}: {e}", path.display())))?;
    Ok(path)
}

impl System {
    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn from_doc(doc: Doc, file: Option<PathBuf>, generated: Option<PathBuf>) -> Self {
        System {
            inner: Mutex::new(Inner { doc, file, changed: false, master: None }),
            objects: Arc::new(Mutex::new(Vec::new())),
            generated,
        }
    }

    /// A change from Python: the cached master (if any) no longer matches.
    fn changed(inner: &mut Inner) {
        inner.changed = true;
        inner.master = None;
    }

    /// Builds a master from the system as it stands (the cached one if there is one).
    fn build(&self) -> PyResult<(Master, Option<Arc<DocFile>>)> {
        let mut inner = self.lock();
        if let Some(m) = inner.master.take() {
            return Ok(m);
        }
        let objects = Some(self.objects.clone());
        if let (Some(path), false) = (&inner.file, inner.changed) {
            let settings = mimic_transport::ZenohSettings::from_system_file(path).map_err(file_err)?;
            let registry = registry_for(settings, mimic_transport::Role::Master, objects);
            return system::load(path, &registry).map(|m| (m, None)).map_err(file_err);
        }
        let (file, text) = inner
            .doc
            .write()
            .map_err(|e| SystemFileError::new_err(format!("cannot write the system file into {}: {e}", inner.doc.base_dir.display())))?;
        let explain = |msg: String| SystemFileError::new_err(msg.replace(&file.path.display().to_string(), &inner.doc.label()));
        let settings = mimic_transport::ZenohSettings::from_system_file(&file.path).map_err(|e| explain(e.to_string()))?;
        let registry = registry_for(settings, mimic_transport::Role::Master, objects);
        match system::load(&file.path, &registry) {
            Ok(m) => Ok((m, Some(Arc::new(file)))),
            Err(e) => Err(SystemFileError::new_err(inner.doc.explain(&e, &file.path, &text))),
        }
    }

    fn default_out(&self) -> PathBuf {
        let name = self.lock().doc.name();
        std::env::temp_dir().join(format!("mimic-{name}-{}-{}", std::process::id(), RUNS.fetch_add(1, Ordering::Relaxed)))
    }

    fn read_file(path: &Path) -> PyResult<Doc> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SystemFileError::new_err(format!("{}: cannot read the system file: {e}", path.display())))?;
        let table: toml::Table = toml::from_str(&text).map_err(|e| SystemFileError::new_err(format!("{}: {e}", path.display())))?;
        let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(Doc { table, base_dir, calls: Vec::new(), origin: Some(path.to_path_buf()) })
    }

    fn apply_sets(&self, set: Option<Bound<'_, PyDict>>) -> PyResult<()> {
        let Some(set) = set else { return Ok(()) };
        for (k, v) in set.iter() {
            let key: String = k.extract()?;
            let call = call_text("set", &[&k, &v], &[]);
            let value = py_to_toml(&key, &v)?;
            let mut inner = self.lock();
            inner.doc.set(&key, value, call.clone()).map_err(|e| SystemFileError::new_err(format!("{call}: {e}")))?;
            Self::changed(&mut inner);
        }
        Ok(())
    }
}

#[pymethods]
impl System {
    /// A new, empty system built in code: `stop` and `step` in seconds or as text ("1ms");
    /// the other settings as in a file's `[system]` (docs/system-files.md). Relative paths
    /// (FMUs, data files, Python modules) are relative to `base_dir` (default: the current
    /// directory). Add units with `add_unit`, then `connect`, `record`, `event`.
    #[new]
    #[pyo3(signature = (name="system", *, stop, step, start=None, algorithm=None, real_time_factor=None, early_return=None,
                        tolerance=None, order=None, variable=None, zenoh=None, base_dir=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        name: &str,
        stop: Bound<'_, PyAny>,
        step: Bound<'_, PyAny>,
        start: Option<Bound<'_, PyAny>>,
        algorithm: Option<Bound<'_, PyAny>>,
        real_time_factor: Option<Bound<'_, PyAny>>,
        early_return: Option<Bound<'_, PyAny>>,
        tolerance: Option<Bound<'_, PyAny>>,
        order: Option<Bound<'_, PyAny>>,
        variable: Option<Bound<'_, PyAny>>,
        zenoh: Option<Bound<'_, PyAny>>,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        let base_dir = match base_dir {
            Some(d) => d,
            None => std::env::current_dir().map_err(file_err)?,
        };
        let mut doc = Doc::new(base_dir);
        let name_obj = PyString::new(py, name).into_any();
        let settings: Vec<(&str, Option<Bound<'_, PyAny>>)> = vec![
            ("name", Some(name_obj)),
            ("stop", Some(stop)),
            ("step", Some(step)),
            ("start", start),
            ("algorithm", algorithm),
            ("real_time_factor", real_time_factor),
            ("early_return", early_return),
            ("tolerance", tolerance),
            ("order", order),
            ("variable", variable),
        ];
        let shown: Vec<(&str, &Bound<'_, PyAny>)> = settings.iter().filter_map(|(k, v)| v.as_ref().map(|v| (*k, v))).collect();
        let call = call_text("System", &[], &shown);
        for (k, v) in &settings {
            if let Some(v) = v {
                let value = py_to_toml(k, v).map_err(|e| SystemFileError::new_err(format!("{call}: {e}")))?;
                doc.system().insert((*k).to_string(), value);
            }
        }
        doc.calls.push(crate::system_doc::Call { section: "system", index: 0, text: call.clone() });
        if let Some(z) = zenoh {
            let value = py_to_toml("zenoh", &z).map_err(|e| SystemFileError::new_err(format!("{call}: {e}")))?;
            doc.table.insert("zenoh".into(), value);
        }
        let mut s = System::from_doc(doc, None, None);
        s.inner.get_mut().unwrap_or_else(|e| e.into_inner()).changed = true;
        Ok(s)
    }

    /// Loads and validates a TOML system file, or an SSP archive (`.ssp`, translated as by
    /// `mimic run x.ssp`; `step`, `algorithm`, `stop` as the command line's flags).
    /// `set={"unit.param": value, "system.stop": 2.0}` changes settings first, as the
    /// command line's `--set`. Raises `SystemFileError` naming every problem.
    #[staticmethod]
    #[pyo3(signature = (path, set=None, step=None, algorithm=None, stop=None))]
    fn load(
        py: Python<'_>,
        path: PathBuf,
        set: Option<Bound<'_, PyDict>>,
        step: Option<Bound<'_, PyAny>>,
        algorithm: Option<String>,
        stop: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let text = |v: Option<Bound<'_, PyAny>>| v.map(|v| v.str().map(|s| s.to_string())).transpose();
        let (step, stop) = (text(step)?, text(stop)?);
        let is_ssp = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        let (file, generated) = if is_ssp {
            let opts = mimic_fmi::ssp::SspOptions { step, algorithm, stop, name: None, record_all: true };
            let p = generate_from_ssp(py, &path, &opts)?;
            (p.clone(), Some(p))
        } else if step.is_some() || algorithm.is_some() || stop.is_some() {
            return Err(pyo3::exceptions::PyValueError::new_err(
                "step, algorithm and stop apply to SSP archives (.ssp); for a system file use set={\"system.stop\": ...}",
            ));
        } else {
            (path, None)
        };
        let doc = Self::read_file(&file)?;
        let system = System::from_doc(doc, Some(file), generated);
        system.apply_sets(set)?;
        let built = system.build()?;
        system.lock().master = Some(built);
        Ok(system)
    }

    /// A system from system-file text; relative paths are relative to `base_dir` (default:
    /// the current directory). `set` as for `load`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir=None, set=None))]
    fn from_toml(text: &str, base_dir: Option<PathBuf>, set: Option<Bound<'_, PyDict>>) -> PyResult<Self> {
        let base_dir = match base_dir {
            Some(d) => d,
            None => std::env::current_dir().map_err(file_err)?,
        };
        let table: toml::Table = toml::from_str(text).map_err(|e| SystemFileError::new_err(format!("system text: {e}")))?;
        let doc = Doc { table, base_dir, calls: Vec::new(), origin: None };
        let system = System::from_doc(doc, None, None);
        system.lock().changed = true;
        system.apply_sets(set)?;
        Ok(system)
    }

    /// Adds a unit. `kind` is a kind name (`mimic.kinds()`), a `mimic.Unit` subclass
    /// (instantiated with `parameters` at each start) or a `mimic.Unit` object (used as
    /// is, in-process). `step` is the unit's own communication step; `remote=True` serves
    /// it over Zenoh (with `timeout_ms`, `wait_ms`). Returns the system, for chaining.
    #[pyo3(signature = (name, kind, *, step=None, remote=None, timeout_ms=None, wait_ms=None, **parameters))]
    #[allow(clippy::too_many_arguments)]
    fn add_unit<'py>(
        slf: PyRef<'py, Self>,
        name: Bound<'py, PyAny>,
        kind: Bound<'py, PyAny>,
        step: Option<Bound<'py, PyAny>>,
        remote: Option<Bound<'py, PyAny>>,
        timeout_ms: Option<Bound<'py, PyAny>>,
        wait_ms: Option<Bound<'py, PyAny>>,
        parameters: Option<Bound<'py, PyDict>>,
    ) -> PyResult<PyRef<'py, Self>> {
        let py = slf.py();
        let unit_name: String =
            name.extract().map_err(|_| pyo3::exceptions::PyTypeError::new_err("add_unit(name, ...): name must be a str"))?;
        let mut kw: Vec<(String, Bound<'py, PyAny>)> = Vec::new();
        for (k, v) in [("step", &step), ("remote", &remote), ("timeout_ms", &timeout_ms), ("wait_ms", &wait_ms)] {
            if let Some(v) = v {
                kw.push((k.to_string(), v.clone()));
            }
        }
        if let Some(p) = &parameters {
            for (k, v) in p.iter() {
                kw.push((k.extract()?, v));
            }
        }
        let shown: Vec<(&str, &Bound<'py, PyAny>)> = kw.iter().map(|(k, v)| (k.as_str(), v)).collect();
        let call = call_text("add_unit", &[&name, &kind], &shown);
        let err = |m: String| SystemFileError::new_err(format!("{call}: {m}"));
        let mut entry = toml::Table::new();
        entry.insert("name".into(), toml::Value::String(unit_name.clone()));
        let mut params = toml::Table::new();
        if let Ok(k) = kind.cast::<PyString>() {
            entry.insert("kind".into(), toml::Value::String(k.to_string()));
        } else if let Ok(cls) = kind.cast::<PyType>() {
            let module: String = cls.getattr("__module__")?.extract()?;
            let qual: String = cls.getattr("__qualname__")?.extract()?;
            if qual.contains("<locals>") {
                return Err(err(format!("class {qual} is defined inside a function; define it at module level so the unit can import it")));
            }
            entry.insert("kind".into(), toml::Value::String("python".into()));
            entry.insert("module".into(), toml::Value::String(format!("{module}:{qual}")));
        } else if kind.hasattr("describe")? && kind.hasattr("do_step")? {
            if parameters.as_ref().is_some_and(|p| !p.is_empty()) {
                return Err(err(
                    "parameters go to a class, not to an object that already exists; pass the class or drop the parameters".into()
                ));
            }
            let mut objects = slf.objects.lock().unwrap_or_else(|e| e.into_inner());
            objects.push(kind.clone().unbind());
            entry.insert("kind".into(), toml::Value::String("python".into()));
            entry.insert("object".into(), toml::Value::String(object_key(objects.len() - 1)));
        } else {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "{call}: kind must be a kind name (str), a mimic.Unit subclass or a mimic.Unit object, not {}",
                kind.get_type().name()?
            )));
        }
        for (k, v) in &kw {
            let value = py_to_toml(k, v).map_err(|e| err(e.to_string()))?;
            match k.as_str() {
                "step" | "remote" | "timeout_ms" | "wait_ms" => {
                    entry.insert(k.clone(), value);
                }
                _ => {
                    params.insert(k.clone(), value);
                }
            }
        }
        if !params.is_empty() {
            entry.insert("parameters".into(), toml::Value::Table(params));
        }
        let _ = py;
        {
            let mut inner = slf.lock();
            inner.doc.push("units", entry, call);
            Self::changed(&mut inner);
        }
        Ok(slf)
    }

    /// Connects an output to an input (`"unit.var"` or `"unit.var[i]"`): `target = gain *
    /// source + offset`, element-wise. Returns the system.
    #[pyo3(signature = (source, target, *, gain=None, offset=None))]
    fn connect<'py>(
        slf: PyRef<'py, Self>,
        source: Bound<'py, PyAny>,
        target: Bound<'py, PyAny>,
        gain: Option<Bound<'py, PyAny>>,
        offset: Option<Bound<'py, PyAny>>,
    ) -> PyResult<PyRef<'py, Self>> {
        let mut kw = Vec::new();
        if let Some(g) = &gain {
            kw.push(("gain", g));
        }
        if let Some(o) = &offset {
            kw.push(("offset", o));
        }
        let call = call_text("connect", &[&source, &target], &kw);
        let err = |e: PyErr| SystemFileError::new_err(format!("{call}: {e}"));
        let mut entry = toml::Table::new();
        entry.insert("from".into(), py_to_toml("source", &source).map_err(err)?);
        entry.insert("to".into(), py_to_toml("target", &target).map_err(err)?);
        for (k, v) in kw {
            entry.insert(k.into(), py_to_toml(k, v).map_err(err)?);
        }
        {
            let mut inner = slf.lock();
            inner.doc.push("connections", entry, call);
            Self::changed(&mut inner);
        }
        Ok(slf)
    }

    /// Records variables (`"unit.var"`, `"unit.var[i]"`, `"unit.*"`) into a CSV file under
    /// the run's output directory, every `every`-th communication point. Returns the system.
    #[pyo3(signature = (file, variables, *, every=None))]
    fn record<'py>(
        slf: PyRef<'py, Self>,
        file: Bound<'py, PyAny>,
        variables: Bound<'py, PyAny>,
        every: Option<Bound<'py, PyAny>>,
    ) -> PyResult<PyRef<'py, Self>> {
        let mut kw = Vec::new();
        if let Some(e) = &every {
            kw.push(("every", e));
        }
        let call = call_text("record", &[&file, &variables], &kw);
        let err = |e: PyErr| SystemFileError::new_err(format!("{call}: {e}"));
        let vars = if variables.is_instance_of::<PyString>() {
            toml::Value::Array(vec![py_to_toml("variables", &variables).map_err(err)?])
        } else {
            py_to_toml("variables", &variables).map_err(err)?
        };
        let mut entry = toml::Table::new();
        entry.insert("file".into(), py_to_toml("file", &file).map_err(err)?);
        entry.insert("variables".into(), vars);
        if let Some(e) = &every {
            entry.insert("every".into(), py_to_toml("every", e).map_err(err)?);
        }
        {
            let mut inner = slf.lock();
            inner.doc.push("recorders", entry, call);
            Self::changed(&mut inner);
        }
        Ok(slf)
    }

    /// At the first communication point at or after `time`, sets an unconnected input or
    /// a tunable parameter to `value`. Returns the system.
    fn event<'py>(
        slf: PyRef<'py, Self>,
        time: Bound<'py, PyAny>,
        target: Bound<'py, PyAny>,
        value: Bound<'py, PyAny>,
    ) -> PyResult<PyRef<'py, Self>> {
        let call = call_text("event", &[&time, &target, &value], &[]);
        let err = |e: PyErr| SystemFileError::new_err(format!("{call}: {e}"));
        let mut entry = toml::Table::new();
        entry.insert("time".into(), py_to_toml("time", &time).map_err(err)?);
        entry.insert("set".into(), py_to_toml("target", &target).map_err(err)?);
        entry.insert("value".into(), py_to_toml("value", &value).map_err(err)?);
        {
            let mut inner = slf.lock();
            inner.doc.push("events", entry, call);
            Self::changed(&mut inner);
        }
        Ok(slf)
    }

    /// Changes one setting, as the command line's `--set`: `"system.KEY"` or
    /// `"UNIT.PARAM"`. Returns the system.
    fn set<'py>(slf: PyRef<'py, Self>, key: Bound<'py, PyAny>, value: Bound<'py, PyAny>) -> PyResult<PyRef<'py, Self>> {
        let d = PyDict::new(slf.py());
        d.set_item(key, value)?;
        slf.apply_sets(Some(d))?;
        Ok(slf)
    }

    /// The system file that loads this same system. Units given as Python objects cannot
    /// be written (pass their class instead).
    fn to_toml(&self) -> PyResult<String> {
        let inner = self.lock();
        if let (Some(path), false) = (&inner.file, inner.changed) {
            return std::fs::read_to_string(path).map_err(|e| SystemFileError::new_err(format!("{}: {e}", path.display())));
        }
        let units = inner.doc.table.get("units").and_then(|u| u.as_array());
        if let Some(u) = units.into_iter().flatten().find(|u| u.get("object").is_some()) {
            let name = u.get("name").and_then(|n| n.as_str()).unwrap_or("?");
            return Err(SystemFileError::new_err(format!(
                "to_toml(): unit '{name}' is a Python object, which a file cannot carry; add it as a class (add_unit('{name}', Class, **parameters))"
            )));
        }
        Ok(inner.doc.to_toml())
    }

    /// Directory that relative paths in the system are relative to.
    #[getter]
    fn base_dir(&self) -> String {
        self.lock().doc.base_dir.display().to_string()
    }

    /// The file the system was loaded from, if it was (and it is unchanged).
    #[getter]
    fn path(&self) -> Option<String> {
        let inner = self.lock();
        if inner.changed { None } else { inner.file.as_ref().map(|p| p.display().to_string()) }
    }

    /// Validates the system (instantiating its units); raises `SystemFileError` naming
    /// every problem. The units built are used by the next `start` or `run`.
    fn validate(&self) -> PyResult<()> {
        let built = self.build()?;
        self.lock().master = Some(built);
        Ok(())
    }

    /// Starts a simulation: units instantiated and initialized, recorders writing under
    /// `out` (a fresh temporary directory by default). Use it as a context manager, or
    /// call `close()`.
    #[pyo3(signature = (out=None))]
    fn start(&self, py: Python<'_>, out: Option<PathBuf>) -> PyResult<Simulation> {
        let (master, file) = self.build()?;
        let out = out.unwrap_or_else(|| self.default_out());
        Simulation::start(py, master, out, file)
    }

    /// Runs to the stop time. Recorders write under `out` (a fresh temporary directory by
    /// default). Returns a `mimic.Result` (a dict: `summary`, `recordings` {file: {column:
    /// ndarray}}, `out`). Raises `RunError` when a unit fails; the rows recorded until then
    /// stay on disk.
    #[pyo3(signature = (out=None, progress=false))]
    fn run<'py>(&self, py: Python<'py>, out: Option<PathBuf>, progress: bool) -> PyResult<Bound<'py, PyAny>> {
        let sim = self.start(py, out)?;
        let ran = sim.run_to_end(py, progress);
        let closed = sim.close(py);
        ran?;
        closed?;
        sim.result(py)
    }

    #[getter]
    fn name(&self) -> String {
        self.lock().doc.name()
    }
    /// Unit names, in declaration order.
    #[getter]
    fn units(&self) -> Vec<String> {
        let inner = self.lock();
        let units = inner.doc.table.get("units").and_then(|u| u.as_array());
        units.into_iter().flatten().filter_map(|u| u.get("name").and_then(|n| n.as_str()).map(String::from)).collect()
    }
    #[getter]
    fn algorithm(&self) -> String {
        let inner = self.lock();
        inner.doc.table.get("system").and_then(|s| s.get("algorithm")).and_then(|a| a.as_str()).unwrap_or("jacobi").to_string()
    }

    fn __repr__(&self) -> String {
        format!("System('{}', units={:?}, algorithm='{}')", self.name(), self.units(), self.algorithm())
    }
}
