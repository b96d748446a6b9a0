//! Collision avoidance through high-weighted positional constraints with convex hulls
//! (Sec. 2.9.1).
//!
//! The trajectory is split into segments by pins; the spline form of the LTE deformation
//! (`mimic_lte::bounds::SplineLte`, Theorem 1) bounds each segment's *continuous* path by
//! `conv({1}) (+) conv({2})` (2.28): the reference polyline (translated) plus the Bernstein
//! control points of the displacement spline. A convex obstacle `O` is certified clear of the
//! bound `H` by a separating direction `u`:
//!
//! `gap(u) = min_{y in O} u.y - max_{x in H} u.x = -h_O(-u) - h_H(u) > 0`, `||u|| = 1`,
//!
//! (support functions add over the Minkowski sum). For convex sets `max_u gap(u)` is the
//! distance (> 0) or minus the penetration depth (< 0); [`separation`] maximises it over
//! candidate directions with local refinement, so a certificate is always sound, and the best
//! direction gives the penetration vector `d_i = -u (clearance - gap)`. Segment end points
//! are shifted by `eta max(d_i, d_{i-1})`, `eta > 1` (the coupled rule of Sec. 2.9.1), until
//! every segment is certified.

use crate::error::{PlanError, Result};
use crate::obstacle::Obstacle;
use mimic_lte::Trajectory;
use mimic_lte::bounds::{MinkowskiBound, SplineKind, SplineLte};

fn candidates(m: usize) -> Vec<Vec<f64>> {
    if m == 2 {
        (0..128)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 128.0;
                vec![a.cos(), a.sin()]
            })
            .collect()
    } else {
        let k = 400;
        let ga = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        (0..k)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f64 + 0.5) / k as f64;
                let r = (1.0 - z * z).sqrt();
                let th = ga * i as f64;
                vec![r * th.cos(), r * th.sin(), z]
            })
            .collect()
    }
}

fn gap(bound: &MinkowskiBound, o: &Obstacle, u: &[f64]) -> f64 {
    let neg: Vec<f64> = u.iter().map(|x| -x).collect();
    -o.support(&neg) - bound.support(u)
}

/// `(best gap, unit direction u)`: a lower bound of the signed separation between the bound
/// and the obstacle; `gap > 0` certifies that they are disjoint.
pub fn separation(bound: &MinkowskiBound, o: &Obstacle) -> (f64, Vec<f64>) {
    let m = o.dim();
    let mut best = (f64::NEG_INFINITY, vec![0.0; m]);
    for u in candidates(m) {
        let g = gap(bound, o, &u);
        if g > best.0 {
            best = (g, u);
        }
    }
    // local refinement: pattern search on the sphere
    let mut step = if m == 2 { 0.05 } else { 0.15 };
    let mut v = vec![0.0; m];
    while step > 1e-7 {
        let mut improved = false;
        for k in 0..m {
            for s in [-1.0, 1.0] {
                v.copy_from_slice(&best.1);
                v[k] += s * step;
                let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                v.iter_mut().for_each(|x| *x /= nv);
                let g = gap(bound, o, &v);
                if g > best.0 {
                    best = (g, v.clone());
                    improved = true;
                }
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    best
}

/// Parameters of [`avoid_hull`].
#[derive(Debug, Clone, PartialEq)]
pub struct HullParams {
    /// Number of trajectory segments `p` (pins at `round(j (n-1) / p)`).
    pub segments: usize,
    /// Coupling factor `eta > 1`.
    pub eta: f64,
    /// Required certified clearance (`>= 0`).
    pub clearance: f64,
    /// Spline of the deformation (cubic = L2, quintic = L3).
    pub kind: SplineKind,
    /// Shifting rounds cap.
    pub iterations: usize,
}

impl Default for HullParams {
    fn default() -> Self {
        Self { segments: 8, eta: 1.2, clearance: 0.0, kind: SplineKind::MinAcceleration, iterations: 200 }
    }
}

/// A segment bound of the last round of [`avoid_hull`] that is not certified clear of an
/// obstacle: why a result is not `certified`.
#[derive(Debug, Clone, PartialEq)]
pub struct HullViolation {
    /// Segment `j` (between the pins `j` and `j + 1`).
    pub segment: usize,
    /// Index of the obstacle in the slice given to [`avoid_hull`].
    pub obstacle: usize,
    /// Its certified gap (at most the required clearance; negative: the bounds overlap).
    pub gap: f64,
}

/// What [`avoid_hull`] returns.
#[derive(Debug, Clone)]
pub struct HullResult {
    /// The deformed sampling points (`p_i + t + x(t_i)`).
    pub trajectory: Trajectory,
    /// The spline form; `path_point` evaluates the continuous path.
    pub spline: SplineLte,
    /// Every segment bound is separated from every obstacle by at least `clearance`.
    pub certified: bool,
    /// The pairs still closer than `clearance` when the rounds ran out (empty when
    /// `certified`), one per segment bound and obstacle, worst gap first.
    pub violations: Vec<HullViolation>,
    /// Shifting rounds run.
    pub iterations: usize,
    /// The pins `(index, target)` of the last round.
    pub pins: Vec<(usize, Vec<f64>)>,
}

/// Checks every segment bound of `spline` against every obstacle: `min gap`.
pub fn certified_gap(spline: &SplineLte, obstacles: &[Obstacle]) -> f64 {
    let mut worst = f64::INFINITY;
    for (_, _, b) in spline.segment_bounds() {
        for o in obstacles {
            worst = worst.min(separation(&b, o).0);
        }
    }
    worst
}

/// The continuous path at time `t`: the linearly interpolated reference, translated, plus the
/// displacement spline `x(t)`; written to `out (m,)`.
pub fn path_point(reference: &Trajectory, spline: &SplineLte, t: f64, out: &mut [f64]) {
    let m = reference.dim();
    let times = reference.times();
    let n = times.len();
    let k = times.partition_point(|&s| s <= t).clamp(1, n - 1);
    let (t0, t1) = (times[k - 1], times[k]);
    let a = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    spline.eval(t, out);
    let (p0, p1) = (reference.point(k - 1), reference.point(k));
    for (d, o) in out.iter_mut().enumerate().take(m) {
        *o += (1.0 - a) * p0[d] + a * p1[d] + spline.translation()[d];
    }
}

/// Deforms `reference` with high-weighted pins at the segment ends (exact spline limit) until
/// every segment's hull (2.28) is certified clear of every convex obstacle (Sec. 2.9.1).
/// Start and goal stay fixed.
pub fn avoid_hull(reference: &Trajectory, obstacles: &[Obstacle], p: &HullParams) -> Result<HullResult> {
    let (n, m) = (reference.len(), reference.dim());
    if p.segments < 1 || p.segments > n - 1 {
        return Err(PlanError::InvalidParameter { name: "segments", value: p.segments as f64, reason: "needs 1 <= segments <= n - 1" });
    }
    if !(p.eta > 1.0 && p.eta.is_finite()) {
        return Err(PlanError::InvalidParameter { name: "eta", value: p.eta, reason: "needs eta > 1" });
    }
    if !(p.clearance >= 0.0 && p.clearance.is_finite()) {
        return Err(PlanError::InvalidParameter { name: "clearance", value: p.clearance, reason: "needs a finite clearance >= 0" });
    }
    for o in obstacles {
        if o.dim() != m {
            return Err(PlanError::DimensionMismatch { expected: m, got: o.dim() });
        }
    }
    for (which, i) in [("start", 0), ("goal", n - 1)] {
        let d = crate::obstacle::min_distance(obstacles, reference.point(i));
        if d <= p.clearance {
            return Err(PlanError::EndpointInCollision { which, distance: d });
        }
    }
    let idx: Vec<usize> = (0..=p.segments).map(|j| ((j * (n - 1)) as f64 / p.segments as f64).round() as usize).collect();
    let mut pins: Vec<(usize, Vec<f64>)> = idx.iter().map(|&i| (i, reference.point(i).to_vec())).collect();
    let mut it = 0;
    loop {
        let spline = SplineLte::new(reference, p.kind, &pins)?;
        // penetration vector per segment j (between pins j and j + 1)
        let mut dv = vec![vec![0.0; m]; p.segments];
        let mut violations = Vec::new();
        for (a, _, b) in spline.segment_bounds() {
            let j = idx.partition_point(|&k| k <= a).saturating_sub(1).min(p.segments - 1);
            for (k, o) in obstacles.iter().enumerate() {
                let (g, u) = separation(&b, o);
                if g <= p.clearance {
                    violations.push(HullViolation { segment: j, obstacle: k, gap: g });
                    let depth = p.clearance - g + 1e-9;
                    for d in 0..m {
                        dv[j][d] -= u[d] * depth;
                    }
                }
            }
        }
        let clear = violations.is_empty();
        if clear || it >= p.iterations {
            violations.sort_by(|a, b| a.gap.total_cmp(&b.gap));
            return Ok(HullResult { trajectory: spline.trajectory(), spline, certified: clear, violations, iterations: it, pins });
        }
        it += 1;
        let nrm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>();
        for j in 1..p.segments {
            let (l, r) = (&dv[j - 1], &dv[j]);
            let s = if nrm(l) >= nrm(r) { l } else { r };
            for (c, sd) in pins[j].1.iter_mut().zip(s) {
                *c += p.eta * sd;
            }
        }
    }
}
