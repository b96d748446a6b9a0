//! Gaussian mixture regression over time (thesis Sec. 3.6, after Calinon et al., the
//! thesis' reference \[34\]).
//!
//! From a trained [`Chmm`] the reference distance mesh `d̂_t` and its spatial variance
//! `Σ̂_s,t = diag(Σ̂_s,t,1, …, Σ̂_s,t,m)` are retrieved for a query time `t`:
//!
//! ```text
//! h_g(t)      = w_g N(t; µ_t,g, Σ_t,g) / Σ_k w_k N(t; µ_t,k, Σ_t,k)
//! µ̂_g,i(t)    = µ_s,g,i + Σ_ts,g,i / Σ_t,g (t - µ_t,g)
//! σ²_g,i      = Σ_s,g,i - Σ_ts,g,i² / Σ_t,g
//! d̂_t,i       = Σ_g h_g(t) µ̂_g,i(t)
//! ```
//!
//! **Responsibilities.** `h_g` uses the state weights `w_g` and the temporal Gaussians only
//! (time-based GMR, as in \[34\]), not the HMM's forward variables `α_t(g)`. The forward
//! variables would need the whole observed prefix of the motion; for reproduction the
//! reference is a function of time alone, so `d̂_t` can be evaluated at any `t`, in any
//! order, in `O(K m)` without state. With a left-right model trained on time-indexed data
//! the two agree closely, since each state owns a time segment.
//!
//! **Variance.** [`GmrVariance::Calinon`] (the default) is the form of \[34\],
//! `Σ̂_s,t,i = Σ_g h_g² σ²_g,i`: the variance of a linear combination of the state estimates
//! taken as independent. [`GmrVariance::TotalVariance`] is the exact variance of the
//! conditional mixture, `Σ_g h_g (σ²_g,i + µ̂_g,i²) - d̂_t,i²` (law of total variance); it
//! adds the spread of the state means, so it is never smaller than any `h_g σ²_g,i` and
//! does not dip between states. The default follows the thesis' reference. The dip of the
//! `h²` form (a factor up to `1/K` where states overlap evenly) is nearly common to all
//! elements at a time, so it mostly cancels in the weights `W_t` of [`crate::cost`], which
//! are normalised to their largest element.

use crate::MeshError;
use crate::hmm::Chmm;

/// How GMR combines the states' conditional variances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GmrVariance {
    /// `Σ̂ = Σ_g h_g² σ²_g` (Calinon et al. \[34\]).
    #[default]
    Calinon,
    /// `Σ̂ = Σ_g h_g (σ²_g + µ̂_g²) - d̂²`, the variance of the conditional mixture.
    TotalVariance,
}

/// Gaussian mixture regression of the mesh on time over a trained [`Chmm`].
#[derive(Debug, Clone, Copy)]
pub struct Gmr<'a> {
    model: &'a Chmm,
    variance: GmrVariance,
}

impl<'a> Gmr<'a> {
    /// GMR over `model` with the default variance form ([`GmrVariance::Calinon`]).
    pub fn new(model: &'a Chmm) -> Self {
        Self { model, variance: GmrVariance::default() }
    }

    /// The same with the variance form `variance`.
    pub fn with_variance(self, variance: GmrVariance) -> Self {
        Self { variance, ..self }
    }

    /// The model regressed on.
    pub fn model(&self) -> &'a Chmm {
        self.model
    }

    /// `ln(w_g N(t; µ_t,g, Σ_t,g))` and the log normaliser over the states, so that
    /// `h_g = exp(l_g - l)`. In log space, so a query far from every state still gives
    /// responsibilities (the nearest state in Mahalanobis terms takes all).
    fn log_resp(&self, g: usize, t: f64) -> f64 {
        let p = self.model.parameters();
        let dt = t - p.mu_t[g];
        p.weight[g].ln() - 0.5 * (std::f64::consts::TAU * p.var_t[g]).ln() - 0.5 * dt * dt / p.var_t[g]
    }

    fn log_norm(&self, t: f64) -> f64 {
        let k = self.model.states();
        let mx = (0..k).map(|g| self.log_resp(g, t)).fold(f64::NEG_INFINITY, f64::max);
        mx + (0..k).map(|g| (self.log_resp(g, t) - mx).exp()).sum::<f64>().ln()
    }

    fn check_t(t: f64) -> Result<(), MeshError> {
        if !t.is_finite() {
            return Err(MeshError::BadValue { what: "GMR query time", value: t, expected: "finite" });
        }
        Ok(())
    }

    fn check_buf(what: &'static str, buf: &[f64], expected: usize) -> Result<(), MeshError> {
        if buf.len() != expected {
            return Err(MeshError::WrongSize { what, expected, got: buf.len() });
        }
        Ok(())
    }

    /// Writes the responsibilities `h_g(t) ∝ w_g N(t; µ_t,g, Σ_t,g)` (summing to 1) into
    /// `h` (`K`).
    ///
    /// # Errors
    /// [`MeshError::WrongSize`] for `h.len() != K`, [`MeshError::BadValue`] for a
    /// non-finite `t`.
    pub fn responsibilities(&self, t: f64, h: &mut [f64]) -> Result<(), MeshError> {
        Self::check_t(t)?;
        Self::check_buf("responsibilities", h, self.model.states())?;
        let ln = self.log_norm(t);
        for (g, hg) in h.iter_mut().enumerate() {
            *hg = (self.log_resp(g, t) - ln).exp();
        }
        Ok(())
    }

    /// The reference mesh `d̂_t` into `d_hat` and its variance `Σ̂_s,t` (the diagonal) into
    /// `var` (both `m`), by the formulas of the [module docs](self). `O(K m)`, no
    /// allocation.
    ///
    /// # Errors
    /// [`MeshError::WrongSize`] for a buffer not of length `m`, [`MeshError::BadValue`] for
    /// a non-finite `t`.
    pub fn regress(&self, t: f64, d_hat: &mut [f64], var: &mut [f64]) -> Result<(), MeshError> {
        Self::check_t(t)?;
        let (k, m) = (self.model.states(), self.model.dim());
        Self::check_buf("reference mesh d_hat", d_hat, m)?;
        Self::check_buf("reference variance", var, m)?;
        let p = self.model.parameters();
        let ln = self.log_norm(t);
        d_hat.iter_mut().for_each(|x| *x = 0.0);
        var.iter_mut().for_each(|x| *x = 0.0);
        for g in 0..k {
            let h = (self.log_resp(g, t) - ln).exp();
            if h == 0.0 {
                continue;
            }
            let dt = t - p.mu_t[g];
            for i in 0..m {
                let mean = p.mu_s[g * m + i] + self.model.slope(g, i) * dt;
                d_hat[i] += h * mean;
                match self.variance {
                    GmrVariance::Calinon => var[i] += h * h * self.model.cond_var(g, i),
                    // First pass: Σ h σ²; the spread of the means needs d̂ (second pass).
                    GmrVariance::TotalVariance => var[i] += h * self.model.cond_var(g, i),
                }
            }
        }
        if self.variance == GmrVariance::TotalVariance {
            // Σ_g h_g (µ̂_g - d̂)², the centred form of Σ h µ̂² - d̂² (no cancellation).
            for g in 0..k {
                let h = (self.log_resp(g, t) - ln).exp();
                if h == 0.0 {
                    continue;
                }
                let dt = t - p.mu_t[g];
                for i in 0..m {
                    let mean = p.mu_s[g * m + i] + self.model.slope(g, i) * dt;
                    var[i] += h * (mean - d_hat[i]).powi(2);
                }
            }
        }
        Ok(())
    }
}
