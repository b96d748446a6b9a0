//! The LTE distance metric (2.36)-(2.38) and the optimal continuation of a tree branch used by
//! the task-space bias (2.39).
//!
//! With `e_i = p_{i,s} - p_i` the deviation of tree point `i` from the reference point `i`,
//! the backward-difference velocity and acceleration rows `c_i1 = p_i - p_{i-1}`,
//! `c_i2 = p_i - 2 p_{i-1} + p_{i-2}` (Sec. 2.4, unscaled by `dt`, equitemporal points) give
//!
//! `dist(p_i, p_{i,s}) = w1 ||e_i - e_{i-1}||^2 + w2 ||e_i - 2 e_{i-1} + e_{i-2}||^2`   (2.38)
//!
//! (the acceleration term from `i = 2` on, as `L2` has `n - 2` rows), and
//! `d_sum = sum_i dist = w1 ||L1 E||^2 + w2 ||L2 E||^2` (2.37).
//!
//! **Optimal continuation (the LTE solve of (2.39)).** For a branch fixed up to index `l`,
//! the LTE solution `P_s = [W1 L1; W2 L2; Omega P_bar]^+ [W1 Delta1; W2 Delta2; Omega C_bar]`
//! with the branch and the goal pinned depends only on the last two branch points (every row
//! touching a free point touches at most `p_{l-1}, p_l` of the branch), and it is linear in
//! their deviations because the reference itself has zero residual:
//!
//! `p_hat_{l+k} = r_{l+k} + a_{l,k} e_l + b_{l,k} e_{l-1}`,  `k = 1, 2, ..`
//!
//! with scalar `a`, `b` (the rows act on each coordinate alike). The coefficients are computed
//! once per planner with `mimic-lte` (one eliminated solver per `l`, two targets each), so a
//! branch extension costs `O(m)` instead of an `O(n)` solve. Reading: `Omega = 1e6` of Table 2.2
//! is taken in its exact limit (`EliminatedSolver`, pins met exactly).

use mimic_lte::{LteProblem, LteSolver, Operator, OperatorSpec, Trajectory};

use crate::error::{PlanError, Result};

/// The metric (2.38) on a fixed reference, with continuation coefficients for `sigma` points.
#[derive(Debug, Clone)]
pub struct LteMetric {
    n: usize,
    m: usize,
    w1: f64,
    w2: f64,
    reference: Vec<f64>,
    sigma: usize,
    /// `(n, sigma)`: `a_{l,k}` at `[l * sigma + k - 1]`.
    a: Vec<f64>,
    /// `(n, sigma)`: `b_{l,k}`.
    b: Vec<f64>,
}

impl LteMetric {
    /// Builds the metric for `reference (n, m)` with weights `w1`, `w2` (Table 2.2: 0.1, 1) and
    /// continuation coefficients for up to `sigma >= 1` points ahead.
    pub fn new(reference: &Trajectory, w1: f64, w2: f64, sigma: usize) -> Result<Self> {
        let (n, m) = (reference.len(), reference.dim());
        for (name, v) in [("w1", w1), ("w2", w2)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PlanError::InvalidParameter { name, value: v, reason: "metric weights must be finite and >= 0" });
            }
        }
        if w1 + w2 <= 0.0 {
            return Err(PlanError::InvalidParameter { name: "w1 + w2", value: w1 + w2, reason: "at least one metric weight must be > 0" });
        }
        if sigma == 0 {
            return Err(PlanError::InvalidParameter {
                name: "sigma",
                value: 0.0,
                reason: "the expansion needs at least one point (sigma >= 1)",
            });
        }
        if n < 3 {
            return Err(PlanError::InvalidParameter {
                name: "n",
                value: n as f64,
                reason: "the reference needs at least 3 sampling points",
            });
        }
        let mut a = vec![0.0; n * sigma];
        let mut b = vec![0.0; n * sigma];
        // Zero reference in 1D: the deviation problem.
        let zero = Trajectory::equitemporal(vec![0.0; n], 1, 1.0)?;
        let mut terms = Vec::new();
        if w1 > 0.0 {
            terms.push((Operator::FiniteDifference { order: 1 }, w1.sqrt()));
        }
        if w2 > 0.0 {
            terms.push((Operator::FiniteDifference { order: 2 }, w2.sqrt()));
        }
        let spec = OperatorSpec::stacked(terms);
        let mut out = vec![0.0; n];
        // l = n - 2: the next point is the goal (coefficients 0), nothing to solve.
        for l in 0..n.saturating_sub(2) {
            let mut problem = LteProblem::new(zero.clone(), spec.clone())?;
            let mut last = None;
            let mut before = None;
            for i in 0..=l {
                let id = problem.pin(i, &[0.0])?;
                if i == l {
                    last = Some(id);
                } else if i + 1 == l {
                    before = Some(id);
                }
            }
            problem.pin(n - 1, &[0.0])?;
            let mut solver = problem.eliminated()?;
            let last = last.expect("l is pinned");
            solver.set_target(last, &[1.0])?;
            solver.solve_into(&mut out)?;
            for k in 1..=sigma {
                if l + k < n - 1 {
                    a[l * sigma + k - 1] = out[l + k];
                }
            }
            if let Some(before) = before {
                solver.set_target(last, &[0.0])?;
                solver.set_target(before, &[1.0])?;
                solver.solve_into(&mut out)?;
                for k in 1..=sigma {
                    if l + k < n - 1 {
                        b[l * sigma + k - 1] = out[l + k];
                    }
                }
            }
        }
        Ok(Self { n, m, w1, w2, reference: reference.points().to_vec(), sigma, a, b })
    }

    /// Number of sampling points `n`.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false (a metric has at least 3 points).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Dimension `m`.
    pub fn dim(&self) -> usize {
        self.m
    }

    /// Largest continuation horizon.
    pub fn sigma(&self) -> usize {
        self.sigma
    }

    /// Reference point `r_i`.
    pub fn reference_point(&self, i: usize) -> &[f64] {
        &self.reference[i * self.m..(i + 1) * self.m]
    }

    /// Edge cost (2.38) of tree point `p` at index `i >= 1` with parent `q` (index `i - 1`)
    /// and grandparent `g` (index `i - 2`, `None` for `i = 1`).
    pub fn edge_cost(&self, i: usize, p: &[f64], q: &[f64], g: Option<&[f64]>) -> f64 {
        let m = self.m;
        let r = |j: usize, k: usize| self.reference[j * m + k];
        let mut vel = 0.0;
        let mut acc = 0.0;
        for k in 0..m {
            let e_i = p[k] - r(i, k);
            let e_q = q[k] - r(i - 1, k);
            vel += (e_i - e_q).powi(2);
            if let Some(g) = g {
                let e_g = g[k] - r(i - 2, k);
                acc += (e_i - 2.0 * e_q + e_g).powi(2);
            }
        }
        self.w1 * vel + self.w2 * acc
    }

    /// `d_sum` (2.37) of a whole path `(n, m)` against the reference.
    pub fn d_sum(&self, path: &[f64]) -> Result<f64> {
        if path.len() != self.n * self.m {
            return Err(PlanError::DimensionMismatch { expected: self.n * self.m, got: path.len() });
        }
        let m = self.m;
        let pt = |i: usize| &path[i * m..(i + 1) * m];
        let mut s = 0.0;
        for i in 1..self.n {
            let g = if i >= 2 { Some(pt(i - 2)) } else { None };
            s += self.edge_cost(i, pt(i), pt(i - 1), g);
        }
        Ok(s)
    }

    /// Optimal continuation point `p_hat_{l+k}` (`1 <= k <= sigma`) of a branch whose last two
    /// points are `p_l` and `p_{l-1}` (`None` at the root), written to `out (m,)`.
    /// At `l + k = n - 1` this is the goal.
    pub fn continuation(&self, l: usize, k: usize, p_l: &[f64], p_prev: Option<&[f64]>, out: &mut [f64]) {
        let m = self.m;
        let j = (l + k).min(self.n - 1);
        let (a, b) = if l + k < self.n - 1 { (self.a[l * self.sigma + k - 1], self.b[l * self.sigma + k - 1]) } else { (0.0, 0.0) };
        for c in 0..m {
            let mut v = self.reference[j * m + c] + a * (p_l[c] - self.reference[l * m + c]);
            if let Some(q) = p_prev {
                v += b * (q[c] - self.reference[(l - 1) * m + c]);
            }
            out[c] = v;
        }
    }
}
