//! Gaussian mixture regression over time (thesis Sec. 3.9.2, after Calinon et al. [46]).
//!
//! A GMM with `K` components is fitted by EM to samples `(t, x)` (`x` in R^m), initialized
//! with `K` equal time bins. Regression at time `t`:
//!
//! ```text
//! h_k(t)   = pi_k N(t | mu_t,k, S_tt,k) / sum_j pi_j N(t | mu_t,j, S_tt,j)
//! mu_k(t)  = mu_x,k + S_xt,k S_tt,k^-1 (t - mu_t,k)
//! S'_k     = S_xx,k - S_xt,k S_tt,k^-1 S_tx,k
//! mean(t)  = sum_k h_k mu_k(t)
//! cov(t)   = sum_k h_k (S'_k + mu_k(t) mu_k(t)^T) - mean mean^T
//! ```
//!
//! Reading: the covariance is the law of total covariance of the conditional mixture (the
//! earliest GMR papers use `sum h_k^2 S'_k`, which underestimates the spread where two
//! components overlap); with this form GMR recovers a known variance (tested).

use super::error::{DemoError, Result, check_finite, rows};
use nalgebra::{DMatrix, DVector};

/// EM settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EmOptions {
    /// Number of components `K >= 1`.
    pub components: usize,
    /// Iteration limit (EM stops earlier when the mean log-likelihood gains less than `tol`).
    pub max_iter: usize,
    pub tol: f64,
    /// Added to every covariance diagonal after each M step (units of the data squared).
    pub reg: f64,
}

impl Default for EmOptions {
    fn default() -> Self {
        EmOptions { components: 6, max_iter: 200, tol: 1e-9, reg: 1e-8 }
    }
}

/// A Gaussian mixture over `(t, x)`, dimension `1 + m` (time first).
#[derive(Debug, Clone, PartialEq)]
pub struct Gmm {
    pub weights: Vec<f64>,
    pub means: Vec<DVector<f64>>,
    pub covs: Vec<DMatrix<f64>>,
    /// EM iterations run.
    pub iterations: usize,
    /// Mean log-likelihood per sample at the end.
    pub log_likelihood: f64,
}

const LN_2PI: f64 = 1.837_877_066_409_345_3;

/// `ln N(x | mu, S)` from the Cholesky factor of `S`.
fn log_pdf(x: &DVector<f64>, mu: &DVector<f64>, chol: &nalgebra::Cholesky<f64, nalgebra::Dyn>) -> f64 {
    let e = x - mu;
    let maha = e.dot(&chol.solve(&e));
    let log_det: f64 = 2.0 * chol.l_dirty().diagonal().iter().map(|v| v.ln()).sum::<f64>();
    -0.5 * (x.len() as f64 * LN_2PI + log_det + maha)
}

fn check_options(o: &EmOptions) -> Result<()> {
    if o.components == 0 {
        return Err(DemoError::Parameter { what: "components", value: 0.0, reason: "must be >= 1" });
    }
    if !(o.reg.is_finite() && o.reg >= 0.0) {
        return Err(DemoError::Parameter { what: "reg", value: o.reg, reason: "must be finite and >= 0" });
    }
    if !(o.tol.is_finite() && o.tol >= 0.0) {
        return Err(DemoError::Parameter { what: "tol", value: o.tol, reason: "must be finite and >= 0" });
    }
    Ok(())
}

/// Fits a GMM to `samples` `(N, 1 + m)` (row-major, time in column 0).
///
/// Errors: bad sizes, non-finite values, `K` of 0, fewer than `2 K` samples, all samples at
/// one time, and a covariance that loses positive definiteness.
pub fn fit(samples: &[f64], dim: usize, o: &EmOptions) -> Result<Gmm> {
    check_options(o)?;
    let n = rows("samples", samples, dim)?;
    let k = o.components;
    if n < 2 * k {
        return Err(DemoError::TooShort { what: "samples", got: n, needed: 2 * k });
    }
    check_finite("samples", samples)?;
    let x: Vec<DVector<f64>> = (0..n).map(|i| DVector::from_column_slice(&samples[i * dim..(i + 1) * dim])).collect();
    let (t0, t1) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v[0]), b.max(v[0])));
    if t1 <= t0 {
        return Err(DemoError::Parameter { what: "time span", value: t1 - t0, reason: "samples must span time" });
    }
    // Initialization: equal time bins (components with an empty bin start from all data).
    let mut resp = DMatrix::<f64>::zeros(n, k);
    for (i, v) in x.iter().enumerate() {
        let b = (((v[0] - t0) / (t1 - t0) * k as f64) as usize).min(k - 1);
        resp[(i, b)] = 1.0;
    }
    for c in 0..k {
        if resp.column(c).sum() < 2.0 {
            resp.column_mut(c).fill(1.0 / n as f64);
        }
    }
    let mut g = Gmm {
        weights: vec![0.0; k],
        means: vec![DVector::zeros(dim); k],
        covs: vec![DMatrix::zeros(dim, dim); k],
        iterations: 0,
        log_likelihood: f64::NEG_INFINITY,
    };
    let mut prev = f64::NEG_INFINITY;
    for it in 0..o.max_iter.max(1) {
        // M step.
        for c in 0..k {
            let r = resp.column(c);
            let nk = r.sum().max(1e-300);
            let mu = x.iter().zip(r.iter()).fold(DVector::zeros(dim), |acc, (v, w)| acc + v * *w) / nk;
            let mut s = x.iter().zip(r.iter()).fold(DMatrix::zeros(dim, dim), |acc, (v, w)| {
                let e = v - &mu;
                acc + &e * e.transpose() * *w
            }) / nk;
            for d in 0..dim {
                s[(d, d)] += o.reg;
            }
            g.weights[c] = nk / n as f64;
            g.means[c] = mu;
            g.covs[c] = s;
        }
        // E step.
        let chols = g
            .covs
            .iter()
            .enumerate()
            .map(|(c, s)| s.clone().cholesky().ok_or(DemoError::Singular { component: c }))
            .collect::<Result<Vec<_>>>()?;
        let mut ll = 0.0;
        let mut row = vec![0.0; k];
        for (i, v) in x.iter().enumerate() {
            for c in 0..k {
                row[c] = g.weights[c].ln() + log_pdf(v, &g.means[c], &chols[c]);
            }
            let top = row.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let lse = top + row.iter().map(|l| (l - top).exp()).sum::<f64>().ln();
            ll += lse;
            for c in 0..k {
                resp[(i, c)] = (row[c] - lse).exp();
            }
        }
        ll /= n as f64;
        g.iterations = it + 1;
        g.log_likelihood = ll;
        if (ll - prev).abs() < o.tol {
            break;
        }
        prev = ll;
    }
    Ok(g)
}

impl Gmm {
    /// Dimension `m` of the output (the GMM has `1 + m`).
    pub fn output_dim(&self) -> usize {
        self.means[0].len() - 1
    }

    /// GMR at time `t`: the conditional mean `(m)` and covariance `(m, m)`.
    pub fn regress(&self, t: f64) -> (DVector<f64>, DMatrix<f64>) {
        let m = self.output_dim();
        let k = self.weights.len();
        let mut logh = vec![0.0; k];
        let mut mus = Vec::with_capacity(k);
        let mut conds = Vec::with_capacity(k);
        for c in 0..k {
            let (mu, s) = (&self.means[c], &self.covs[c]);
            let stt = s[(0, 0)];
            let sxt = s.view((1, 0), (m, 1)).clone_owned();
            let sxx = s.view((1, 1), (m, m)).clone_owned();
            logh[c] = self.weights[c].ln() - 0.5 * (LN_2PI + stt.ln() + (t - mu[0]).powi(2) / stt);
            mus.push(mu.rows(1, m).clone_owned() + &sxt * ((t - mu[0]) / stt));
            conds.push(sxx - &sxt * sxt.transpose() / stt);
        }
        let top = logh.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let h: Vec<f64> = logh.iter().map(|l| (l - top).exp()).collect();
        let total: f64 = h.iter().sum();
        let mut mean = DVector::zeros(m);
        let mut second = DMatrix::zeros(m, m);
        for c in 0..k {
            let w = h[c] / total;
            mean += &mus[c] * w;
            second += (&conds[c] + &mus[c] * mus[c].transpose()) * w;
        }
        let cov = second - &mean * mean.transpose();
        (mean, cov)
    }
}
