//! Spatial and temporal bounds of the integral curves (thesis Sec. 3.7, "Bounding volume"
//! (3.33)-(3.35) and "Spatial bounds approximation" (3.36)).
//!
//! Offsets `d_i` are measured on the mid hyperplane `h_i` of segment `i` from its mid point
//! `p_{m,i}`, with `l1 = |p_{i+1} - p_i| / 2`, `l2 = |p_{i+2} - p_{i+1}| / 2`:
//!
//! ```text
//! d_{i+1,1} = max(d_1 / cos g + l2 tan g,  l1 sin g)            (3.33)  outer side
//! d_{i+1,2} = max(l2 tan g,  d_2 cos g + l1 sin g)              (3.34)  inner side
//! d_{i+1}   = max(d'_1, d'_2),   d_{i+1} / d_i >= 1             (3.35)
//! ```
//!
//! Reading: for a worst case `d_i` both sides start at `d_1 = d_2 = d_i`; the ratio condition
//! of (3.35) is enforced as `d_{i+1} >= d_i`.
//!
//! Temporal bounds from `h_i` to `h_{i+1}`: `d_u = l1 cos g + l2 + d sin g`,
//! `d_l = l1 cos g + l2 - d sin g`, `v_u = max(|v_i| cos g + d kappa_i sin g, |v_{i+1}|)`,
//! `v_l = min(|v_i| cos g - d kappa_i sin g, |v_{i+1}|)`, `t_u = d_u / v_l`, `t_l = d_l / v_u`
//! (with `d_{m,i} = d`, the offset on `h_i`).
//!
//! Tube (3.36): `d_{m,s} ~ d_{m,1} prod exp(-kappa_i |p_{m,i+1} - p_{m,i}| / |v_i|)`, the
//! product over the transitions `h_i -> h_{i+1}` passed before `h_s` (our reading of the
//! product's upper index); valid for `gamma_i ~ 0` and `|v_{i+1}| ~ |v_i|`.
//!
//! Between `h_i` and `h_{i+1}` the blend acts with a strength between `kappa_i` and
//! `kappa_{i+1}` and a speed between `|v_i|` and `|v_{i+1}|`, so (3.36) is exact only for
//! constant strength and speed (measured: ratio 1.000001); [`PlField::tube_radius_conservative`]
//! uses `min(kappa_i, kappa_{i+1})` and `max(|v_i|, |v_{i+1}|)` instead, an upper bound for
//! collinear segments with any strengths and speeds (ours, not the thesis').

use super::PlField;
use super::error::{PlError, Result};

/// (3.33)-(3.35): the worst-case offset on `h_{i+1}` for offset `d` on `h_i`.
pub fn propagate_offset(gamma: f64, l1: f64, l2: f64, d: f64) -> f64 {
    let (s, c, t) = (gamma.sin(), gamma.cos(), gamma.tan());
    let outer = (d / c + l2 * t).max(l1 * s);
    let inner = (l2 * t).max(d * c + l1 * s);
    outer.max(inner).max(d)
}

/// Minimal and maximal time from `h_i` to `h_{i+1}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransitionTime {
    pub lower: f64,
    /// Infinite when the lower velocity bound is not positive (outside (3.30)).
    pub upper: f64,
}

impl PlField {
    /// `|p_{m,i+1} - p_{m,i}| = |p_{i+2} - p_i| / 2`.
    fn mid_distance(&self, i: usize) -> f64 {
        let (a, c) = (self.point(i), self.point(i + 2));
        0.5 * a.iter().zip(c).map(|(a, c)| (c - a).powi(2)).sum::<f64>().sqrt()
    }

    fn check_offset(d: f64) -> Result<()> {
        if d.is_finite() && d >= 0.0 {
            Ok(())
        } else {
            Err(PlError::Parameter { what: "offset", value: d, reason: "must be finite and >= 0" })
        }
    }

    /// The conservative bounding volume (3.33)-(3.35): the worst-case offset from `p_{m,i}`
    /// on every mid plane `h_i` (`n - 1` values) for an offset `d0` on `h_0`.
    pub fn bounding_volume(&self, d0: f64) -> Result<Vec<f64>> {
        Self::check_offset(d0)?;
        let mut out = Vec::with_capacity(self.segments());
        out.push(d0);
        for i in 0..self.segments() - 1 {
            let l1 = 0.5 * self.segment_length(i);
            let l2 = 0.5 * self.segment_length(i + 1);
            let next = propagate_offset(self.gamma(i), l1, l2, out[i]);
            out.push(next);
        }
        Ok(out)
    }

    /// The temporal bounds of the transition `h_i -> h_{i+1}` for offset `d` on `h_i`.
    pub fn transition_time(&self, i: usize, d: f64) -> Result<TransitionTime> {
        Self::check_offset(d)?;
        if i + 1 >= self.segments() {
            return Err(PlError::Parameter { what: "transition", value: i as f64, reason: "must be below the number of segments - 1" });
        }
        let g = self.gamma(i);
        let (s, c) = (g.sin(), g.cos());
        let (l1, l2) = (0.5 * self.segment_length(i), 0.5 * self.segment_length(i + 1));
        let (v1, v2, k) = (self.parallel_speed(i), self.parallel_speed(i + 1), self.kappa()[i]);
        let du = l1 * c + l2 + d * s;
        let dl = l1 * c + l2 - d * s;
        let vu = (v1 * c + d * k * s).max(v2);
        let vl = (v1 * c - d * k * s).min(v2);
        Ok(TransitionTime { lower: dl.max(0.0) / vu, upper: if vl > 0.0 { du / vl } else { f64::INFINITY } })
    }

    /// The tube radius of the spatial-bound approximation (3.36) on every mid plane `h_s`
    /// (`n - 1` values) for a start offset `d1` on `h_0`.
    pub fn tube_radius(&self, d1: f64) -> Result<Vec<f64>> {
        Self::check_offset(d1)?;
        let mut out = Vec::with_capacity(self.segments());
        out.push(d1);
        for i in 0..self.segments() - 1 {
            let dt = self.mid_distance(i) / self.parallel_speed(i);
            out.push(out[i] * (-self.kappa()[i] * dt).exp());
        }
        Ok(out)
    }

    /// The conservative variant of (3.36) (see the module doc): per transition
    /// `exp(-min(kappa_i, kappa_{i+1}) |p_{m,i+1} - p_{m,i}| / max(|v_i|, |v_{i+1}|))`.
    pub fn tube_radius_conservative(&self, d1: f64) -> Result<Vec<f64>> {
        Self::check_offset(d1)?;
        let mut out = Vec::with_capacity(self.segments());
        out.push(d1);
        for i in 0..self.segments() - 1 {
            let k = self.kappa()[i].min(self.kappa()[i + 1]);
            let v = self.parallel_speed(i).max(self.parallel_speed(i + 1));
            out.push(out[i] * (-k * self.mid_distance(i) / v).exp());
        }
        Ok(out)
    }
}
