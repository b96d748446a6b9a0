//! Torque bound of a deformed trajectory without simulating it (thesis Sec. 3.5, Theorem 3).
//!
//! With `|M| <= m_max`, `|C| <= c_max |qd|`, `|g| <= g_max`, `|Jdot| <= j_max` and
//! `|J^+|_2 <= s_max = 1 / sigma_min` (3.20)-(3.23), the joint torques of a motion with task
//! velocity `|xd| <= v` and acceleration `|xdd| <= a` satisfy
//!
//! ```text
//! |tau| <= m_max s_max (a + j_max s_max v) + c_max s_max^2 v^2 + g_max = tau_max
//! ```
//!
//! and for an additive deformation written as a Bernstein curve `sum_k a_k B^l_k(s)`,
//! `s = t / T` in `[0, 1]`, the bounds (3.24)
//!
//! ```text
//! v <= xd_max  + (l / T)          max_k |a_{k+1} - a_k|
//! a <= xdd_max + (l (l - 1) / T^2) max_k |a_{k+2} - 2 a_{k+1} + a_k|
//! ```
//!
//! follow from the non-negativity of the Bernstein basis (`xd_max`, `xdd_max`: bounds of the
//! undeformed part {1}). The thesis writes (3.24) in the curve parameter; the `1 / T`,
//! `1 / T^2` factors convert to time derivatives over a segment of duration `T`.

use crate::error::{ControlError, Result};

/// The robot's constants of Theorem 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicsBounds {
    /// `|M(q)| <= m_max`.
    pub m_max: f64,
    /// `|C(q, qd)| <= c_max |qd|`.
    pub c_max: f64,
    /// `|g(q)| <= g_max`.
    pub g_max: f64,
    /// `|Jdot| <= j_max`.
    pub j_max: f64,
    /// `|J^+|_2 <= s_max = 1 / sigma_min` (finite away from singularities).
    pub s_max: f64,
}

impl DynamicsBounds {
    /// `tau_max` for task speed bound `v` and acceleration bound `a` (Theorem 3).
    pub fn tau_max(&self, v: f64, a: f64) -> Result<f64> {
        let all = [self.m_max, self.c_max, self.g_max, self.j_max, self.s_max, v, a];
        if all.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
            return Err(ControlError::Parameter("torque-bound constants and v, a must be finite and >= 0".into()));
        }
        let s = self.s_max;
        Ok(self.m_max * s * (a + self.j_max * s * v) + self.c_max * s * s * v * v + self.g_max)
    }
}

fn dist(a: &[f64], b: &[f64], c: Option<&[f64]>) -> f64 {
    match c {
        None => a.iter().zip(b).map(|(x, y)| (y - x) * (y - x)).sum::<f64>().sqrt(),
        Some(c) => a.iter().zip(b).zip(c).map(|((x, y), z)| (z - 2.0 * y + x).powi(2)).sum::<f64>().sqrt(),
    }
}

/// Bounds `(v, a)` of (3.24) on the speed and acceleration of the Bernstein deformation with
/// control points `points` (degree `l = points.len() - 1`, all of one dimension) over duration `T`,
/// added to the bounds `xd_max`, `xdd_max` of the undeformed part.
pub fn bernstein_bounds(points: &[Vec<f64>], duration: f64, xd_max: f64, xdd_max: f64) -> Result<(f64, f64)> {
    if points.is_empty() {
        return Err(ControlError::Parameter("a Bernstein curve needs at least one control point".into()));
    }
    if !(duration.is_finite() && duration > 0.0) {
        return Err(ControlError::Parameter(format!("duration must be > 0, got {duration}")));
    }
    let d = points[0].len();
    if points.iter().any(|p| p.len() != d) {
        return Err(crate::error::dim("control point", d, "mixed sizes"));
    }
    if points.iter().flatten().any(|x| !x.is_finite()) {
        return Err(ControlError::NonFinite("control points"));
    }
    let l = (points.len() - 1) as f64;
    let dv = points.windows(2).map(|w| dist(&w[0], &w[1], None)).fold(0.0, f64::max);
    let da = points.windows(3).map(|w| dist(&w[0], &w[1], Some(&w[2]))).fold(0.0, f64::max);
    Ok((xd_max + l / duration * dv, xdd_max + l * (l - 1.0) / (duration * duration) * da))
}

/// Theorem 3 as a check: `(tau_max, tau_max <= tau_limit)` for the deformation `points`.
pub fn deformation_respects_torque(
    bounds: &DynamicsBounds,
    points: &[Vec<f64>],
    duration: f64,
    xd_max: f64,
    xdd_max: f64,
    tau_limit: f64,
) -> Result<(f64, bool)> {
    let (v, a) = bernstein_bounds(points, duration, xd_max, xdd_max)?;
    let t = bounds.tau_max(v, a)?;
    Ok((t, t <= tau_limit))
}
