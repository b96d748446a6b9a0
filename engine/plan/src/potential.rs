//! The artificial potential-field baseline of the lift-the-cup comparison (Sec. 2.10.3):
//!
//! `V(p) = 1/2 k_r (d_0 - d(p))^2` if `d(p) < d_0`, else 0,
//!
//! with `d(p)` the smallest point-obstacle distance. Reading (the thesis gives only `V`, and
//! stresses that the potential field "allows for online adaptation"): the hand follows the
//! reference online, one sample at a time, as a first-order tracker
//!
//! `p_i = p_{i-1} + (r_i - r_{i-1}) + k_a (r_{i-1} - p_{i-1}) - grad V(p_{i-1})`,
//!
//! `-grad V = k_r (d_0 - d) grad d` summed over the obstacles, the repulsive step clipped to
//! `max_step`. The start is the reference start; the end is wherever the tracker is at the
//! last sample (an online scheme cannot pin it): [`PotentialResult::end_error`] reports it.

use crate::error::{PlanError, Result};
use crate::obstacle::Obstacle;
use mimic_lte::Trajectory;

/// Gains of the potential field tracker.
#[derive(Debug, Clone, PartialEq)]
pub struct PotentialParams {
    /// Repulsive gain `k_r`.
    pub kr: f64,
    /// Influence distance `d_0`.
    pub d0: f64,
    /// Attraction back to the reference per sample, `k_a in [0, 1]`.
    pub ka: f64,
    /// Largest repulsive step per sample.
    pub max_step: f64,
}

/// The executed path and how far it ends from the goal.
#[derive(Debug, Clone)]
pub struct PotentialResult {
    /// Path on the reference's timestamps.
    pub path: Trajectory,
    /// Distance of the last sample from the reference goal.
    pub end_error: f64,
}

/// Runs the tracker along `reference`.
pub fn potential_field(reference: &Trajectory, obstacles: &[Obstacle], p: &PotentialParams) -> Result<PotentialResult> {
    let (n, m) = (reference.len(), reference.dim());
    for (name, v) in [("kr", p.kr), ("d0", p.d0), ("max_step", p.max_step)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(PlanError::InvalidParameter { name, value: v, reason: "must be finite and > 0" });
        }
    }
    if !(p.ka.is_finite() && (0.0..=1.0).contains(&p.ka)) {
        return Err(PlanError::InvalidParameter { name: "ka", value: p.ka, reason: "must be in [0, 1]" });
    }
    if let Some(o) = obstacles.iter().find(|o| o.dim() != m) {
        return Err(PlanError::DimensionMismatch { expected: m, got: o.dim() });
    }
    let r = reference.points();
    let mut out = r.to_vec();
    let mut grad = vec![0.0; m];
    let mut push = vec![0.0; m];
    let mut prev = vec![0.0; m];
    for i in 1..n {
        push.iter_mut().for_each(|x| *x = 0.0);
        prev.copy_from_slice(&out[(i - 1) * m..i * m]);
        for o in obstacles {
            let d = o.distance_gradient(&prev, &mut grad);
            if d < p.d0 {
                for k in 0..m {
                    push[k] += p.kr * (p.d0 - d) * grad[k];
                }
            }
        }
        let norm = push.iter().map(|x| x * x).sum::<f64>().sqrt();
        let s = if norm > p.max_step { p.max_step / norm } else { 1.0 };
        for k in 0..m {
            out[i * m + k] = prev[k] + (r[i * m + k] - r[(i - 1) * m + k]) + p.ka * (r[(i - 1) * m + k] - prev[k]) + s * push[k];
        }
    }
    let end_error = (0..m).map(|k| (out[(n - 1) * m + k] - r[(n - 1) * m + k]).powi(2)).sum::<f64>().sqrt();
    Ok(PotentialResult { path: Trajectory::new(out, reference.times().to_vec(), m)?, end_error })
}
