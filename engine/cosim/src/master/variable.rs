//! Variable step with rollback: step doubling on the coupling signals.
//!
//! From a saved state at `t`, the system takes one Jacobi step of `h` (result `y_h`), is
//! rolled back, and takes two steps of `h/2` (result `y_h/2`). The estimate is taken on the
//! connected outputs *without* direct feedthrough (state outputs; all connected outputs if
//! there are none): their local coupling error under zero-order hold is O(h^2), and
//! `e = y_h/2 - y_h` estimates the error of the half-step result. A direct-feedthrough
//! output differs by O(h) between the two only because it samples its inputs at other
//! times, which is no error of the state.
//!
//! The tolerance is per unit of simulated time (error per unit step), so that the local
//! errors of all steps add up to about the tolerance at the end of the run: with
//! `T = stop - start` and `s_i` the largest magnitude signal `i` has had so far,
//! `r = max_i |e_i| / (SAFETY * (atol + rtol * s_i) * h / T)`. The step is accepted when `r <= 1`
//! (keeping the more accurate half-step state) and rejected otherwise (rollback, retry
//! smaller). Since `r` is O(h), the next step is `h * clamp(0.9 / r, 0.2, 2)`, bounded by
//! `min_step` and `max_step`.

use super::fixed::SweepEnd;
use super::{Algorithm, Master, RunError};
use crate::time::{Duration, Time};

/// Fraction of the per-time tolerance one step may use: local errors of an oscillating
/// system add up without damping, and measured end errors with this factor stay below
/// `rtol` times the signal scale (`tests/run_behaviour.rs`).
const SAFETY: f64 = 0.125;

impl Master {
    pub(crate) fn variable_step(&mut self) -> Result<Time, RunError> {
        let Algorithm::Variable { rtol, atol, min_step, max_step } = self.algorithm else {
            unreachable!("variable_step runs only for the variable algorithm");
        };
        let t = self.now;
        let mut h = self.scratch.variable_step.clamp(min_step.0, max_step.0);
        loop {
            let mut limit = self.stop.0 - t.0;
            if let Some(te) = self.next_event_time() {
                limit = limit.min(te.0.saturating_sub(t.0).max(1));
            }
            h = h.min(limit).max(2);
            // A terminate request counts only from the attempt that is accepted.
            self.scratch.terminate_requested = None;
            self.refresh_feedthrough(t)?;
            self.save_all(t)?;
            // One step of h.
            match self.sweep(t, h, false)? {
                SweepEnd::Reached(r) if r.0 == t.0 + h => {}
                SweepEnd::Reached(r) => {
                    self.summary.early_returns += 1;
                    self.restore_all(t)?;
                    h = r.0 - t.0;
                    if h < 2 {
                        h = 2;
                    }
                    continue;
                }
                SweepEnd::Discarded { .. } => {
                    self.reject(t, &mut h, 4.0, min_step)?;
                    continue;
                }
            }
            self.scratch.y_full.copy_from_slice(&self.lanes.f64.signals);
            self.restore_all(t)?;
            // Two steps of h/2.
            let h1 = h / 2;
            let first = self.sweep(t, h1, false)?;
            let second = match first {
                SweepEnd::Reached(r) if r.0 == t.0 + h1 => self.sweep(Time(t.0 + h1), h - h1, false)?,
                other => other,
            };
            match second {
                SweepEnd::Reached(r) if r.0 == t.0 + h => {}
                SweepEnd::Reached(r) => {
                    self.summary.early_returns += 1;
                    self.restore_all(t)?;
                    h = (r.0 - t.0).max(2);
                    continue;
                }
                SweepEnd::Discarded { .. } => {
                    self.reject(t, &mut h, 4.0, min_step)?;
                    continue;
                }
            }
            let per_time = h as f64 / (self.stop.0 - self.start.0).max(1) as f64;
            let ratio = self.coupling_error_ratio(rtol, atol) / (SAFETY * per_time);
            if ratio <= 1.0 {
                let grow = if ratio == 0.0 { 2.0 } else { (0.9 / ratio).clamp(0.2, 2.0) };
                self.update_magnitudes();
                self.scratch.variable_step = ((h as f64 * grow) as u64).clamp(min_step.0, max_step.0);
                self.now = Time(t.0 + h);
                self.summary.steps += 1;
                self.end_if_terminate_requested();
                self.apply_events()?;
                return Ok(self.now);
            }
            self.reject(t, &mut h, ratio, min_step)?;
        }
    }

    /// Brings direct-feedthrough outputs up to date with the inputs at `t` (in graph
    /// order), so that the step-doubling estimate is local: otherwise an output computed
    /// from the inputs of the previous step carries that step's size into the estimate.
    fn refresh_feedthrough(&mut self, t: Time) -> Result<(), RunError> {
        for k in 0..self.order.len() {
            let u = self.order[k];
            if !self.units[u].unit.description().variables.iter().any(|v| !v.depends_on.is_empty()) {
                continue;
            }
            let unit = self.units[u].unit.as_mut();
            if let Err(e) = self.lanes.write(u, unit) {
                return Err(self.unit_error(u, "set inputs", t, e));
            }
            let unit = self.units[u].unit.as_mut();
            if let Err(e) = self.lanes.read(u, unit) {
                return Err(self.unit_error(u, "get outputs", t, e));
            }
        }
        Ok(())
    }

    /// Rolls back and shrinks `h` after a rejected step.
    fn reject(&mut self, t: Time, h: &mut u64, ratio: f64, min_step: Duration) -> Result<(), RunError> {
        self.summary.rejected_steps += 1;
        self.restore_all(t)?;
        if *h <= min_step.0 {
            return Err(RunError::StepTooSmall { at: t, min: min_step, ratio });
        }
        let shrink = (0.9 / ratio).clamp(0.2, 0.5);
        *h = ((*h as f64 * shrink) as u64).max(min_step.0);
        Ok(())
    }

    fn coupling_error_ratio(&mut self, rtol: f64, atol: f64) -> f64 {
        let now = &self.lanes.f64.signals;
        let full = &self.scratch.y_full;
        let mags = &mut self.scratch.magnitude;
        if mags.len() != self.coupling_f64.len() {
            *mags = self.coupling_f64.iter().map(|&i| now[i].abs()).collect();
        }
        self.coupling_f64
            .iter()
            .zip(mags.iter())
            .map(|(&i, &s)| (now[i] - full[i]).abs() / (atol + rtol * s.max(now[i].abs()).max(full[i].abs())))
            .fold(0.0, f64::max)
    }

    /// Largest magnitude seen so far of each coupling signal (the error scale).
    fn update_magnitudes(&mut self) {
        let now = &self.lanes.f64.signals;
        for (s, &i) in self.scratch.magnitude.iter_mut().zip(&self.coupling_f64) {
            *s = s.max(now[i].abs());
        }
    }
}
