//! The master: owns the units and the exchange buffers and advances the system.
//!
//! Build one with [`crate::system::load`] (from a system file) and call [`Master::run`],
//! or drive it yourself: [`Master::begin`] (recorders opened, units initialized, the first
//! row recorded), [`Master::advance`] per communication step, [`Master::finish`] (recorders
//! flushed, units terminated). `run` is exactly these three calls in a loop, so a script
//! that steps the master itself gets the same numbers. Between steps a script may read and
//! set variables by name and save or restore the whole system (see [`crate::steering`]).

mod error;
mod fixed;
pub mod lanes;
mod variable;

pub use error::RunError;

use crate::description::Capabilities;
use crate::observe::progress::Progress;
use crate::observe::recorder::{Column, CsvRecorder};
use crate::observe::summary::Summary;
use crate::time::{Duration, Time};
use crate::unit::{InitConfig, Unit, UnitError};
use crate::value::{Value, VarType};
use lanes::{Elem, Lanes, LanesSnapshot};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The co-simulation algorithm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Algorithm {
    /// All units step from the same outputs (units may have their own step: multi-rate).
    Jacobi,
    /// Units step in `order`, each using the newest outputs of those before it.
    GaussSeidel,
    /// Step-doubling error control on the coupling signals, with rollback. Every unit must
    /// be able to save and restore its state and to take variable steps.
    Variable {
        /// Relative tolerance on the coupling error, per unit of simulated time (default 1e-4).
        rtol: f64,
        /// Absolute tolerance, in the signals' own units (default 1e-8).
        atol: f64,
        /// The smallest step; a step that would need less fails with
        /// [`RunError::StepTooSmall`] (at least 2 ns).
        min_step: Duration,
        /// The largest step.
        max_step: Duration,
    },
}

impl Algorithm {
    /// The name a system file uses for it (`"jacobi"`, `"gauss-seidel"`, `"variable"`).
    pub fn name(&self) -> &'static str {
        match self {
            Algorithm::Jacobi => "jacobi",
            Algorithm::GaussSeidel => "gauss-seidel",
            Algorithm::Variable { .. } => "variable",
        }
    }
}

/// One unit in the master.
pub struct Slot {
    /// The instance name from the system file.
    pub name: String,
    /// The unit itself.
    pub unit: Box<dyn Unit>,
    /// Communication step of this unit (a multiple of the base step).
    pub step: Duration,
    /// The unit's capabilities, copied from its description.
    pub caps: Capabilities,
}

/// A timed event: at the first communication point at or after `time`, write `value`
/// into an input.
#[derive(Clone, Debug)]
pub struct Event {
    /// When the event is due.
    pub time: Time,
    /// The variable it sets, as written (`unit.var` or `unit.var[i]`), for messages.
    pub target: String,
    /// The lane it writes into.
    pub ty: VarType,
    /// Offset in the lane's `inputs` buffer.
    pub offset: usize,
    /// The elements written from `offset` on, of type `ty`.
    pub value: Value,
}

/// A recorder as planned from the system file; the file is opened when the run starts.
#[derive(Clone, Debug)]
pub struct RecorderPlan {
    /// The CSV file, relative to the output directory of a run.
    pub file: PathBuf,
    /// The recorded scalars, in column order.
    pub columns: Vec<Column>,
    /// Record every `every`-th communication point (1: all of them); the last point is
    /// always recorded.
    pub every: u64,
}

/// A system ready to run.
pub struct Master {
    pub(crate) name: String,
    pub(crate) units: Vec<Slot>,
    pub(crate) lanes: Lanes,
    /// Sweep order: the Gauss-Seidel order, or declaration order for Jacobi.
    pub(crate) order: Vec<usize>,
    pub(crate) algorithm: Algorithm,
    pub(crate) start: Time,
    pub(crate) stop: Time,
    pub(crate) base_step: Duration,
    pub(crate) real_time_factor: f64,
    pub(crate) early_return: bool,
    pub(crate) tolerance: Option<f64>,
    pub(crate) events: Vec<Event>,
    pub(crate) recorder_plans: Vec<RecorderPlan>,
    /// Offsets in the f64 signals of every connected output element (the coupling signals
    /// the variable-step algorithm estimates its error on).
    pub(crate) coupling_f64: Vec<usize>,
    /// Label of every f64 signal element, for error messages.
    pub(crate) f64_labels: Vec<String>,
    // run state
    pub(crate) now: Time,
    pub(crate) next_event: usize,
    pub(crate) summary: Summary,
    pub(crate) scratch: Scratch,
    pub(crate) recorders: Vec<CsvRecorder>,
    /// Wall-clock start of the run (set by [`Master::begin`]), for pacing and the summary.
    pub(crate) wall: Option<Instant>,
    /// State slots handed out by [`Master::save_system_state`] (slot 0 is the rollback's).
    pub(crate) state_slots: usize,
    /// Unique in the process: ties a saved system state to the master that saved it.
    pub(crate) id: u64,
}

/// A fresh master id.
pub(crate) fn next_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// Buffers sized once, reused by rollback and error estimation.
#[derive(Default)]
pub(crate) struct Scratch {
    pub lanes: LanesSnapshot,
    pub y_full: Vec<f64>,
    pub reached: Vec<Time>,
    /// Outcome of each unit's step in the current sweep.
    pub outcomes: Vec<Option<crate::unit::StepOutcome>>,
    /// Whether a sweep must save states so that an early return can be honoured.
    pub save_for_early_return: bool,
    pub variable_step: u64,
    /// Whether any unit has its own step (fixed for the run).
    pub multirate: bool,
    /// Error scale of each coupling signal (variable step).
    pub magnitude: Vec<f64>,
    /// The first unit that asked to end the simulation in the current step.
    pub terminate_requested: Option<usize>,
}

impl Master {
    /// The system's name (`[system] name`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The current communication point: the start time before the first step.
    pub fn time(&self) -> Time {
        self.now
    }
    /// The start time of the run.
    pub fn start_time(&self) -> Time {
        self.start
    }
    /// The stop time: the last communication point. A unit's terminate request moves it to
    /// the time of that request.
    pub fn stop_time(&self) -> Time {
        self.stop
    }
    /// The co-simulation algorithm.
    pub fn algorithm(&self) -> Algorithm {
        self.algorithm
    }
    /// The unit instance names, in declaration order.
    pub fn unit_names(&self) -> Vec<&str> {
        self.units.iter().map(|s| s.name.as_str()).collect()
    }
    /// The sweep order, as unit names.
    pub fn order(&self) -> Vec<&str> {
        self.order.iter().map(|&u| self.units[u].name.as_str()).collect()
    }
    /// Recorder files, relative to the output directory of a run.
    pub fn recorder_files(&self) -> Vec<&Path> {
        self.recorder_plans.iter().map(|p| p.file.as_path()).collect()
    }
    /// The summary as last completed: of the finished (or failed) run after
    /// [`Master::finish`], empty before [`Master::begin`] (see [`Master::summary_so_far`]).
    pub fn summary(&self) -> &Summary {
        &self.summary
    }
    /// The current value of a recorded or connected f64 signal, by label (`unit.var` or
    /// `unit.var[i]`).
    pub fn signal_f64(&self, label: &str) -> Option<f64> {
        self.f64_labels.iter().position(|l| l == label).map(|i| self.lanes.f64.signals[i])
    }

    pub(crate) fn unit_error(&self, u: usize, call: &'static str, at: Time, error: UnitError) -> RunError {
        RunError::Unit { unit: self.units[u].name.clone(), call, at, last_completed: self.now, error }
    }

    /// Enters and exits initialization: parameters are already in the units; outputs are
    /// propagated once in sweep order so that initial inputs are consistent.
    pub fn initialize(&mut self) -> Result<(), RunError> {
        let config =
            InitConfig { start: self.start, stop: Some(self.stop), tolerance: self.tolerance, early_return_allowed: self.early_return };
        self.now = self.start;
        for u in 0..self.units.len() {
            self.units[u].unit.enter_initialization(&config).map_err(|e| self.unit_error(u, "enter_initialization", self.start, e))?;
        }
        self.apply_events()?;
        for k in 0..self.order.len() {
            let u = self.order[k];
            let unit = self.units[u].unit.as_mut();
            if let Err(e) = self.lanes.write(u, unit) {
                return Err(self.unit_error(u, "set (initialization)", self.start, e));
            }
            let unit = self.units[u].unit.as_mut();
            if let Err(e) = self.lanes.read(u, unit) {
                return Err(self.unit_error(u, "get (initialization)", self.start, e));
            }
            self.check_finite(u, self.start)?;
        }
        for u in 0..self.units.len() {
            self.units[u].unit.exit_initialization().map_err(|e| self.unit_error(u, "exit_initialization", self.start, e))?;
        }
        self.scratch.reached = vec![self.start; self.units.len()];
        self.scratch.outcomes = vec![None; self.units.len()];
        self.scratch.y_full = vec![0.0; self.lanes.f64.signals.len()];
        self.scratch.save_for_early_return =
            self.early_return && self.units.len() > 1 && self.units.iter().any(|s| s.caps.can_return_early);
        self.scratch.variable_step = self.base_step.0;
        self.scratch.multirate = self.units.iter().any(|s| s.step != self.base_step);
        Ok(())
    }

    /// Writes due events into the input buffers.
    pub(crate) fn apply_events(&mut self) -> Result<(), RunError> {
        while let Some(ev) = self.events.get(self.next_event) {
            if ev.time > self.now {
                break;
            }
            match ev.ty {
                VarType::F64 => put(&mut self.lanes.f64.inputs, ev.offset, &ev.value),
                VarType::I64 => put(&mut self.lanes.i64.inputs, ev.offset, &ev.value),
                VarType::Bool => put(&mut self.lanes.bool.inputs, ev.offset, &ev.value),
                VarType::Str => put(&mut self.lanes.str.inputs, ev.offset, &ev.value),
                VarType::Bytes => put(&mut self.lanes.bytes.inputs, ev.offset, &ev.value),
            }
            tracing::debug!(target: "mimic::master", "event at {}: {} set", self.now, ev.target);
            self.next_event += 1;
        }
        Ok(())
    }

    /// The time of the next pending event, if any.
    pub(crate) fn next_event_time(&self) -> Option<Time> {
        self.events.get(self.next_event).map(|e| e.time)
    }

    /// Refuses NaN or infinite f64 outputs of unit `u`, naming the variable.
    pub(crate) fn check_finite(&self, u: usize, at: Time) -> Result<(), RunError> {
        let range = self.lanes.f64.units[u].read.clone();
        if let Some(i) = range.clone().find(|&i| !self.lanes.f64.signals[i].is_finite()) {
            let label = &self.f64_labels[i];
            let variable = label.split_once('.').map(|(_, v)| v).unwrap_or(label).to_string();
            return Err(RunError::NotFinite {
                unit: self.units[u].name.clone(),
                variable,
                value: self.lanes.f64.signals[i],
                at,
                last_completed: self.now,
            });
        }
        Ok(())
    }

    /// Advances one communication step; returns the new time. Fails with
    /// [`RunError::AtStop`] at the stop time (no unit is called), as [`Master::advance`].
    pub fn step(&mut self) -> Result<Time, RunError> {
        if self.now >= self.stop {
            return Err(RunError::AtStop { stop: self.stop });
        }
        match self.algorithm {
            Algorithm::Variable { .. } => self.variable_step(),
            Algorithm::Jacobi | Algorithm::GaussSeidel => self.fixed_step(),
        }
    }

    /// After a step in which a unit asked to end the simulation: the stop time becomes
    /// now, so that the run records this point and ends cleanly.
    pub(crate) fn end_if_terminate_requested(&mut self) {
        if let Some(u) = self.scratch.terminate_requested.take() {
            tracing::info!(target: "mimic::master", "unit '{}' asked to end the simulation at {}", self.units[u].name, self.now);
            self.summary.terminated_by = Some(self.units[u].name.clone());
            self.stop = self.now;
        }
    }

    /// Calls `terminate` on every unit (errors are collected, the first is returned).
    pub fn terminate(&mut self) -> Result<(), RunError> {
        let mut first = None;
        for u in 0..self.units.len() {
            if let Err(e) = self.units[u].unit.terminate() {
                let err = self.unit_error(u, "terminate", self.now, e);
                first.get_or_insert(err);
            }
        }
        first.map_or(Ok(()), Err)
    }

    fn open_recorders(&mut self, out_dir: &Path) -> Result<(), RunError> {
        self.recorders.clear();
        for plan in &self.recorder_plans {
            let path = out_dir.join(&plan.file);
            let rec = CsvRecorder::create(&path, plan.columns.clone(), plan.every)
                .map_err(|source| RunError::Recorder { file: path.display().to_string(), source })?;
            self.recorders.push(rec);
        }
        Ok(())
    }

    pub(crate) fn record(&mut self, force: bool) -> Result<(), RunError> {
        for rec in &mut self.recorders {
            rec.record(self.now, &self.lanes, force)
                .map_err(|source| RunError::Recorder { file: rec.path().display().to_string(), source })?;
        }
        Ok(())
    }

    fn finish_recorders(&mut self) -> Result<(), RunError> {
        let mut first = None;
        self.summary.recorded_rows.clear();
        for rec in &mut self.recorders {
            if let Err(source) = rec.flush() {
                first.get_or_insert(RunError::Recorder { file: rec.path().display().to_string(), source });
            }
            self.summary.recorded_rows.push((rec.path().display().to_string(), rec.rows()));
        }
        first.map_or(Ok(()), Err)
    }

    /// Starts a run: recorders are created under `out_dir` (their headers written), the
    /// units are initialized and the first communication point is recorded. Call
    /// [`Master::advance`] until [`Master::time`] reaches [`Master::stop_time`], then
    /// [`Master::finish`]. If this fails, call `finish` too: it terminates the units that
    /// were initialized and keeps whatever was recorded.
    pub fn begin(&mut self, out_dir: &Path) -> Result<(), RunError> {
        self.wall = Some(Instant::now());
        self.summary = Summary { system: self.name.clone(), ..Summary::default() };
        self.open_recorders(out_dir)?;
        self.initialize()?;
        self.record(false)
    }

    /// One communication step after [`Master::begin`]: the units step, the new point is
    /// recorded (always the last one, at the stop time), and with a real-time factor the
    /// call sleeps until wall-clock time catches up. Returns the new time. Fails with
    /// [`RunError::AtStop`] when the run is already at its stop time.
    pub fn advance(&mut self) -> Result<Time, RunError> {
        if self.now >= self.stop {
            return Err(RunError::AtStop { stop: self.stop });
        }
        self.step()?;
        self.record(self.now >= self.stop)?;
        if self.real_time_factor > 0.0 {
            let sim = self.now.since(self.start).unwrap_or_default().as_secs_f64();
            let target = sim / self.real_time_factor;
            let elapsed = self.wall.map_or(0.0, |w| w.elapsed().as_secs_f64());
            if target > elapsed {
                std::thread::sleep(std::time::Duration::from_secs_f64(target - elapsed));
            }
        }
        Ok(self.now)
    }

    /// The summary of the run so far (steps, time reached, wall time, rows recorded).
    pub fn summary_so_far(&self) -> Summary {
        let mut s = self.summary.clone();
        s.end_time = self.now;
        s.wall_seconds = self.wall.map_or(0.0, |w| w.elapsed().as_secs_f64());
        let simulated = self.now.since(self.start).unwrap_or_default().as_secs_f64();
        s.real_time_factor = simulated / s.wall_seconds.max(1e-9);
        s.recorded_rows = self.recorders.iter().map(|r| (r.path().display().to_string(), r.rows())).collect();
        s
    }

    /// Writes every buffered row to the recorder files, so that they can be read now.
    pub fn flush_recorders(&mut self) -> Result<(), RunError> {
        for rec in &mut self.recorders {
            rec.flush().map_err(|source| RunError::Recorder { file: rec.path().display().to_string(), source })?;
        }
        Ok(())
    }

    /// Ends a run begun with [`Master::begin`]: the summary is completed, every row is
    /// flushed and every unit terminated (all three are attempted even if one fails; the
    /// first error is returned).
    pub fn finish(&mut self) -> Result<Summary, RunError> {
        self.summary = self.summary_so_far();
        let flushed = self.finish_recorders();
        let terminated = self.terminate();
        flushed?;
        terminated?;
        Ok(self.summary.clone())
    }

    /// Runs from start to stop: [`Master::begin`], [`Master::advance`] to the stop time,
    /// [`Master::finish`]. Recorders write under `out_dir`. On failure every completed row
    /// is on disk, the units are terminated, and the summary so far is available through
    /// [`Master::summary`].
    pub fn run(&mut self, out_dir: &Path, show_progress: bool) -> Result<Summary, RunError> {
        let mut progress = Progress::new(self.start, self.stop, show_progress);
        let result = self.begin(out_dir).and_then(|()| {
            while self.now < self.stop {
                self.advance()?;
                progress.update(self.now);
            }
            progress.finish();
            Ok(())
        });
        let finished = self.finish();
        result?;
        finished
    }
}

fn put<T: Elem>(buf: &mut [T], offset: usize, value: &Value) {
    if let Some(items) = T::from_value(value) {
        for (k, x) in items.into_iter().enumerate() {
            buf[offset + k] = x;
        }
    }
}
