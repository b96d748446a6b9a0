//! Collision avoidance through low-weighted positional constraints (Sec. 2.9.2).
//!
//! Every interior sampling point `i` gets a repulsive row (2.32)
//! `beta_w p_i = beta_w (p_i + alpha_w d_i / ||d_i||^gamma_w)` and an attractive row
//! `phi_w p_i = phi_w p_{i,o}` (unmodified) or, bounded (2.33),
//! `phi_w p_i = phi_w (p_i + eps_w (p_{i,o} - p_i) / (1 + ||p_{i,o} - p_i||^2))`; start and goal
//! are pinned with `omega` (Fig. 2.9: `1e6`). The LTE problem (2.4) is factorized once: all rows
//! keep their weights, only their targets (and, for `zeta_w > 0`, `Delta` by (2.34)) change
//! each iteration, so an iteration is one `set_target` + `solve_into` (no refactorization).
//!
//! Readings (see `docs/planning.md`): the two rows of one point are merged into the single
//! equivalent least-squares row of weight `w = sqrt(beta^2 + phi^2)` and target
//! `(beta^2 C1 + phi^2 C2) / w^2` (same minimiser); `d_i` is the signed distance times its
//! gradient, measured from the obstacle inflated by `margin`, and acts only within
//! `influence` of the inflated surface; the repulsive shift is clipped to `max_step`.
//! With `segment_distance` (modified approach) `d_i` is replaced by `d_hat_i`, the distance to
//! the segment `p_i + alpha_l (p_{i+1} - p_i)`.

use crate::error::{PlanError, Result};
use crate::obstacle::Obstacle;
use mimic_lte::{Constraint, ConstraintId, LteProblem, LteSolver, OperatorSpec, Trajectory, WeightedSolver};

/// Tuning of the force field (defaults follow Fig. 2.9 where it gives a value).
#[derive(Debug, Clone, PartialEq)]
pub struct FieldParams {
    /// `alpha_w`: strength of the repulsion.
    pub alpha: f64,
    /// `beta_w`: weight of the repulsive row.
    pub beta: f64,
    /// `gamma_w`: the shift decays as `||d||^(1 - gamma_w)`.
    pub gamma: f64,
    /// `phi_w`: weight of the attractive row.
    pub phi: f64,
    /// `eps_w` of (2.33); `None` = unmodified attraction to `p_{i,o}`.
    pub epsilon: Option<f64>,
    /// `zeta_w` of (2.34), blending of the Laplacian coordinates, in `[0, 1]`.
    pub zeta: f64,
    /// Weight of the start/goal pins.
    pub omega: f64,
    /// Clearance kept from every obstacle surface.
    pub margin: f64,
    /// Repulsion acts where the distance to the inflated obstacle is below this.
    pub influence: f64,
    /// Largest repulsive shift per point and iteration.
    pub max_step: f64,
    /// Iteration cap.
    pub iterations: usize,
    /// Stop when no point moves more than this in one iteration.
    pub tolerance: f64,
    /// Modified approach: distances to segments `d_hat_i` instead of points.
    pub segment_distance: bool,
}

impl Default for FieldParams {
    fn default() -> Self {
        Self {
            alpha: 0.05,
            beta: 0.05,
            gamma: 2.0,
            phi: 0.002,
            epsilon: None,
            zeta: 0.0,
            omega: 1e6,
            margin: 0.0,
            influence: f64::INFINITY,
            max_step: 0.05,
            iterations: 2000,
            tolerance: 1e-9,
            segment_distance: false,
        }
    }
}

/// What [`avoid`] returns.
#[derive(Debug, Clone)]
pub struct FieldResult {
    /// The deformed trajectory.
    pub trajectory: Trajectory,
    /// Iterations run.
    pub iterations: usize,
    /// Largest point motion in the last iteration.
    pub last_motion: f64,
}

fn check(name: &'static str, value: f64, ok: bool) -> Result<()> {
    if ok && !value.is_nan() { Ok(()) } else { Err(PlanError::InvalidParameter { name, value, reason: "out of range" }) }
}

/// Deforms `reference` away from `obstacles` by iterating the force-field LTE (2.32)-(2.34)
/// with the graph Laplacian (uniform umbrella). Start and goal stay pinned.
pub fn avoid(reference: &Trajectory, obstacles: &[Obstacle], p: &FieldParams) -> Result<FieldResult> {
    let mut field = ForceField::new(reference, p)?;
    field.check_obstacles(obstacles)?;
    let m = reference.dim();
    let mut last_motion = f64::INFINITY;
    let mut it = 0;
    while it < p.iterations {
        it += 1;
        last_motion = field.iterate(obstacles)?;
        if last_motion <= p.tolerance {
            break;
        }
    }
    Ok(FieldResult { trajectory: Trajectory::new(field.path().to_vec(), reference.times().to_vec(), m)?, iterations: it, last_motion })
}

/// The force-field iteration with its LTE solver factorized once: the per-step core of a
/// reactive avoider. [`ForceField::iterate`] runs one iteration of (2.32)-(2.34) against the
/// obstacles given *now* (they may move between calls) and allocates nothing.
#[derive(Debug)]
pub struct ForceField {
    p: FieldParams,
    n: usize,
    m: usize,
    w: f64,
    w2: f64,
    solver: WeightedSolver,
    ids: Vec<ConstraintId>,
    delta_o: Vec<f64>,
    orig: Vec<f64>,
    cur: Vec<f64>,
    next: Vec<f64>,
    c1: Vec<f64>,
    c2: Vec<f64>,
    tgt: Vec<f64>,
    g: Vec<f64>,
    x: Vec<f64>,
    shift: Vec<f64>,
    mid: Vec<f64>,
}

impl ForceField {
    /// Validates the parameters and factorizes the LTE system once.
    pub fn new(reference: &Trajectory, p: &FieldParams) -> Result<Self> {
        let (n, m) = (reference.len(), reference.dim());
        check("alpha", p.alpha, p.alpha >= 0.0 && p.alpha.is_finite())?;
        check("beta", p.beta, p.beta > 0.0 && p.beta.is_finite())?;
        check("gamma", p.gamma, p.gamma.is_finite())?;
        check("phi", p.phi, p.phi >= 0.0 && p.phi.is_finite())?;
        check("zeta", p.zeta, (0.0..=1.0).contains(&p.zeta))?;
        check("omega", p.omega, p.omega > 0.0 && p.omega.is_finite())?;
        check("margin", p.margin, p.margin >= 0.0 && p.margin.is_finite())?;
        check("influence", p.influence, p.influence > 0.0)?;
        check("max_step", p.max_step, p.max_step > 0.0 && p.max_step.is_finite())?;
        check("tolerance", p.tolerance, p.tolerance >= 0.0)?;
        if let Some(e) = p.epsilon {
            check("epsilon", e, e >= 0.0 && e.is_finite())?;
        }
        let spec = OperatorSpec::laplacian();
        let mut problem = LteProblem::new(reference.clone(), spec)?;
        let pin =
            |i: usize| Constraint::Linear { entries: vec![(i, p.omega)], target: reference.point(i).iter().map(|x| x * p.omega).collect() };
        problem.add(pin(0))?;
        problem.add(pin(n - 1))?;
        let w2 = p.beta * p.beta + p.phi * p.phi;
        let w = w2.sqrt();
        let mut ids: Vec<ConstraintId> = Vec::with_capacity(n);
        for i in 1..n - 1 {
            ids.push(
                problem.add(Constraint::Linear { entries: vec![(i, w)], target: reference.point(i).iter().map(|x| x * w).collect() })?,
            );
        }
        let solver = problem.weighted(1.0)?;
        let delta_o = solver.delta().to_vec();
        let orig = reference.points().to_vec();
        Ok(Self {
            p: p.clone(),
            n,
            m,
            w,
            w2,
            solver,
            ids,
            delta_o,
            cur: orig.clone(),
            next: orig.clone(),
            orig,
            c1: vec![0.0; m],
            c2: vec![0.0; m],
            tgt: vec![0.0; m],
            g: vec![0.0; m],
            x: vec![0.0; m],
            shift: vec![0.0; m],
            mid: vec![0.0; m],
        })
    }

    /// Checks obstacle dimensions and that start and goal lie outside every obstacle.
    pub fn check_obstacles(&self, obstacles: &[Obstacle]) -> Result<()> {
        for o in obstacles {
            if o.dim() != self.m {
                return Err(PlanError::DimensionMismatch { expected: self.m, got: o.dim() });
            }
        }
        let m = self.m;
        for (which, i) in [("start", 0), ("goal", self.n - 1)] {
            let d = crate::obstacle::min_distance(obstacles, &self.orig[i * m..(i + 1) * m]);
            if d <= 0.0 {
                return Err(PlanError::EndpointInCollision { which, distance: d });
            }
        }
        Ok(())
    }

    /// The current deformed path `(n, m)`.
    pub fn path(&self) -> &[f64] {
        &self.cur
    }

    /// Back to the reference.
    pub fn reset(&mut self) {
        self.cur.copy_from_slice(&self.orig);
    }

    /// One iteration against `obstacles` (dimensions as checked by
    /// [`ForceField::check_obstacles`]); returns the largest point motion.
    pub fn iterate(&mut self, obstacles: &[Obstacle]) -> Result<f64> {
        let (n, m, w, w2) = (self.n, self.m, self.w, self.w2);
        let p = &self.p;
        let cur = &self.cur;
        let (c1, c2, tgt, g, x, shift, mid) =
            (&mut self.c1, &mut self.c2, &mut self.tgt, &mut self.g, &mut self.x, &mut self.shift, &mut self.mid);
        for (k, &id) in self.ids.iter().enumerate() {
            let i = k + 1;
            let pi = &cur[i * m..(i + 1) * m];
            // repulsion (2.32): C1 = p_i + alpha d / ||d||^gamma, summed over obstacles
            c1.copy_from_slice(pi);
            shift.iter_mut().for_each(|v| *v = 0.0);
            let seg = p.segment_distance && i + 1 < n;
            let len = if seg {
                let q = &cur[(i + 1) * m..(i + 2) * m];
                (0..m).map(|d| (q[d] - pi[d]).powi(2)).sum::<f64>().sqrt()
            } else {
                0.0
            };
            // midpoint and half length of the segment (the point itself without segments)
            for d in 0..m {
                mid[d] = if seg { 0.5 * (pi[d] + cur[(i + 1) * m + d]) } else { pi[d] };
            }
            let half = 0.5 * len;
            for o in obstacles {
                // Exact cull: the segment lies within `half` of its midpoint, the obstacle
                // within its bounding ball, so beyond `radius + margin + influence + half` no
                // point of the segment feels the obstacle.
                let (bc, br) = o.bounding_ball();
                let reach = br + p.margin + p.influence + half;
                if (0..m).map(|d| (mid[d] - bc[d]).powi(2)).sum::<f64>() >= reach * reach {
                    continue;
                }
                let s = if seg {
                    let q = &cur[(i + 1) * m..(i + 2) * m];
                    // The signed distance is 1-Lipschitz, so along the segment it is at least
                    // (s(p) + s(q) - |pq|) / 2: far segments skip the golden-section search of
                    // boxes, capsules and meshes (an exact skip, the repulsion there is zero
                    // anyway; spheres have a closed form).
                    if !matches!(o, Obstacle::Sphere { .. }) && 0.5 * (o.distance(pi) + o.distance(q) - len) - p.margin >= p.influence {
                        continue;
                    }
                    let (ds, t) = o.segment_distance(pi, q);
                    if ds - p.margin >= p.influence {
                        continue; // no repulsion: skip the gradient
                    }
                    for d in 0..m {
                        x[d] = pi[d] + t * (q[d] - pi[d]);
                    }
                    o.distance_gradient(x, g)
                } else {
                    if o.distance(pi) - p.margin >= p.influence {
                        continue;
                    }
                    o.distance_gradient(pi, g)
                } - p.margin;
                if s >= p.influence {
                    continue;
                }
                let mag = p.alpha * s.max(1e-9).powf(1.0 - p.gamma);
                for d in 0..m {
                    shift[d] += mag * g[d];
                }
            }
            let sn = shift.iter().map(|v| v * v).sum::<f64>().sqrt();
            let scale = if sn > p.max_step { p.max_step / sn } else { 1.0 };
            for d in 0..m {
                c1[d] += scale * shift[d];
            }
            // attraction: p_{i,o} or the bounded form (2.33)
            let po = &self.orig[i * m..(i + 1) * m];
            match p.epsilon {
                None => c2.copy_from_slice(po),
                Some(eps) => {
                    let e2: f64 = (0..m).map(|d| (po[d] - pi[d]).powi(2)).sum();
                    for d in 0..m {
                        c2[d] = pi[d] + eps * (po[d] - pi[d]) / (1.0 + e2);
                    }
                }
            }
            for d in 0..m {
                tgt[d] = w * (p.beta * p.beta * c1[d] + p.phi * p.phi * c2[d]) / w2;
            }
            self.solver.set_target(id, tgt)?;
        }
        if p.zeta > 0.0 {
            // (2.34): Delta = (1 - zeta) Delta_o + zeta Delta_d, Delta_d of the current path
            // uniform umbrella rows (n of them): p_r - mean of its neighbours
            let delta = self.solver.delta_mut();
            for r in 0..n {
                for d in 0..m {
                    let nb = match (r.checked_sub(1), (r + 1 < n).then_some(r + 1)) {
                        (Some(a), Some(b)) => 0.5 * (cur[a * m + d] + cur[b * m + d]),
                        (Some(a), None) | (None, Some(a)) => cur[a * m + d],
                        (None, None) => cur[r * m + d],
                    };
                    let dd = cur[r * m + d] - nb;
                    delta[r * m + d] = (1.0 - p.zeta) * self.delta_o[r * m + d] + p.zeta * dd;
                }
            }
        }
        self.solver.solve_into(&mut self.next)?;
        let motion = self.cur.iter().zip(&self.next).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        std::mem::swap(&mut self.cur, &mut self.next);
        Ok(motion)
    }
}
