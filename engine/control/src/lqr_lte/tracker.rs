//! The receding-horizon LQR/LTE loop of Fig. 3.4 / Fig. 3.5 on the particle (3.19).
//!
//! At step `k` the measured state becomes positional constraints of the LTE plan `P˘`
//! ("positional constraints (2.5) to all sampling points for t <= q"; the state `(x_k, v_k)`
//! fixes `x_k` and `x_{k+1} = x_k + dt v_k`, both pinned); the plan keeps the
//! Laplacian coordinates of the fixed reference `P^` elsewhere and ends at rest at the
//! reference's end (its last two samples pinned). Obstacles are bounds on `P˘` (an active set
//! in the batch replanner, constraint rows in RLS). States and inputs of both references are
//! made dynamically consistent by [`Particle::reference_from_positions`], and the first input
//! of [`CostAugmentedLqr`] over the next `horizon` samples is applied. `augmented = false` is
//! the standard LQR of (3.9) on `P^` alone (`L = M = 0`).
//!
//! Reading: Table 3.3 gives the weights but not the reference; our Fig. 3.5 reproduction uses
//! `x^(t) = (1 - cos(2 pi t / T)) / 2` from rest at 0 to 1 and back, over `T = 6 s`.

use super::cost::{CostAugmentedLqr, Horizon};
use super::replan::LteReplanner;
use crate::error::{ControlError, Result, dim};
use crate::particle::Particle;
use crate::rls::Rls;
use nalgebra::DMatrix;

/// How `P˘` is recomputed at each step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Replanning {
    /// Exact (eliminated) pins, banded solve of the whole plan: `O(n)` per step.
    Batch,
    /// Recursive least squares (Sec. 3.4.3 "Alternative calculation") with constraint weight
    /// `omega`: one rank-one update per new sample, `O(n^2)`.
    Rls { omega: f64 },
}

/// Parameters of [`Tracker`]; the defaults are Table 3.3.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerParams {
    pub particle: Particle,
    /// `Q` (diagonal, on `(x, v)`), `R`, `L`, `M` of (3.17).
    pub q: [f64; 2],
    pub r: f64,
    pub l: [f64; 2],
    pub m: f64,
    /// LQR horizon in samples (>= 1).
    pub horizon: usize,
    /// Cost augmentation on (`false`: standard LQR on `P^`).
    pub augmented: bool,
    pub replanning: Replanning,
    /// Scale of the `P^` weights `Q, R` at samples where the plan rests on an obstacle bound
    /// (the thesis' dynamic reweighting for collision avoidance); 1 = no reweighting.
    pub obstacle_ref_scale: f64,
}

impl Default for TrackerParams {
    fn default() -> Self {
        TrackerParams {
            particle: Particle::default(),
            q: [1e4, 1e3],
            r: 1.0,
            l: [1e4, 1e3],
            m: 1.0,
            horizon: 100,
            augmented: true,
            replanning: Replanning::Batch,
            obstacle_ref_scale: 0.0,
        }
    }
}

/// The LQR/LTE tracker of a 1-D particle; buffers sized once, [`Tracker::step`] allocates
/// nothing (the batch replanner and RLS update in place).
#[derive(Debug, Clone)]
pub struct Tracker {
    params: TrackerParams,
    ctrl: CostAugmentedLqr,
    replanner: LteReplanner,
    rls: Option<Rls>,
    n: usize,
    p_hat: Vec<f64>,
    u_hat: Vec<f64>,
    plan: Vec<f64>,
    p_breve: Vec<f64>,
    u_breve: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    on_bound: Vec<bool>,
    // horizon slices
    hp: Vec<f64>,
    hu: Vec<f64>,
    bp: Vec<f64>,
    bu: Vec<f64>,
    scale: Vec<f64>,
    k: usize,
}

impl Tracker {
    /// From the reference positions `x^` (n >= 3 samples at the particle's `dt`).
    pub fn new(reference: &[f64], params: TrackerParams) -> Result<Tracker> {
        if params.horizon == 0 {
            return Err(ControlError::Parameter("LQR/LTE horizon must be at least 1 sample".into()));
        }
        let pt = params.particle;
        Particle::new(pt.dt, pt.mass, pt.damping)?;
        let n = reference.len();
        let mut replanner = LteReplanner::new(reference, 1)?;
        let (mut p_hat, mut u_hat) = (vec![0.0; 2 * n], vec![0.0; n]);
        pt.reference_from_positions(reference, &mut p_hat, &mut u_hat)?;
        let diag = |v: &[f64]| DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v));
        let (l, m) = if params.augmented { (diag(&params.l), diag(&[params.m])) } else { (DMatrix::zeros(2, 2), DMatrix::zeros(1, 1)) };
        let ctrl = CostAugmentedLqr::new(pt.a(), pt.b(), diag(&params.q), diag(&[params.r]), l, m)?;
        if !(params.obstacle_ref_scale >= 0.0 && params.obstacle_ref_scale.is_finite()) {
            return Err(ControlError::Parameter("obstacle_ref_scale must be finite and >= 0".into()));
        }
        // the plan ends at rest at the reference's end
        replanner.pin(n - 2, &reference[n - 2..n - 1])?;
        replanner.pin(n - 1, &reference[n - 1..n])?;
        let rls = match params.replanning {
            Replanning::Batch => None,
            Replanning::Rls { omega } => {
                if !(omega > 0.0 && omega.is_finite()) {
                    return Err(ControlError::Parameter(format!("RLS constraint weight omega must be > 0 (got {omega})")));
                }
                Some(lte_rls(reference, omega)?)
            }
        };
        let hz = params.horizon;
        Ok(Tracker {
            ctrl,
            replanner,
            rls,
            n,
            plan: reference.to_vec(),
            p_breve: p_hat.clone(),
            u_breve: u_hat.clone(),
            p_hat,
            u_hat,
            lower: vec![f64::NEG_INFINITY; n],
            upper: vec![f64::INFINITY; n],
            on_bound: vec![false; n],
            hp: vec![0.0; 2 * (hz + 1)],
            hu: vec![0.0; hz],
            bp: vec![0.0; 2 * (hz + 1)],
            bu: vec![0.0; hz],
            scale: vec![1.0; hz + 1],
            k: 0,
            params,
        })
    }

    /// The next sample index (steps taken).
    pub fn sample(&self) -> usize {
        self.k
    }

    /// The fixed reference positions' states `(x, v)` interleaved.
    pub fn reference_states(&self) -> &[f64] {
        &self.p_hat
    }

    /// The current LTE plan `P˘` (positions).
    pub fn plan(&self) -> &[f64] {
        &self.plan
    }

    /// Whether sample `i` of the plan rests on an obstacle bound.
    pub fn on_bound(&self, i: usize) -> bool {
        self.on_bound.get(i).copied().unwrap_or(false)
    }

    /// Adds the obstacle `x <= upper` over samples `from..to` (clamped to the trajectory).
    /// For RLS, the samples where the plan exceeds the bound get a constraint row at it.
    pub fn add_upper_bound(&mut self, from: usize, to: usize, upper: f64) -> Result<()> {
        if upper.is_nan() {
            return Err(ControlError::NonFinite("obstacle bound"));
        }
        let to = to.min(self.n);
        for i in from.min(to)..to {
            self.upper[i] = self.upper[i].min(upper);
        }
        if let (Some(rls), Replanning::Rls { omega }) = (&mut self.rls, self.params.replanning) {
            for i in from.min(to).max(self.k)..to {
                if rls.solution()[i] > upper {
                    rls.update_unit(i, omega, upper)?;
                    self.on_bound[i] = true;
                }
            }
        }
        Ok(())
    }

    /// One control step at the measured state `(x, v)` of sample `k`: replan, then the first
    /// input. Past the reference's end the last sample is held.
    pub fn step(&mut self, state: [f64; 2]) -> Result<f64> {
        if state.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("particle state"));
        }
        let (n, k) = (self.n, self.k);
        if self.params.augmented && k + 3 < n {
            self.replan(k, state)?;
        }
        let hz = self.params.horizon;
        let at = |i: usize| (k + i).min(n - 1);
        for i in 0..=hz {
            let s = at(i);
            self.hp[2 * i..2 * i + 2].copy_from_slice(&self.p_hat[2 * s..2 * s + 2]);
            self.bp[2 * i..2 * i + 2].copy_from_slice(&self.p_breve[2 * s..2 * s + 2]);
            self.scale[i] = if self.on_bound[s] { self.params.obstacle_ref_scale } else { 1.0 };
            if i < hz {
                self.hu[i] = self.u_hat[s];
                self.bu[i] = self.u_breve[s];
            }
        }
        let mut u = [0.0];
        let horizon = Horizon { p_hat: &self.hp, u_hat: &self.hu, p_breve: &self.bp, u_breve: &self.bu, ref_scale: &self.scale };
        self.ctrl.control(&state, &horizon, &mut u)?;
        self.k += 1;
        Ok(u[0])
    }

    /// Pins what the state at sample `k` determines: `x_k` and `x_{k+1} = x_k + dt v_k`
    /// (the next position does not depend on `u_k` in (3.19)), so `P˘` starts with the
    /// particle's own velocity; then re-solves (batch) or adds the row (RLS).
    fn replan(&mut self, k: usize, state: [f64; 2]) -> Result<()> {
        let next = state[0] + self.params.particle.dt * state[1];
        match self.rls.as_mut() {
            None => {
                self.replanner.pin(k, &[state[0]])?;
                self.replanner.pin(k + 1, &[next])?;
                self.replanner.solve_bounded(&self.lower, &self.upper)?;
                self.plan.copy_from_slice(self.replanner.plan());
                for i in 0..self.n {
                    self.on_bound[i] = i > k + 1 && (self.plan[i] >= self.upper[i] - 1e-12 || self.plan[i] <= self.lower[i] + 1e-12);
                }
            }
            Some(rls) => {
                if let Replanning::Rls { omega } = self.params.replanning {
                    if k == 0 {
                        rls.update_unit(0, omega, state[0])?;
                    }
                    rls.update_unit(k + 1, omega, next)?;
                }
                self.plan.copy_from_slice(rls.solution());
            }
        }
        self.params.particle.reference_from_positions(&self.plan, &mut self.p_breve, &mut self.u_breve)
    }
}

/// The LTE least-squares system of `reference` with its last two samples pinned (weight
/// `omega`) as the RLS start: `H = [L; omega e_{n-2}^T; omega e_{n-1}^T]`.
pub fn lte_rls(reference: &[f64], omega: f64) -> Result<Rls> {
    let n = reference.len();
    if n < 3 {
        return Err(dim("reference", "n >= 3 samples", n));
    }
    let mut h = DMatrix::zeros(n, n);
    let mut y = vec![0.0; n];
    for i in 1..n - 1 {
        h[(i - 1, i - 1)] = -0.5;
        h[(i - 1, i)] = 1.0;
        h[(i - 1, i + 1)] = -0.5;
        y[i - 1] = reference[i] - 0.5 * (reference[i - 1] + reference[i + 1]);
    }
    h[(n - 2, n - 2)] = omega;
    y[n - 2] = omega * reference[n - 2];
    h[(n - 1, n - 1)] = omega;
    y[n - 1] = omega * reference[n - 1];
    Rls::from_least_squares(&h, &y)
}
