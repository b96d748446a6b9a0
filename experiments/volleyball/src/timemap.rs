//! The temporal adaptation of the reference (thesis Sec. 2.10.1: execution starts right after
//! the estimate, so the reference is adapted "not only in the spatial but also the temporal
//! domain"): real time `t` -> reference time `tau`, linear on each phase,
//!
//! ```text
//! tau(t) = 0                                  t <= t_start   (holding the rest pose)
//!        = (t - t_start) tau_hit / (t_hit - t_start)   up to the hit
//!        = tau_hit + (t - t_hit)              after it (the return keeps its duration)
//! ```

/// Piecewise-linear map from simulation time to reference time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeMap {
    pub t_start: f64,
    pub t_hit: f64,
    pub tau_hit: f64,
    pub tau_end: f64,
}

impl TimeMap {
    /// `d tau / d t` during the reach.
    pub fn reach_rate(&self) -> f64 {
        self.tau_hit / (self.t_hit - self.t_start)
    }

    /// End of the motion in simulation time.
    pub fn t_end(&self) -> f64 {
        self.t_hit + (self.tau_end - self.tau_hit)
    }

    /// `(tau, d tau / d t)` at `t`.
    pub fn tau(&self, t: f64) -> (f64, f64) {
        if t <= self.t_start {
            (0.0, 0.0)
        } else if t <= self.t_hit {
            ((t - self.t_start) * self.reach_rate(), self.reach_rate())
        } else if t <= self.t_end() {
            (self.tau_hit + (t - self.t_hit), 1.0)
        } else {
            (self.tau_end, 0.0)
        }
    }

    /// Simulation time of reference time `tau` (inverse of [`TimeMap::tau`] on the motion).
    pub fn time_of(&self, tau: f64) -> f64 {
        if tau <= self.tau_hit { self.t_start + tau / self.reach_rate() } else { self.t_hit + (tau - self.tau_hit) }
    }
}
