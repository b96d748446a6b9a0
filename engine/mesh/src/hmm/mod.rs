//! A continuous hidden Markov model over time and distance mesh (thesis Sec. 3.6).
//!
//! Each sample of a demonstration is `x_t = (t, d_t)` with the time `t` and the distance
//! mesh `d_t ∈ R^m`. The CHMM has `K` states and the parameter set `{π, a, w, µ, Σ}` of the
//! thesis: initial state probabilities `π`, transition probabilities `a`, state weights `w`
//! (the expected share of samples a state explains), and for every state `g` and every mesh
//! dimension `i` a 2-D Gaussian over `(t, d_i)`,
//!
//! ```text
//! µ_g,i = [µ_s,g,i ; µ_t,g],   Σ_g,i = [Σ_s,g,i  Σ_ts,g,i ; Σ_ts,g,i  Σ_t,g]      (Sec. 3.6)
//! ```
//!
//! whose temporal part `(µ_t,g, Σ_t,g)` is shared by all dimensions of the state. The thesis
//! takes the spatial dimensions as independent given the time (its `Σ̂_s,t` is diagonal), so
//! the emission density of state `g` factorises into the temporal marginal and `m` 1-D
//! conditionals:
//!
//! ```text
//! b_g(t, d) = N(t; µ_t,g, Σ_t,g) · Π_i N(d_i; µ_s,g,i + Σ_ts,g,i/Σ_t,g (t - µ_t,g),
//!                                              Σ_s,g,i - Σ_ts,g,i²/Σ_t,g)
//! ```
//!
//! evaluated in log space in `O(m)` ([`Chmm::log_emission`]). Training is Baum-Welch over
//! several demonstrations of possibly different lengths ([`train`]), with log-space
//! forward-backward; [`Chmm::log_likelihood`] is the forward algorithm.

use crate::MeshError;

const LN_2PI: f64 = 1.837_877_066_409_345_5;

/// One demonstration: `T` samples `(t_j, d_j)`, the meshes stored row by row.
#[derive(Debug, Clone, Copy)]
pub struct Demonstration<'a> {
    times: &'a [f64],
    mesh: &'a [f64],
    dim: usize,
}

impl<'a> Demonstration<'a> {
    /// A demonstration of `times.len()` samples; `mesh` holds the sample meshes row-major
    /// (`mesh[j * dim + i]` is element `i` of the mesh at `times[j]`).
    ///
    /// # Errors
    /// [`MeshError::Empty`] for no samples or `dim == 0`, [`MeshError::WrongSize`] when
    /// `mesh.len() != times.len() * dim`, [`MeshError::BadValue`] for a non-finite value.
    pub fn new(times: &'a [f64], mesh: &'a [f64], dim: usize) -> Result<Self, MeshError> {
        if times.is_empty() {
            return Err(MeshError::Empty { what: "demonstration" });
        }
        if dim == 0 {
            return Err(MeshError::Empty { what: "mesh dimension" });
        }
        if mesh.len() != times.len() * dim {
            return Err(MeshError::WrongSize { what: "demonstration mesh (samples × dim)", expected: times.len() * dim, got: mesh.len() });
        }
        if let Some(&v) = times.iter().chain(mesh).find(|v| !v.is_finite()) {
            return Err(MeshError::BadValue { what: "demonstration sample", value: v, expected: "finite" });
        }
        Ok(Self { times, mesh, dim })
    }

    /// The number of samples `T`.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a demonstration has at least one sample.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The mesh dimension `m`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The sample times.
    pub fn times(&self) -> &'a [f64] {
        self.times
    }

    /// The mesh of sample `j`.
    pub fn sample(&self, j: usize) -> &'a [f64] {
        &self.mesh[j * self.dim..(j + 1) * self.dim]
    }
}

/// The parameter set `{π, a, w, µ, Σ}` of a CHMM with `K` states over an `m`-dimensional
/// mesh. Per-state-and-dimension arrays are row-major `K × m` (`[g * m + i]`).
#[derive(Debug, Clone, PartialEq)]
pub struct ChmmParameters {
    /// Initial state probabilities `π_g` (`K`, sums to 1).
    pub prior: Vec<f64>,
    /// Transition probabilities `a_gh = P(state h at j+1 | state g at j)`, row-major `K × K`,
    /// rows sum to 1.
    pub transition: Vec<f64>,
    /// State weights `w_g` (`K`, sums to 1): the expected share of all samples in state `g`.
    /// Used by GMR as the mixing weights over time ([`crate::gmr`]).
    pub weight: Vec<f64>,
    /// Temporal means `µ_t,g` (`K`).
    pub mu_t: Vec<f64>,
    /// Temporal variances `Σ_t,g` (`K`, > 0), shared by the dimensions of a state.
    pub var_t: Vec<f64>,
    /// Spatial means `µ_s,g,i` (`K × m`).
    pub mu_s: Vec<f64>,
    /// Temporal-spatial covariances `Σ_ts,g,i` (`K × m`).
    pub cov_ts: Vec<f64>,
    /// Spatial variances `Σ_s,g,i` (`K × m`); `Σ_s Σ_t - Σ_ts² > 0` for every `(g, i)`.
    pub var_s: Vec<f64>,
}

/// A continuous HMM over `(t, d)` (see the [module docs](self)).
///
/// Besides the parameters it caches, per state and dimension, the regression slope
/// `Σ_ts/Σ_t`, the inverse conditional variance `1/(Σ_s - Σ_ts²/Σ_t)` and, per state, the
/// log normaliser of the emission, so [`Chmm::log_emission`] costs `O(m)` multiply-adds
/// and no logarithm.
#[derive(Debug, Clone)]
pub struct Chmm {
    k: usize,
    m: usize,
    p: ChmmParameters,
    ln_prior: Vec<f64>,
    ln_trans: Vec<f64>,
    slope: Vec<f64>,
    inv_cvar: Vec<f64>,
    log_norm: Vec<f64>,
}

fn check_len(what: &'static str, v: &[f64], expected: usize) -> Result<(), MeshError> {
    if v.len() != expected {
        return Err(MeshError::WrongSize { what, expected, got: v.len() });
    }
    if let Some(&x) = v.iter().find(|x| !x.is_finite()) {
        return Err(MeshError::BadValue { what, value: x, expected: "finite" });
    }
    Ok(())
}

fn check_distribution(what: &'static str, v: &[f64]) -> Result<(), MeshError> {
    if let Some(&x) = v.iter().find(|&&x| x < 0.0) {
        return Err(MeshError::BadValue { what, value: x, expected: "a probability >= 0" });
    }
    let s: f64 = v.iter().sum();
    if (s - 1.0).abs() > 1e-9 {
        return Err(MeshError::BadValue { what, value: s, expected: "probabilities summing to 1" });
    }
    Ok(())
}

/// `ln Σ exp(x)` over an iterator, `-∞` for no finite term.
fn log_sum_exp(xs: impl Iterator<Item = f64> + Clone) -> f64 {
    let mx = xs.clone().fold(f64::NEG_INFINITY, f64::max);
    if mx == f64::NEG_INFINITY {
        return mx;
    }
    mx + xs.map(|x| (x - mx).exp()).sum::<f64>().ln()
}

impl Chmm {
    /// A model from its parameters, checked: sizes (`K` from `prior`, `m` from
    /// `mu_s.len() / K`), finiteness, `π`, `w` and the rows of `a` are distributions,
    /// `Σ_t > 0` and every 2×2 covariance positive definite.
    ///
    /// # Errors
    /// [`MeshError::Empty`], [`MeshError::WrongSize`] or [`MeshError::BadValue`] naming the
    /// offending parameter.
    pub fn from_parameters(p: ChmmParameters) -> Result<Self, MeshError> {
        let k = p.prior.len();
        if k == 0 {
            return Err(MeshError::Empty { what: "CHMM states" });
        }
        if p.mu_s.is_empty() || !p.mu_s.len().is_multiple_of(k) {
            return Err(MeshError::WrongSize { what: "mu_s (K × m, m >= 1)", expected: k * (p.mu_s.len() / k).max(1), got: p.mu_s.len() });
        }
        let m = p.mu_s.len() / k;
        check_len("prior", &p.prior, k)?;
        check_len("transition", &p.transition, k * k)?;
        check_len("weight", &p.weight, k)?;
        check_len("mu_t", &p.mu_t, k)?;
        check_len("var_t", &p.var_t, k)?;
        check_len("mu_s", &p.mu_s, k * m)?;
        check_len("cov_ts", &p.cov_ts, k * m)?;
        check_len("var_s", &p.var_s, k * m)?;
        check_distribution("prior", &p.prior)?;
        check_distribution("weight", &p.weight)?;
        for row in p.transition.chunks(k) {
            check_distribution("transition row", row)?;
        }
        for g in 0..k {
            if p.var_t[g] <= 0.0 {
                return Err(MeshError::BadValue { what: "var_t", value: p.var_t[g], expected: "> 0" });
            }
            for i in 0..m {
                let c = p.var_s[g * m + i] - p.cov_ts[g * m + i].powi(2) / p.var_t[g];
                if c.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                    return Err(MeshError::BadValue {
                        what: "conditional variance var_s - cov_ts²/var_t",
                        value: c,
                        expected: "> 0 (a positive definite 2×2 covariance)",
                    });
                }
            }
        }
        let mut model = Self {
            k,
            m,
            p,
            ln_prior: vec![0.0; k],
            ln_trans: vec![0.0; k * k],
            slope: vec![0.0; k * m],
            inv_cvar: vec![0.0; k * m],
            log_norm: vec![0.0; k],
        };
        model.refresh();
        Ok(model)
    }

    /// Recomputes the cached logarithms, slopes and normalisers from `self.p`.
    fn refresh(&mut self) {
        let (k, m) = (self.k, self.m);
        for g in 0..k {
            self.ln_prior[g] = self.p.prior[g].ln();
            for h in 0..k {
                self.ln_trans[g * k + h] = self.p.transition[g * k + h].ln();
            }
            let vt = self.p.var_t[g];
            let mut ln = -0.5 * (LN_2PI + vt.ln());
            for i in 0..m {
                let idx = g * m + i;
                let b = self.p.cov_ts[idx] / vt;
                let cv = self.p.var_s[idx] - b * self.p.cov_ts[idx];
                self.slope[idx] = b;
                self.inv_cvar[idx] = 1.0 / cv;
                ln -= 0.5 * (LN_2PI + cv.ln());
            }
            self.log_norm[g] = ln;
        }
    }

    /// The number of states `K`.
    pub fn states(&self) -> usize {
        self.k
    }

    /// The mesh dimension `m`.
    pub fn dim(&self) -> usize {
        self.m
    }

    /// The parameters `{π, a, w, µ, Σ}`.
    pub fn parameters(&self) -> &ChmmParameters {
        &self.p
    }

    /// The regression slope `Σ_ts,g,i / Σ_t,g` of state `g`, dimension `i` (no bounds check
    /// beyond the slice's).
    pub(crate) fn slope(&self, g: usize, i: usize) -> f64 {
        self.slope[g * self.m + i]
    }

    /// The conditional variance `Σ_s,g,i - Σ_ts,g,i²/Σ_t,g`.
    pub(crate) fn cond_var(&self, g: usize, i: usize) -> f64 {
        1.0 / self.inv_cvar[g * self.m + i]
    }

    /// `ln b_g(t, d)` without checks; `d.len() == m`.
    fn log_emission_unchecked(&self, g: usize, t: f64, d: &[f64]) -> f64 {
        let m = self.m;
        let dt = t - self.p.mu_t[g];
        let mut q = dt * dt / self.p.var_t[g];
        let mu = &self.p.mu_s[g * m..(g + 1) * m];
        let sl = &self.slope[g * m..(g + 1) * m];
        let iv = &self.inv_cvar[g * m..(g + 1) * m];
        for i in 0..m {
            let r = d[i] - mu[i] - sl[i] * dt;
            q += r * r * iv[i];
        }
        self.log_norm[g] - 0.5 * q
    }

    /// The log emission density of state `g` at the sample `(t, d)`:
    ///
    /// ```text
    /// ln b_g = ln N(t; µ_t,g, Σ_t,g) + Σ_i ln N(d_i; µ_s,g,i + Σ_ts,g,i/Σ_t,g (t - µ_t,g),
    ///                                                Σ_s,g,i - Σ_ts,g,i²/Σ_t,g)
    /// ```
    ///
    /// `O(m)`, no allocation.
    ///
    /// # Errors
    /// [`MeshError::OutOfRange`] for `g >= K`, [`MeshError::WrongSize`] for `d.len() != m`.
    pub fn log_emission(&self, g: usize, t: f64, d: &[f64]) -> Result<f64, MeshError> {
        if g >= self.k {
            return Err(MeshError::OutOfRange { what: "CHMM state", index: g, len: self.k });
        }
        if d.len() != self.m {
            return Err(MeshError::WrongSize { what: "mesh sample", expected: self.m, got: d.len() });
        }
        Ok(self.log_emission_unchecked(g, t, d))
    }

    fn check_demo(&self, demo: &Demonstration<'_>) -> Result<(), MeshError> {
        if demo.dim() != self.m {
            return Err(MeshError::WrongSize { what: "demonstration mesh dimension", expected: self.m, got: demo.dim() });
        }
        Ok(())
    }

    /// `ln b_g(x_j)` for all samples and states, row-major `T × K`.
    fn log_emissions(&self, demo: &Demonstration<'_>, out: &mut Vec<f64>) {
        out.clear();
        for j in 0..demo.len() {
            let (t, d) = (demo.times[j], demo.sample(j));
            for g in 0..self.k {
                out.push(self.log_emission_unchecked(g, t, d));
            }
        }
    }

    /// Log-space forward pass: fills `la` (`T × K`, `ln α_j(g)`) and returns `ln p(X)`.
    fn forward(&self, lb: &[f64], la: &mut Vec<f64>) -> f64 {
        let k = self.k;
        let t_len = lb.len() / k;
        la.clear();
        la.resize(t_len * k, f64::NEG_INFINITY);
        for g in 0..k {
            la[g] = self.ln_prior[g] + lb[g];
        }
        for j in 1..t_len {
            for h in 0..k {
                let prev = &la[(j - 1) * k..j * k];
                let s = log_sum_exp((0..k).map(|g| prev[g] + self.ln_trans[g * k + h]));
                la[j * k + h] = s + lb[j * k + h];
            }
        }
        log_sum_exp(la[(t_len - 1) * k..].iter().copied())
    }

    /// The log-likelihood `ln p(x_0, …, x_{T-1} | λ)` of a demonstration by the forward
    /// algorithm (in log space, so meshes of hundreds of dimensions do not underflow):
    ///
    /// ```text
    /// ln α_0(g) = ln π_g + ln b_g(x_0)
    /// ln α_j(h) = ln Σ_g exp(ln α_{j-1}(g) + ln a_gh) + ln b_h(x_j)
    /// ln p(X)   = ln Σ_g exp(ln α_{T-1}(g))
    /// ```
    ///
    /// # Errors
    /// [`MeshError::WrongSize`] when the demonstration's mesh dimension is not `m`.
    pub fn log_likelihood(&self, demo: &Demonstration<'_>) -> Result<f64, MeshError> {
        self.check_demo(demo)?;
        let (mut lb, mut la) = (Vec::new(), Vec::new());
        self.log_emissions(demo, &mut lb);
        Ok(self.forward(&lb, &mut la))
    }
}

mod train;

pub use train::{Topology, TrainOptions, TrainReport, train};
