//! Variable step with rollback: step doubling on the coupling signals.
//!
//! From a saved state at `t`, the system takes one Jacobi step of `h` (result `y_h`), is
//! rolled back, and takes two steps of `h/2` (result `y_h/2`). For zero-order-hold coupling
//! the local error is O(h^2), so `y_h/2 - y_h` estimates the error of the half-step result
//! (Richardson). With `r = max_i |y_h/2,i - y_h,i| / (atol + rtol max(|y_h/2,i|, |y_h,i|))`
//! over every connected output element, the step is accepted when `r <= 1` (keeping the
//! more accurate half-step state) and rejected otherwise (rollback, retry smaller). The next
//! step is `h * clamp(0.9 / sqrt(r), 0.2, 2)`, bounded by `min_step` and `max_step`.

use super::fixed::SweepEnd;
use super::{Algorithm, Master, RunError};
use crate::time::{Duration, Time};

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
            let ratio = self.coupling_error_ratio(rtol, atol);
            if ratio <= 1.0 {
                let grow = if ratio == 0.0 { 2.0 } else { (0.9 / ratio.sqrt()).clamp(0.2, 2.0) };
                self.scratch.variable_step = ((h as f64 * grow) as u64).clamp(min_step.0, max_step.0);
                self.now = Time(t.0 + h);
                self.summary.steps += 1;
                self.apply_events()?;
                return Ok(self.now);
            }
            self.reject(t, &mut h, ratio, min_step)?;
        }
    }

    /// Rolls back and shrinks `h` after a rejected step.
    fn reject(&mut self, t: Time, h: &mut u64, ratio: f64, min_step: Duration) -> Result<(), RunError> {
        self.summary.rejected_steps += 1;
        self.restore_all(t)?;
        if *h <= min_step.0 {
            return Err(RunError::StepTooSmall { at: t, min: min_step, ratio });
        }
        let shrink = (0.9 / ratio.sqrt()).clamp(0.2, 0.5);
        *h = ((*h as f64 * shrink) as u64).max(min_step.0);
        Ok(())
    }

    fn coupling_error_ratio(&self, rtol: f64, atol: f64) -> f64 {
        let now = &self.lanes.f64.signals;
        let full = &self.scratch.y_full;
        self.coupling_f64
            .iter()
            .map(|&i| (now[i] - full[i]).abs() / (atol + rtol * now[i].abs().max(full[i].abs())))
            .fold(0.0, f64::max)
    }
}
