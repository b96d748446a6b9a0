//! Elastic Strips baseline (Sec. 2.9.2, "Relation to Elastic Strips", (2.35)): gradient
//! descent `p_i <- p_i + F_i^int + F_i^ext` on the interior points, ends fixed, with
//!
//! `F_i^int = k_c ( d_{i-1} / (d_{i-1} + d_i) (p_{i+1} - p_{i-1}) - (p_i - p_{i-1}) )`,
//! `d_i = ||p_{i+1} - p_i||` (2.35), and `F_i^ext = k_r (d_0 - ||d_i||) d_i / ||d_i||` for
//! `||d_i|| < d_0`, else 0, with `d_i` the signed distance times its gradient.

use crate::error::{PlanError, Result};
use crate::obstacle::Obstacle;
use mimic_lte::Trajectory;

/// Elastic Strips gains (Fig. 2.9: `k_c = 0.05`, `k_r = 0.02`, `d_0 = 3` in its units).
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticParams {
    pub kc: f64,
    pub kr: f64,
    pub d0: f64,
    pub iterations: usize,
}

impl Default for ElasticParams {
    fn default() -> Self {
        Self { kc: 0.05, kr: 0.02, d0: 3.0, iterations: 2000 }
    }
}

/// Runs the Elastic Strips iteration on `reference`.
pub fn elastic_strips(reference: &Trajectory, obstacles: &[Obstacle], p: &ElasticParams) -> Result<Trajectory> {
    let (n, m) = (reference.len(), reference.dim());
    for (name, v) in [("kc", p.kc), ("kr", p.kr), ("d0", p.d0)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(PlanError::InvalidParameter { name, value: v, reason: "needs a finite value >= 0" });
        }
    }
    for o in obstacles {
        if o.dim() != m {
            return Err(PlanError::DimensionMismatch { expected: m, got: o.dim() });
        }
    }
    let mut cur = reference.points().to_vec();
    let mut next = cur.clone();
    let mut g = vec![0.0; m];
    let dist = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
    for _ in 0..p.iterations {
        for i in 1..n - 1 {
            let (pm, pi, pp) = (&cur[(i - 1) * m..i * m], &cur[i * m..(i + 1) * m], &cur[(i + 1) * m..(i + 2) * m]);
            let (dm, dp) = (dist(pm, pi), dist(pi, pp));
            let s = if dm + dp > 0.0 { dm / (dm + dp) } else { 0.5 };
            for d in 0..m {
                next[i * m + d] = pi[d] + p.kc * (s * (pp[d] - pm[d]) - (pi[d] - pm[d]));
            }
            for o in obstacles {
                let dd = o.distance_gradient(pi, &mut g);
                if dd < p.d0 {
                    for d in 0..m {
                        next[i * m + d] += p.kr * (p.d0 - dd) * g[d];
                    }
                }
            }
        }
        std::mem::swap(&mut cur, &mut next);
        next.copy_from_slice(&cur);
    }
    Ok(Trajectory::new(cur, reference.times().to_vec(), m)?)
}
