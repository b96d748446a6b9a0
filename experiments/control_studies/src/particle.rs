//! Fig. 3.5 / Table 3.3: the particle with friction (3.19) under standard LQR and under
//! LQR/LTE cost augmentation, with a push and an obstacle appearing during the run.
//!
//! Reference (ours; the thesis gives only the weights): `x^(t) = (1 - cos(2 pi t / T)) / 2`,
//! `T = 6 s`, from rest at 0 to 1 and back; start `(x, v) = (0, 1)` as in (3.19). The push
//! adds `push` to the velocity after `push_step`; at `obstacle_step` the obstacle `x > surface`
//! over the samples `window` appears and is added to the LTE replanning as the bound
//! `x <= surface - margin`.

use mimic_control::Result;
use mimic_control::lqr_lte::{Replanning, Tracker, TrackerParams};
use std::time::Instant;

/// The study's set-up.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Reference duration `T` (s); samples at the particle's `dt`.
    pub duration: f64,
    /// Steps simulated after the reference's end (at rest).
    pub tail: usize,
    pub push_step: usize,
    pub push: f64,
    /// `None`: no obstacle.
    pub obstacle: Option<Obstacle>,
    pub tracker: TrackerParams,
}

/// An obstacle `x > surface` over `window` (sample range), appearing at `appear_step`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    pub appear_step: usize,
    pub window: (usize, usize),
    pub surface: f64,
    pub margin: f64,
}

impl Default for Obstacle {
    fn default() -> Self {
        Obstacle { appear_step: 150, window: (200, 400), surface: 0.8, margin: 0.02 }
    }
}

impl Default for Config {
    fn default() -> Self {
        Config { duration: 6.0, tail: 150, push_step: 100, push: 0.5, obstacle: None, tracker: TrackerParams::default() }
    }
}

/// The reference positions of [`Config`].
pub fn reference(cfg: &Config) -> Vec<f64> {
    let dt = cfg.tracker.particle.dt;
    let n = (cfg.duration / dt).round() as usize + 1;
    (0..n).map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 * dt / cfg.duration).cos())).collect()
}

/// Per-step record.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    /// Reference `x^` (held after its end), particle `x`, `v`, input `u`, plan `x˘` at the
    /// step's sample, per step (`x`, `v` after the step: row `k` is sample `k + 1`).
    pub x_ref: Vec<f64>,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    pub u: Vec<f64>,
    pub plan_next: Vec<f64>,
    /// Snapshots of the whole plan `(step, plan)` every `snapshot_every` steps.
    pub plans: Vec<(usize, Vec<f64>)>,
    pub compute_ns: Vec<u64>,
}

/// Figures of a run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Summary {
    pub error_before_push: f64,
    /// Largest error in the second after the push and in the last second of the reference.
    pub push_peak: f64,
    pub late_peak: f64,
    pub final_error: f64,
    /// Largest `x` inside the obstacle window (whether or not the obstacle is there).
    pub peak_in_window: f64,
    pub mean_compute_us: f64,
}

/// Runs the study; plan snapshots every `snapshot_every` steps (0: none).
pub fn run(cfg: &Config, snapshot_every: usize) -> Result<Trace> {
    let xr = reference(cfg);
    let n = xr.len();
    let mut tr = Tracker::new(&xr, cfg.tracker.clone())?;
    let pt = cfg.tracker.particle;
    let mut s = [0.0, 1.0];
    let mut out = Trace::default();
    for k in 0..n + cfg.tail {
        if let Some(ob) = cfg.obstacle
            && k == ob.appear_step
        {
            tr.add_upper_bound(ob.window.0, ob.window.1, ob.surface - ob.margin)?;
        }
        let t0 = Instant::now();
        let u = tr.step(s)?;
        out.compute_ns.push(t0.elapsed().as_nanos() as u64);
        out.plan_next.push(tr.plan()[(k + 1).min(n - 1)]);
        if snapshot_every > 0 && k % snapshot_every == 0 && cfg.tracker.augmented {
            out.plans.push((k, tr.plan().to_vec()));
        }
        s = pt.step(s, u);
        if k + 1 == cfg.push_step {
            s[1] += cfg.push;
        }
        out.x_ref.push(xr[(k + 1).min(n - 1)]);
        out.x.push(s[0]);
        out.v.push(s[1]);
        out.u.push(u);
    }
    Ok(out)
}

impl Trace {
    /// The figures for `cfg` (the same the trace was run with).
    pub fn summary(&self, cfg: &Config) -> Summary {
        let n = reference(cfg).len();
        let err = |k: usize| (self.x[k] - self.x_ref[k]).abs();
        let ob = cfg.obstacle.unwrap_or_default();
        // row k holds sample k + 1
        let (w0, w1) = (ob.window.0.saturating_sub(1), ob.window.1.saturating_sub(1));
        let last = self.x.len() - 1;
        Summary {
            error_before_push: err(cfg.push_step.saturating_sub(2)),
            push_peak: (cfg.push_step - 1..cfg.push_step + 99).map(err).fold(0.0, f64::max),
            late_peak: (n - 101..n - 1).map(err).fold(0.0, f64::max),
            final_error: err(last),
            peak_in_window: self.x[w0..w1].iter().cloned().fold(f64::MIN, f64::max),
            mean_compute_us: self.compute_ns.iter().sum::<u64>() as f64 / 1e3 / self.compute_ns.len().max(1) as f64,
        }
    }
}

/// The standard LQR (`augmented = false`) or cost-augmented variant of `cfg`.
pub fn variant(cfg: &Config, augmented: bool, obstacle: bool, replanning: Replanning) -> Config {
    let mut c = cfg.clone();
    c.tracker.augmented = augmented;
    c.tracker.replanning = replanning;
    if !obstacle {
        c.obstacle = None;
    } else if c.obstacle.is_none() {
        c.obstacle = Some(Obstacle::default());
    }
    c
}
