//! `mimic.Simulation`: a started system that a Python master script steps, reads, steers,
//! saves and restores. It drives the same Rust master as `mimic run` ([`Master::begin`],
//! [`Master::advance`], [`Master::finish`]); the GIL is released while the units step.

use crate::system_doc::DocFile;
use crate::{RunError, SimulationError, results, values};
use mimic_cosim::steering::{SteerError, SystemState, VarHandle};
use mimic_cosim::{Master, Time};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, MutexGuard};

/// Where a simulation stands.
enum Phase {
    Running,
    /// A step failed: no further step; values can be read and a saved state restored.
    Failed(String),
    /// Terminated by `close()` (or the end of a `with` block).
    Closed,
}

/// A per-step callback and the variables it receives.
struct Hook {
    callback: Py<PyAny>,
    vars: Vec<VarHandle>,
}

struct Inner {
    master: Master,
    phase: Phase,
    handles: HashMap<String, VarHandle>,
    summary: Option<mimic_cosim::Summary>,
}

/// A running co-simulation (from `System.start()`).
#[pyclass(module = "mimic._native")]
pub struct Simulation {
    inner: Mutex<Inner>,
    hooks: Mutex<Vec<Hook>>,
    out: PathBuf,
    recorder_files: Vec<PathBuf>,
    name: String,
    /// The written system document, kept while child units may read it.
    _file: Option<Arc<DocFile>>,
}

/// The whole system's state at one communication point (`Simulation.save_state()`).
#[pyclass(module = "mimic._native", frozen)]
pub struct SavedState {
    state: SystemState,
}

#[pymethods]
impl SavedState {
    /// The simulation time (seconds) the state was saved at.
    #[getter]
    fn time(&self) -> f64 {
        self.state.time().as_secs_f64()
    }
    fn __repr__(&self) -> String {
        format!("SavedState(time={})", self.state.time())
    }
}

fn steer_err(call: &str, e: SteerError) -> PyErr {
    SimulationError::new_err(format!("{call}: {}", mimic_cosim::error_chain(&e)))
}

/// Seconds (or text such as "5s") as integer nanoseconds.
pub fn time_arg(call: &str, t: &Bound<'_, PyAny>) -> PyResult<Time> {
    let ns = if let Ok(s) = t.extract::<String>() {
        mimic_cosim::time::nanos_from_text(&s)
    } else {
        let secs: f64 = t.extract().map_err(|_| SimulationError::new_err(format!("{call}: a time is seconds (5.0) or text (\"5s\")")))?;
        mimic_cosim::time::nanos_from_secs(secs)
    };
    ns.map(Time).map_err(|e| SimulationError::new_err(format!("{call}: {e}")))
}

impl Simulation {
    /// Starts `master`: recorders under `out`, units initialized, first point recorded.
    pub fn start(py: Python<'_>, mut master: Master, out: PathBuf, file: Option<Arc<DocFile>>) -> PyResult<Self> {
        let recorder_files = master.recorder_files().iter().map(|p| p.to_path_buf()).collect();
        let name = master.name().to_string();
        let begun = py.detach(|| master.begin(&out));
        if let Err(e) = begun {
            let _ = master.finish();
            return Err(RunError::new_err(format!("{e} (rows recorded so far are in {})", out.display())));
        }
        Ok(Simulation {
            inner: Mutex::new(Inner { master, phase: Phase::Running, handles: HashMap::new(), summary: None }),
            hooks: Mutex::new(Vec::new()),
            out,
            recorder_files,
            name,
            _file: file,
        })
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn handle(inner: &mut Inner, call: &str, name: &str) -> PyResult<VarHandle> {
        if let Some(h) = inner.handles.get(name) {
            return Ok(h.clone());
        }
        let h = inner.master.lookup(name).map_err(|e| steer_err(call, e))?;
        inner.handles.insert(name.to_string(), h.clone());
        Ok(h)
    }

    fn check_running(&self, inner: &Inner, call: &str) -> PyResult<()> {
        match &inner.phase {
            Phase::Running => Ok(()),
            Phase::Failed(msg) => {
                Err(SimulationError::new_err(format!("{call}: the simulation failed ({msg}); restore a saved state or close it")))
            }
            Phase::Closed => Err(SimulationError::new_err(format!(
                "{call}: the simulation is closed (terminated at t = {} s); start a new one with system.start()",
                inner.master.time().as_secs_f64()
            ))),
        }
    }

    fn fail(&self, inner: &mut Inner, e: mimic_cosim::RunError) -> PyErr {
        let _ = inner.master.flush_recorders();
        let msg = e.to_string();
        inner.phase = Phase::Failed(msg.clone());
        RunError::new_err(format!("{msg} (rows recorded so far are in {})", self.out.display()))
    }

    /// Values of the hook's variables, as a dict.
    fn hook_values<'py>(py: Python<'py>, inner: &mut Inner, hook: &Hook) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for h in &hook.vars {
            let v = inner.master.get_value(h).map_err(|e| steer_err("on_step", e))?;
            d.set_item(&h.reference, values::to_py(py, h, v)?)?;
        }
        Ok(d)
    }

    /// Steps until `target` (or the stop time); returns whether a hook asked to stop.
    /// Without hooks the loop runs in Rust with the GIL released; with hooks each step is
    /// followed by the calls, with the simulation unlocked (a hook may `get`/`set`).
    fn advance_to(&self, py: Python<'_>, call: &str, target: Time, progress: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
        let every = {
            let inner = self.lock();
            let m = &inner.master;
            let span = target.0.saturating_sub(m.time().0);
            // Progress updates about 200 times per call.
            (span / 200).max(1)
        };
        loop {
            let hooks: Vec<(Py<PyAny>, Vec<VarHandle>)> =
                self.hooks.lock().unwrap_or_else(|e| e.into_inner()).iter().map(|h| (h.callback.clone_ref(py), h.vars.clone())).collect();
            let mut inner = self.lock();
            self.check_running(&inner, call)?;
            let target = target.min(inner.master.stop_time());
            if inner.master.time() >= target {
                return Ok(false);
            }
            if hooks.is_empty() {
                // Up to the next progress update, in Rust.
                let until = Time((inner.master.time().0 + every).min(target.0));
                let master = &mut inner.master;
                let stepped = py.detach(|| {
                    while master.time() < until {
                        master.advance()?;
                    }
                    Ok::<_, mimic_cosim::RunError>(())
                });
                if let Err(e) = stepped {
                    return Err(self.fail(&mut inner, e));
                }
                let now = inner.master.time();
                drop(inner);
                if let Some(p) = progress {
                    p.call_method1("update", (now.as_secs_f64(),))?;
                }
                py.check_signals()?;
                continue;
            }
            let master = &mut inner.master;
            if let Err(e) = py.detach(|| master.advance()) {
                return Err(self.fail(&mut inner, e));
            }
            let now = inner.master.time();
            let mut calls = Vec::with_capacity(hooks.len());
            for (cb, vars) in &hooks {
                let hook = Hook { callback: cb.clone_ref(py), vars: vars.clone() };
                calls.push((hook.callback.clone_ref(py), Self::hook_values(py, &mut inner, &hook)?));
            }
            drop(inner);
            let mut stop = false;
            for (cb, vals) in calls {
                let r = cb.bind(py).call1((now.as_secs_f64(), vals))?;
                if r.is_instance_of::<pyo3::types::PyBool>() && !r.is_truthy()? {
                    stop = true;
                }
            }
            if let Some(p) = progress {
                p.call_method1("update", (now.as_secs_f64(),))?;
            }
            if stop {
                return Ok(true);
            }
        }
    }

    /// Steps to the stop time (or until a hook returns False), with an optional progress bar.
    pub fn run_to_end(&self, py: Python<'_>, progress: bool) -> PyResult<()> {
        let stop = self.lock().master.stop_time();
        let bar = self.progress(py, progress, stop)?;
        let r = self.advance_to(py, "run()", stop, bar.as_ref());
        if let Some(b) = bar {
            b.call_method0("close")?;
        }
        r.map(|_| ())
    }

    fn progress<'py>(&self, py: Python<'py>, show: bool, target: Time) -> PyResult<Option<Bound<'py, PyAny>>> {
        if !show {
            return Ok(None);
        }
        let start = self.lock().master.time().as_secs_f64();
        let p = py.import("mimic._progress")?.getattr("Progress")?.call1((self.name.as_str(), start, target.as_secs_f64()))?;
        Ok(Some(p))
    }

    fn summary_dict<'py>(py: Python<'py>, s: &mimic_cosim::Summary) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("steps", s.steps)?;
        d.set_item("rejected_steps", s.rejected_steps)?;
        d.set_item("early_returns", s.early_returns)?;
        d.set_item("end_time", s.end_time.as_secs_f64())?;
        d.set_item("wall_seconds", s.wall_seconds)?;
        d.set_item("real_time_factor", s.real_time_factor)?;
        d.set_item("terminated_by", s.terminated_by.clone())?;
        let rows = PyDict::new(py);
        for (file, n) in &s.recorded_rows {
            rows.set_item(file, n)?;
        }
        d.set_item("recorded_rows", rows)?;
        Ok(d)
    }
}

#[pymethods]
impl Simulation {
    /// The current simulation time, seconds.
    #[getter]
    fn time(&self) -> f64 {
        self.lock().master.time().as_secs_f64()
    }
    /// The stop time, seconds (earlier than the system's when a unit asked to end the run).
    #[getter]
    fn stop_time(&self) -> f64 {
        self.lock().master.stop_time().as_secs_f64()
    }
    /// The directory the recorders write into.
    #[getter]
    fn out(&self) -> String {
        self.out.display().to_string()
    }
    /// Whether the simulation can step (not failed, not closed, before the stop time).
    #[getter]
    fn running(&self) -> bool {
        let inner = self.lock();
        matches!(inner.phase, Phase::Running) && inner.master.time() < inner.master.stop_time()
    }

    /// One communication step; returns the new time. Hooks are called after it.
    fn step(&self, py: Python<'_>) -> PyResult<f64> {
        let target = {
            let inner = self.lock();
            self.check_running(&inner, "sim.step()")?;
            if inner.master.time() >= inner.master.stop_time() {
                return Err(SimulationError::new_err(format!(
                    "sim.step(): the run is at its stop time {} s",
                    inner.master.stop_time().as_secs_f64()
                )));
            }
            Time(inner.master.time().0 + 1)
        };
        self.advance_to(py, "sim.step()", target, None)?;
        Ok(self.time())
    }

    /// Steps to the first communication point at or after `t` (seconds, or text such as
    /// "5s"; at most the stop time). Returns the time reached; earlier if a hook returned
    /// False.
    #[pyo3(signature = (t, progress=false))]
    fn run_until(&self, py: Python<'_>, t: Bound<'_, PyAny>, progress: bool) -> PyResult<f64> {
        let call = "sim.run_until()";
        let target = time_arg(call, &t)?;
        {
            let inner = self.lock();
            self.check_running(&inner, call)?;
            if target > inner.master.stop_time() {
                return Err(SimulationError::new_err(format!(
                    "{call}: t = {} s is after the stop time {} s",
                    target.as_secs_f64(),
                    inner.master.stop_time().as_secs_f64()
                )));
            }
        }
        let bar = self.progress(py, progress, target)?;
        let r = self.advance_to(py, call, target, bar.as_ref());
        if let Some(b) = bar {
            b.call_method0("close")?;
        }
        r?;
        Ok(self.time())
    }

    /// Steps to the stop time (or until a hook returns False) and returns the result so far.
    #[pyo3(signature = (progress=false))]
    fn run<'py>(&self, py: Python<'py>, progress: bool) -> PyResult<Bound<'py, PyAny>> {
        self.run_to_end(py, progress)?;
        self.result(py)
    }

    /// The current value of a variable (`"unit.var"` or `"unit.var[i]"`): a float, int,
    /// bool, str or bytes for a scalar, a numpy array of the variable's shape for an array.
    /// Allowed after a failed step and after `close()` (FMI lets a master read the final
    /// values of a terminated unit).
    fn get<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let call = format!("sim.get({name:?})");
        let mut inner = self.lock();
        let h = Self::handle(&mut inner, &call, name)?;
        let v = inner.master.get_value(&h).map_err(|e| steer_err(&call, e))?;
        values::to_py(py, &h, v)
    }

    /// Several values at once: a dict name -> value.
    fn get_many<'py>(&self, py: Python<'py>, names: Vec<String>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for n in &names {
            d.set_item(n, self.get(py, n)?)?;
        }
        Ok(d)
    }

    /// Sets an input that no connection feeds, or a tunable parameter, for the following
    /// steps (FMI's rule for a master between steps). Refused with `SimulationError`,
    /// naming the variable, for anything else or a value of the wrong type or shape.
    fn set(&self, name: &str, value: Bound<'_, PyAny>) -> PyResult<()> {
        let call = format!("sim.set({name:?}, {})", value.repr().map(|r| r.to_string()).unwrap_or_default());
        let mut inner = self.lock();
        self.check_running(&inner, &call)?;
        let h = Self::handle(&mut inner, &call, name)?;
        let v = values::from_py(&h, &value).map_err(|m| SimulationError::new_err(format!("{call}: {m}")))?;
        inner.master.set_value(&h, &v).map_err(|e| steer_err(&call, e))
    }

    /// Saves the whole system (every unit, the master, the recordings' positions).
    fn save_state(&self) -> PyResult<SavedState> {
        let mut inner = self.lock();
        self.check_running(&inner, "sim.save_state()")?;
        let state = inner.master.save_system_state().map_err(|e| steer_err("sim.save_state()", e))?;
        Ok(SavedState { state })
    }

    /// Puts the system back to a saved state of this simulation; recordings are cut back
    /// to where they stood, so they always hold the branch being simulated. Allowed after
    /// a failed step too (FMI lets a master restore a state after an error).
    fn restore_state(&self, state: &SavedState) -> PyResult<()> {
        let mut inner = self.lock();
        if matches!(inner.phase, Phase::Closed) {
            self.check_running(&inner, "sim.restore_state()")?;
        }
        inner.master.restore_system_state(&state.state).map_err(|e| steer_err("sim.restore_state()", e))?;
        inner.phase = Phase::Running;
        Ok(())
    }

    /// Calls `callback(time, values)` after every communication step, `values` a dict of
    /// the listed variables. A callback that returns False ends the current `run` or
    /// `run_until` at that step (the simulation stays open).
    #[pyo3(signature = (callback, variables=None))]
    fn on_step(&self, callback: Bound<'_, PyAny>, variables: Option<Vec<String>>) -> PyResult<()> {
        if !callback.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err("sim.on_step(callback): callback must be callable"));
        }
        let mut vars = Vec::new();
        {
            let mut inner = self.lock();
            for n in variables.unwrap_or_default() {
                vars.push(Self::handle(&mut inner, &format!("sim.on_step(variables=[{n:?}])"), &n)?);
            }
        }
        self.hooks.lock().unwrap_or_else(|e| e.into_inner()).push(Hook { callback: callback.unbind(), vars });
        Ok(())
    }

    /// Removes every step callback.
    fn clear_hooks(&self) {
        self.hooks.lock().unwrap_or_else(|e| e.into_inner()).clear();
    }

    /// The summary so far: steps, time reached, wall seconds, rows per recorder.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let inner = self.lock();
        let s = inner.summary.clone().unwrap_or_else(|| inner.master.summary_so_far());
        Self::summary_dict(py, &s)
    }

    /// The recordings so far: `{file: {"time": ndarray, "unit.var": ndarray, ...}}`.
    fn recordings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        {
            let mut inner = self.lock();
            inner.master.flush_recorders().map_err(|e| RunError::new_err(e.to_string()))?;
        }
        let recs = PyDict::new(py);
        for file in &self.recorder_files {
            recs.set_item(file.display().to_string(), results::read_recording(py, &self.out.join(file))?)?;
        }
        Ok(recs)
    }

    /// Summary, recordings and output directory so far, as a `mimic.Result`.
    pub fn result<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let recordings = self.recordings(py)?;
        let summary = self.summary(py)?;
        py.import("mimic.result")?.getattr("Result")?.call1((summary, recordings, self.out()))
    }

    /// Terminates every unit and completes the recordings; idempotent. Raises `RunError`
    /// if a unit fails to terminate (the recordings are complete all the same).
    pub fn close(&self, py: Python<'_>) -> PyResult<()> {
        let mut inner = self.lock();
        if matches!(inner.phase, Phase::Closed) {
            return Ok(());
        }
        let master = &mut inner.master;
        let finished = py.detach(|| master.finish());
        inner.phase = Phase::Closed;
        match finished {
            Ok(s) => {
                inner.summary = Some(s);
                Ok(())
            }
            Err(e) => Err(RunError::new_err(e.to_string())),
        }
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    #[pyo3(signature = (*_exc))]
    fn __exit__(&self, py: Python<'_>, _exc: &Bound<'_, pyo3::types::PyTuple>) -> PyResult<bool> {
        self.close(py)?;
        Ok(false)
    }

    fn __repr__(&self) -> String {
        let inner = self.lock();
        let phase = match inner.phase {
            Phase::Running => "running",
            Phase::Failed(_) => "failed",
            Phase::Closed => "closed",
        };
        format!("Simulation('{}', time={}, stop={}, {phase})", self.name, inner.master.time(), inner.master.stop_time())
    }
}

impl Drop for Simulation {
    fn drop(&mut self) {
        let inner = self.inner.get_mut().unwrap_or_else(|e| e.into_inner());
        if !matches!(inner.phase, Phase::Closed) {
            let _ = inner.master.finish();
        }
    }
}
