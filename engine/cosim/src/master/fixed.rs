//! Fixed-step Jacobi and Gauss-Seidel sweeps, multi-rate, and early return.
//!
//! A sweep sets each due unit's inputs from the exchange buffers, steps it and reads its
//! outputs back. Jacobi starts every unit from the outputs of the last communication point
//! (remote units then step concurrently, through `start_step`); Gauss-Seidel steps them in
//! `order`, each reading the newest outputs of those before it. A unit with its own, longer
//! step starts only at its multiples, and its outputs hold in between. When a unit returns
//! early, the communication step of the whole system is shortened to that time: every unit
//! is restored from state slot 0 and steps again to it.

use super::{Algorithm, Master, RunError};
use crate::time::{Duration, Time};
use crate::unit::StepOutcome;

/// How a sweep ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SweepEnd {
    /// Every unit reached the given time.
    Reached(Time),
    /// A unit discarded the step.
    Discarded { unit: usize },
}

impl Master {
    /// Whether unit `u` starts a step at `t`.
    #[inline]
    fn due(&self, u: usize, t: Time) -> bool {
        let s = self.units[u].step.0;
        s == self.base_step.0 || (t.0 - self.start.0).is_multiple_of(s)
    }

    /// Whether unit `u` ends a step at `t` (its outputs are refreshed then).
    #[inline]
    fn completes(&self, u: usize, t: Time) -> bool {
        let s = self.units[u].step.0;
        s == self.base_step.0 || (t.0 - self.start.0).is_multiple_of(s) || t >= self.stop
    }

    /// One sweep over the units from `t` towards `t + h`. Units whose own step is longer
    /// than the base step start only at their own multiples (multi-rate). Without rollback
    /// this returns as soon as every unit has stepped; early returns are reported through
    /// `self.scratch.reached`.
    pub(crate) fn sweep(&mut self, t: Time, h: u64, gauss_seidel: bool) -> Result<SweepEnd, RunError> {
        let target = Time(t.0 + h);
        let multirate = self.scratch.multirate;
        // Jacobi starts every due unit before waiting for any (remote units then step
        // concurrently); Gauss-Seidel steps them one after the other.
        for k in 0..self.order.len() {
            let u = self.order[k];
            if !self.due(u, t) {
                continue;
            }
            let dt = self.unit_dt(u, t, h, multirate);
            let unit = self.units[u].unit.as_mut();
            if let Err(e) = self.lanes.write(u, unit) {
                return Err(self.unit_error(u, "set inputs", t, e));
            }
            let started = if gauss_seidel { self.units[u].unit.do_step(t, dt).map(Some) } else { self.units[u].unit.start_step(t, dt) };
            self.scratch.outcomes[u] = started.map_err(|e| self.unit_error(u, "do_step", t, e))?;
            if gauss_seidel {
                if let Some(end) = self.take_outcome(u, t, dt)? {
                    return Ok(end);
                }
                if self.completes(u, target) {
                    self.read_unit(u, target)?;
                }
            }
        }
        if !gauss_seidel {
            for k in 0..self.order.len() {
                let u = self.order[k];
                if !self.due(u, t) {
                    continue;
                }
                if self.scratch.outcomes[u].is_none() {
                    let done = self.units[u].unit.finish_step().map_err(|e| self.unit_error(u, "do_step", t, e))?;
                    self.scratch.outcomes[u] = Some(done);
                }
            }
            for k in 0..self.order.len() {
                let u = self.order[k];
                if self.due(u, t) {
                    let dt = self.unit_dt(u, t, h, multirate);
                    if let Some(end) = self.take_outcome(u, t, dt)? {
                        return Ok(end);
                    }
                }
            }
        }
        let reached = self.order.iter().filter(|&&u| self.due(u, t)).map(|&u| self.scratch.reached[u]).min().unwrap_or(target);
        let reached = reached.min(target);
        for k in 0..self.order.len() {
            let u = self.order[k];
            let read_in_sweep = gauss_seidel && self.due(u, t) && self.completes(u, target);
            // An early return (single-rate only) refreshes every output at the early time.
            if reached < target || (!read_in_sweep && self.completes(u, target)) {
                self.read_unit(u, reached)?;
            }
        }
        Ok(SweepEnd::Reached(reached))
    }

    fn unit_dt(&self, u: usize, t: Time, h: u64, multirate: bool) -> Duration {
        if multirate && self.units[u].step != self.base_step { Duration(self.units[u].step.0.min(self.stop.0 - t.0)) } else { Duration(h) }
    }

    /// Records how unit `u`'s step ended in `reached`; `Some` ends the sweep (discard).
    fn take_outcome(&mut self, u: usize, t: Time, dt: Duration) -> Result<Option<SweepEnd>, RunError> {
        let outcome = self.scratch.outcomes[u].take().expect("every due unit has an outcome");
        self.scratch.reached[u] = match outcome {
            StepOutcome::Complete => t + dt,
            StepOutcome::EarlyReturn { last_successful_time } => {
                if last_successful_time <= t || last_successful_time > t + dt {
                    return Err(self.unit_error(
                        u,
                        "do_step",
                        t,
                        crate::unit::UnitError::InvalidState(format!(
                            "early return at {last_successful_time} lies outside the step ({t}, {}]",
                            t + dt
                        )),
                    ));
                }
                last_successful_time
            }
            StepOutcome::Discard { .. } => return Ok(Some(SweepEnd::Discarded { unit: u })),
            StepOutcome::Terminate { at } => {
                if at <= t || at > t + dt {
                    return Err(self.unit_error(
                        u,
                        "do_step",
                        t,
                        crate::unit::UnitError::InvalidState(format!("terminate request at {at} lies outside the step ({t}, {}]", t + dt)),
                    ));
                }
                self.scratch.terminate_requested.get_or_insert(u);
                at
            }
        };
        Ok(None)
    }

    fn read_unit(&mut self, u: usize, at: Time) -> Result<(), RunError> {
        let unit = self.units[u].unit.as_mut();
        if let Err(e) = self.lanes.read(u, unit) {
            return Err(self.unit_error(u, "get outputs", at, e));
        }
        self.check_finite(u, at)
    }

    pub(crate) fn save_all(&mut self, at: Time) -> Result<(), RunError> {
        for u in 0..self.units.len() {
            self.units[u].unit.save_state(0).map_err(|e| self.unit_error(u, "save_state", at, e))?;
        }
        self.lanes.save(&mut self.scratch.lanes);
        Ok(())
    }

    pub(crate) fn restore_all(&mut self, at: Time) -> Result<(), RunError> {
        for u in 0..self.units.len() {
            self.units[u].unit.restore_state(0).map_err(|e| self.unit_error(u, "restore_state", at, e))?;
        }
        self.lanes.restore(&self.scratch.lanes);
        Ok(())
    }

    /// One fixed communication step (Jacobi or Gauss-Seidel). When a unit returns early,
    /// the step of the whole system is shortened to that time: every unit is rolled back
    /// and steps again to it (FMI 3.0 early return).
    pub(crate) fn fixed_step(&mut self) -> Result<Time, RunError> {
        let gs = self.algorithm == Algorithm::GaussSeidel;
        let t = self.now;
        // After an early return the grid is rejoined at the next multiple of the base step.
        let since = t.0 - self.start.0;
        let to_grid = self.base_step.0 - since % self.base_step.0;
        let mut h = to_grid.min(self.stop.0 - t.0);
        let save = self.scratch.save_for_early_return;
        if save {
            self.save_all(t)?;
        }
        loop {
            // A terminate request counts only from the sweep that is kept.
            self.scratch.terminate_requested = None;
            match self.sweep(t, h, gs)? {
                SweepEnd::Discarded { unit } => {
                    return Err(RunError::Discarded { unit: self.units[unit].name.clone(), at: t, algorithm: self.algorithm.name() });
                }
                SweepEnd::Reached(reached) if reached.0 == t.0 + h => break,
                SweepEnd::Reached(reached) => {
                    self.summary.early_returns += 1;
                    let others_beyond = (0..self.units.len()).any(|u| self.scratch.reached[u] > reached);
                    if !others_beyond || !save {
                        h = reached.0 - t.0;
                        break;
                    }
                    self.summary.rejected_steps += 1;
                    self.restore_all(t)?;
                    h = reached.0 - t.0;
                }
            }
        }
        self.now = Time(t.0 + h);
        self.summary.steps += 1;
        self.end_if_terminate_requested();
        self.apply_events()?;
        Ok(self.now)
    }
}
