//! Stroke difficulty (Sec. 4.5-4.6): the allowed angular deviation (4.3) found with the
//! simulator, the expert measure (4.4), the subjective measures kappa_1..kappa_5 of Table 4.2,
//! the objective difficulty P_o, and the pocket probability (4.5).

use mimic_pool::{ShotSimulator, Stroke, TableState};

use crate::error::{Result, check_range};
use crate::geometry::DirectShot;
use crate::normal::interval_probability;

/// Expert measure (4.4): `kappa_l = cos(theta_c) / (d1 d2)`; large = easy.
pub fn expert_kappa(cut: f64, d1: f64, d2: f64) -> f64 {
    cut.cos() / (d1 * d2)
}

/// The subjective-difficulty models of Table 4.2 (`d1`, `d2` in m, `theta_c` in rad).
///
/// Reading of the table: `c1`, `c2` are constants (the text: "c1, c2 can be chosen as
/// constant coefficients"), `c3(theta_c)` is the listed degree-one polynomial; `kappa_p` in
/// kappa_2 and kappa_4 is an additive constant whose value the thesis does not print, so it is
/// a parameter here (0 by default: then kappa_2 = kappa_1-form with its own coefficients).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KappaModel {
    /// `a1 d1^c1 + a2 d2^c2 + a3 theta_c^c3(theta_c)`.
    K1,
    /// kappa_1 form + kappa_p.
    K2,
    /// `a1 d1^c1 + a2 d2^c2 + a3 cos(theta_c)^c3(theta_c)`.
    K3,
    /// kappa_3 form + kappa_p.
    K4,
    /// `cos(theta_c)^c3(theta_c) / (d1^c1 d2^c2)`, the chosen model (Gamma_2 = 0.002).
    K5,
}

impl KappaModel {
    pub const ALL: [KappaModel; 5] = [KappaModel::K1, KappaModel::K2, KappaModel::K3, KappaModel::K4, KappaModel::K5];

    /// Table 4.2 row: (a1, a2, a3, c1, c2, c3 constant, c3 slope, Gamma_2).
    pub fn coefficients(self) -> [f64; 8] {
        match self {
            KappaModel::K1 => [4.6, 7.1, 1.2, 0.10, 0.10, 4.5, -4.7, 0.02],
            KappaModel::K2 => [1.3, 6.5, 2.0, 1.0, 0.21, 3.8, -4.9, 0.008],
            KappaModel::K3 => [-0.53, 1.3, -4.8, -1.1, 4.6, 0.24, 2.2, 0.06],
            KappaModel::K4 => [0.81, -1.4, -4.8, 1.9, -0.75, 2.8, 1.9, 0.08],
            KappaModel::K5 => [f64::NAN, f64::NAN, f64::NAN, 0.33, 0.38, 4.1, -2.7, 0.002],
        }
    }

    /// The measure for cut angle `cut` (rad) and distances `d1`, `d2` (m), with `kappa_p` for
    /// K2/K4.
    pub fn eval(self, cut: f64, d1: f64, d2: f64, kappa_p: f64) -> f64 {
        let [a1, a2, a3, c1, c2, c3a, c3b, _] = self.coefficients();
        let c3 = c3a + c3b * cut;
        match self {
            KappaModel::K1 | KappaModel::K2 => {
                let k = a1 * d1.powf(c1) + a2 * d2.powf(c2) + a3 * cut.powf(c3);
                if self == KappaModel::K2 { k + kappa_p } else { k }
            }
            KappaModel::K3 | KappaModel::K4 => {
                let k = a1 * d1.powf(c1) + a2 * d2.powf(c2) + a3 * cut.cos().powf(c3);
                if self == KappaModel::K4 { k + kappa_p } else { k }
            }
            KappaModel::K5 => cut.cos().powf(c3) / (d1.powf(c1) * d2.powf(c2)),
        }
    }
}

impl KappaModel {
    /// The measure with free parameters `q = [a1, a2, a3, c1, c2, c3 constant, c3 slope,
    /// kappa_p]` (the a's are unused by K5, kappa_p only by K2 and K4). `NaN` where the form is
    /// undefined (a negative power of 0).
    pub fn eval_with(self, q: &[f64; 8], cut: f64, d1: f64, d2: f64) -> f64 {
        let c3 = q[5] + q[6] * cut;
        match self {
            KappaModel::K1 | KappaModel::K2 => {
                let k = q[0] * d1.powf(q[3]) + q[1] * d2.powf(q[4]) + q[2] * cut.max(1e-9).powf(c3);
                if self == KappaModel::K2 { k + q[7] } else { k }
            }
            KappaModel::K3 | KappaModel::K4 => {
                let k = q[0] * d1.powf(q[3]) + q[1] * d2.powf(q[4]) + q[2] * cut.cos().powf(c3);
                if self == KappaModel::K4 { k + q[7] } else { k }
            }
            KappaModel::K5 => cut.cos().powf(c3) / (d1.powf(q[3]) * d2.powf(q[4])),
        }
    }

    /// Table 4.2's row as a parameter vector for [`KappaModel::eval_with`] (kappa_p = 0).
    pub fn table_parameters(self) -> [f64; 8] {
        let [a1, a2, a3, c1, c2, c3a, c3b, _] = self.coefficients();
        let z = |x: f64| if x.is_nan() { 0.0 } else { x };
        [z(a1), z(a2), z(a3), c1, c2, c3a, c3b, 0.0]
    }
}

/// One scenario of the ranking experiment (Sec. 4.6): cut angle, d1, d2 and the observed
/// subjective difficulty on [0, 1] (the participants' normalised mean ranking).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RankedScenario {
    pub cut: f64,
    pub d1: f64,
    pub d2: f64,
    pub observed: f64,
}

/// Gamma_2 of Sec. 4.6 for `model` with parameters `q`: `sum_n (kappa_hat_n - rho_n)^2`,
/// `kappa_hat` normalised to [0, 1] over the scenarios (min-max, as the thesis normalises the
/// measures); infinite when the form is undefined or constant on the data.
pub fn gamma2(model: KappaModel, q: &[f64; 8], data: &[RankedScenario]) -> f64 {
    let k: Vec<f64> = data.iter().map(|s| model.eval_with(q, s.cut, s.d1, s.d2)).collect();
    let (lo, hi) = k.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    if !(lo.is_finite() && hi.is_finite()) || hi - lo < 1e-12 {
        return f64::INFINITY;
    }
    k.iter().zip(data).map(|(x, s)| ((x - lo) / (hi - lo) - s.observed).powi(2)).sum()
}

/// Fits `model`'s free parameters to `data` by minimising [`gamma2`] (Nelder-Mead from Table
/// 4.2's row and from `restarts` perturbations of it, `iters` iterations each); returns the
/// parameters and Gamma_2.
pub fn fit_kappa_model(model: KappaModel, data: &[RankedScenario], restarts: usize, iters: usize) -> ([f64; 8], f64) {
    // The free coordinates of each form.
    let free: &[usize] = match model {
        KappaModel::K1 | KappaModel::K3 => &[0, 1, 2, 3, 4, 5, 6],
        KappaModel::K2 | KappaModel::K4 => &[0, 1, 2, 3, 4, 5, 6, 7],
        KappaModel::K5 => &[3, 4, 5, 6],
    };
    let base = model.table_parameters();
    let f = |x: &[f64]| {
        let mut q = base;
        for (i, &k) in free.iter().enumerate() {
            q[k] = x[i];
        }
        gamma2(model, &q, data)
    };
    let mut best: (Vec<f64>, f64) = (free.iter().map(|&k| base[k]).collect(), f64::INFINITY);
    best.1 = f(&best.0);
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    for r in 0..=restarts {
        let mut x0: Vec<f64> = free.iter().map(|&k| base[k]).collect();
        if r > 0 {
            for v in x0.iter_mut() {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                let u = (seed >> 11) as f64 / (1u64 << 53) as f64;
                *v += (u - 0.5) * 2.0 * (0.5 + v.abs());
            }
        }
        let (x, fx) = nelder_mead(&f, x0, iters);
        if fx < best.1 {
            best = (x, fx);
        }
    }
    let mut q = base;
    for (i, &k) in free.iter().enumerate() {
        q[k] = best.0[i];
    }
    (q, best.1)
}

/// Table 4.2's selection: every form fitted to `data`, sorted by Gamma_2 (best first).
pub fn select_kappa_model(data: &[RankedScenario], restarts: usize, iters: usize) -> Vec<(KappaModel, [f64; 8], f64)> {
    let mut out: Vec<_> = KappaModel::ALL
        .iter()
        .map(|&m| {
            let (q, g2) = fit_kappa_model(m, data, restarts, iters);
            (m, q, g2)
        })
        .collect();
    out.sort_by(|a, b| a.2.total_cmp(&b.2));
    out
}

/// Minimises `f` from `x0` by the Nelder-Mead simplex (initial steps 10 % + 0.05 of each
/// coordinate; reflection 1, expansion 2, contraction and shrink 1/2).
fn nelder_mead(f: &impl Fn(&[f64]) -> f64, x0: Vec<f64>, iters: usize) -> (Vec<f64>, f64) {
    let n = x0.len();
    let mut simplex: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    simplex.push((x0.clone(), f(&x0)));
    for i in 0..n {
        let mut x = x0.clone();
        x[i] += 0.1 * x[i].abs() + 0.05;
        let fx = f(&x);
        simplex.push((x, fx));
    }
    let nan_big = |v: f64| if v.is_nan() { f64::INFINITY } else { v };
    for _ in 0..iters {
        simplex.sort_by(|a, b| nan_big(a.1).total_cmp(&nan_big(b.1)));
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64).collect();
        let worst = simplex[n].clone();
        let at = |t: f64| -> Vec<f64> { (0..n).map(|j| centroid[j] + t * (worst.0[j] - centroid[j])).collect() };
        let xr = at(-1.0);
        let fr = nan_big(f(&xr));
        if fr < nan_big(simplex[0].1) {
            let xe = at(-2.0);
            let fe = nan_big(f(&xe));
            simplex[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < nan_big(simplex[n - 1].1) {
            simplex[n] = (xr, fr);
        } else {
            let xc = at(0.5);
            let fc = nan_big(f(&xc));
            if fc < nan_big(worst.1) {
                simplex[n] = (xc, fc);
            } else {
                let b = simplex[0].0.clone();
                for p in simplex.iter_mut().skip(1) {
                    p.0 = (0..n).map(|j| b[j] + 0.5 * (p.0[j] - b[j])).collect();
                    p.1 = f(&p.0);
                }
            }
        }
    }
    simplex.sort_by(|a, b| nan_big(a.1).total_cmp(&nan_big(b.1)));
    let (x, fx) = simplex.swap_remove(0);
    (x, nan_big(fx))
}

/// Synthetic ranking data generated from `model` with parameters `q`: `n` random scenarios
/// (cut 0-60 deg, d1 0.15-1.5 m, d2 0.1-1.5 m, seeded), the normalised measure plus normal
/// noise of `noise` (clamped to [0, 1]).
pub fn synthetic_ranking(model: KappaModel, q: &[f64; 8], n: usize, noise: f64, seed: u64) -> Vec<RankedScenario> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut raw: Vec<(f64, f64, f64, f64)> = (0..n)
        .map(|_| {
            let cut = rng.random_range(0.0..60f64.to_radians());
            let d1 = rng.random_range(0.15..1.5);
            let d2 = rng.random_range(0.1..1.5);
            (cut, d1, d2, model.eval_with(q, cut, d1, d2))
        })
        .collect();
    let (lo, hi) = raw.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r.3), b.max(r.3)));
    for r in raw.iter_mut() {
        r.3 = ((r.3 - lo) / (hi - lo) + noise * crate::normal::standard_sample(&mut rng)).clamp(0.0, 1.0);
    }
    raw.into_iter().map(|(cut, d1, d2, observed)| RankedScenario { cut, d1, d2, observed }).collect()
}

/// The subjective difficulty kappa (Sec. 4.6, kappa_5 of Table 4.2):
/// `kappa = cos(theta_c)^(4.1 - 2.7 theta_c) / (d1^0.33 d2^0.38)`; large = easy.
/// Valid for `theta_c < 4.1 / 2.7 = 1.52` rad (the exponent turns negative beyond), which
/// [`crate::geometry::MAX_CUT`] respects.
pub fn subjective_kappa(cut: f64, d1: f64, d2: f64) -> f64 {
    KappaModel::K5.eval(cut, d1, d2, 0.0)
}

/// Objective difficulty of player one (Sec. 4.6): `P_o = 0.36 kappa + 0.27` for
/// `kappa <= 2.02`, else 1 (and never below 0).
pub fn objective_difficulty(kappa: f64) -> f64 {
    if kappa > 2.02 { 1.0 } else { (0.36 * kappa + 0.27).clamp(0.0, 1.0) }
}

/// Pocket probability (4.5) with independent normal impulse and angle:
/// `P_p = int_{p_l}^{p_u} N_p dp * int_{theta_l}^{theta_u} N_theta dtheta`.
pub fn pocket_probability(theta: (f64, f64), mu_theta: f64, sigma_theta: f64, impulse: (f64, f64), mu_p: f64, sigma_p: f64) -> f64 {
    interval_probability(theta.0, theta.1, mu_theta, sigma_theta) * interval_probability(impulse.0, impulse.1, mu_p, sigma_p)
}

/// The approximation of (4.5) when the impulse does not limit: `P_p ~ int N_theta`, aimed
/// at theta_m: `2 Phi(AAD / sigma_theta) - 1`.
pub fn pocket_probability_aad(aad: f64, sigma_theta: f64) -> f64 {
    interval_probability(-aad, aad, 0.0, sigma_theta)
}

/// Limiting angles of a stroke found with the simulator (4.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulatedAad {
    pub theta_l: f64,
    pub theta_u: f64,
    /// Simulator shots spent.
    pub shots: usize,
}

impl SimulatedAad {
    /// Mean angle theta_m = (theta_l + theta_u) / 2.
    pub fn theta_m(&self) -> f64 {
        0.5 * (self.theta_l + self.theta_u)
    }
    /// AAD = theta_u - theta_m (4.3).
    pub fn aad(&self) -> f64 {
        0.5 * (self.theta_u - self.theta_l)
    }
}

/// The AAD (4.3) of `shot` with the simulator: from a pocketing angle near the geometric
/// theta_m, expand and bisect (to `tol` rad) to the limiting angles theta_l, theta_u at which
/// the target just drops into the intended pocket, with a centre-ball stroke of `impulse`.
/// `Ok(None)` when no angle near the nominal one pockets the ball. The interval found is the
/// connected one around the first pocketing angle.
pub fn simulated_aad<S: ShotSimulator + ?Sized>(
    sim: &S,
    table: &TableState,
    shot: &DirectShot,
    impulse: f64,
    tol: f64,
) -> Result<Option<SimulatedAad>> {
    check_range("impulse", impulse, 1e-6, f64::MAX, "a positive impulse in N s")?;
    check_range("tol", tol, 1e-9, 0.1, "a tolerance in (1e-9, 0.1] rad")?;
    let mut shots = 0usize;
    let mut pots = |theta: f64| -> Result<bool> {
        shots += 1;
        let out = sim.simulate(table, &Stroke::centre(impulse, theta))?;
        Ok(out.pocketed().any(|(b, p)| b == shot.target && p == shot.pocket))
    };
    let step = shot.aad.max(1e-3);
    let mut start = None;
    for k in [0.0, 0.25, -0.25, 0.5, -0.5, 1.0, -1.0] {
        let th = shot.theta_m + k * step;
        if pots(th)? {
            start = Some(th);
            break;
        }
    }
    let Some(th0) = start else { return Ok(None) };
    let mut edge = |dir: f64| -> Result<f64> {
        let (mut good, mut s) = (th0, step);
        let mut bad = th0 + dir * s;
        let mut n = 0;
        while pots(bad)? {
            good = bad;
            s *= 2.0;
            bad = good + dir * s;
            n += 1;
            if n > 8 {
                return Ok(good);
            }
        }
        while (bad - good).abs() > tol {
            let mid = 0.5 * (good + bad);
            if pots(mid)? { good = mid } else { bad = mid }
        }
        Ok(0.5 * (good + bad))
    };
    let theta_u = edge(1.0)?;
    let theta_l = edge(-1.0)?;
    Ok(Some(SimulatedAad { theta_l, theta_u, shots }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kappa_five_matches_the_printed_formula_and_orders_difficulty() {
        let (c, d1, d2) = (0.3f64, 0.5f64, 0.7f64);
        let by_hand = c.cos().powf(4.1 - 2.7 * c) / (d1.powf(0.33) * d2.powf(0.38));
        assert!((subjective_kappa(c, d1, d2) - by_hand).abs() < 1e-12);
        // Easier when closer or straighter.
        assert!(subjective_kappa(0.1, 0.5, 0.5) > subjective_kappa(0.6, 0.5, 0.5));
        assert!(subjective_kappa(0.3, 0.3, 0.5) > subjective_kappa(0.3, 0.9, 0.5));
        assert!(subjective_kappa(0.3, 0.5, 0.2) > subjective_kappa(0.3, 0.5, 1.2));
    }

    #[test]
    fn objective_difficulty_is_the_capped_line() {
        assert!((objective_difficulty(1.0) - 0.63).abs() < 1e-12);
        assert_eq!(objective_difficulty(2.5), 1.0);
        // Continuous to within rounding at the cap (0.36 * 2.02 + 0.27 = 0.9972).
        assert!((objective_difficulty(2.02) - 0.9972).abs() < 1e-12);
        assert_eq!(objective_difficulty(0.0), 0.27);
    }

    #[test]
    fn pocket_probability_limits() {
        // Wide tolerance: certain; 1 sigma: 68.27 %.
        assert!((pocket_probability_aad(1.0, 0.01) - 1.0).abs() < 1e-9);
        assert!((pocket_probability_aad(0.012, 0.012) - 0.682_689_5).abs() < 1e-6);
        let p = pocket_probability((-0.01, 0.01), 0.0, 0.01, (0.1, 0.5), 0.3, 0.03);
        assert!((p - 0.682_689_5).abs() < 1e-6);
    }

    #[test]
    fn table_4_2_selection_finds_the_generating_form_and_can_fail() {
        // Data generated from kappa_5 (Table 4.2's row, 60 scenarios, noise 0.03): the
        // selection ranks kappa_5 first. Data generated from kappa_1 instead: kappa_5 is
        // *not* first (the selection is not rigged towards the thesis' answer).
        let d5 = synthetic_ranking(KappaModel::K5, &KappaModel::K5.table_parameters(), 60, 0.03, 5);
        let sel = select_kappa_model(&d5, 2, 400);
        assert_eq!(sel[0].0, KappaModel::K5, "{:?}", sel.iter().map(|s| (s.0, s.2)).collect::<Vec<_>>());
        // Noise 0.03 on 60 scenarios: Gamma_2 about 60 * 0.03^2 = 0.054.
        assert!(sel[0].2 < 0.12, "{}", sel[0].2);
        let d1 = synthetic_ranking(KappaModel::K1, &KappaModel::K1.table_parameters(), 60, 0.03, 6);
        let sel1 = select_kappa_model(&d1, 2, 400);
        assert_ne!(sel1[0].0, KappaModel::K5, "{:?}", sel1.iter().map(|s| (s.0, s.2)).collect::<Vec<_>>());
    }

    #[test]
    fn expert_measure_is_4_4() {
        assert!((expert_kappa(0.0, 0.5, 0.5) - 4.0).abs() < 1e-12);
    }
}
