//! The normal distribution: density, CDF (through a Chebyshev-fitted erfc) and a seeded
//! Box-Muller sampler, so no extra dependency is needed.

use rand::Rng;

/// Complementary error function, fractional error below 1.2e-7 everywhere
/// (Numerical Recipes' Chebyshev fit `erfcc`).
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let ans = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07 + t * (-1.135_203_98 + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { ans } else { 2.0 - ans }
}

/// Standard normal CDF `Phi(x) = erfc(-x / sqrt 2) / 2`.
pub fn phi(x: f64) -> f64 {
    0.5 * erfc(-x / std::f64::consts::SQRT_2)
}

/// Probability that `N(mu, sigma^2)` falls in `[lo, hi]`; `sigma = 0` is a point mass.
pub fn interval_probability(lo: f64, hi: f64, mu: f64, sigma: f64) -> f64 {
    if hi <= lo {
        return 0.0;
    }
    if sigma <= 0.0 {
        return if (lo..=hi).contains(&mu) { 1.0 } else { 0.0 };
    }
    (phi((hi - mu) / sigma) - phi((lo - mu) / sigma)).max(0.0)
}

/// Standard normal quantile `Phi^{-1}(p)` for `p` in (0, 1) (bisection on [`phi`] to 1e-12;
/// clamped to +-10 at the ends).
pub fn quantile(p: f64) -> f64 {
    if p <= 0.0 {
        return -10.0;
    }
    if p >= 1.0 {
        return 10.0;
    }
    let (mut lo, mut hi) = (-10.0, 10.0);
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if phi(mid) < p { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// Mean of the upper tail of `N(0, sigma^2)` beyond `a`: `E[x | x > a] = sigma phi(a/sigma) /
/// (1 - Phi(a/sigma))` (the miss nodes of the planner's opponent quadrature).
pub fn upper_tail_mean(a: f64, sigma: f64) -> f64 {
    if sigma <= 0.0 {
        return a;
    }
    let z = a / sigma;
    let tail = (1.0 - phi(z)).max(1e-300);
    let pdf = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
    (sigma * pdf / tail).max(a)
}

/// Normal density `N(x; mu, sigma^2)`.
pub fn density(x: f64, mu: f64, sigma: f64) -> f64 {
    let z = (x - mu) / sigma;
    (-0.5 * z * z).exp() / (sigma * (2.0 * std::f64::consts::PI).sqrt())
}

/// One standard normal sample (Box-Muller; uses two uniforms).
pub fn standard_sample<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_matches_tabulated_values() {
        // Abramowitz & Stegun Table 26.1.
        for (x, p) in [(0.0, 0.5), (1.0, 0.841_344_746), (1.96, 0.975_002_105), (-2.5, 0.006_209_665)] {
            assert!((phi(x) - p).abs() < 2e-7, "phi({x}) = {} vs {p}", phi(x));
        }
    }

    #[test]
    fn quantile_inverts_phi_and_the_tail_mean_is_the_mills_ratio() {
        for p in [0.025, 0.5, 0.841_344_746, 0.975] {
            assert!((phi(quantile(p)) - p).abs() < 1e-9, "{p}");
        }
        assert!((quantile(0.975) - 1.959_964).abs() < 1e-5);
        // E[x | x > 0] = sigma sqrt(2 / pi).
        assert!((upper_tail_mean(0.0, 2.0) - 2.0 * (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-6);
        // Far tail: about a + sigma^2 / a.
        assert!((upper_tail_mean(5.0, 1.0) - 5.186).abs() < 1e-2);
    }

    #[test]
    fn sampler_has_unit_variance() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| standard_sample(&mut rng)).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01 && (var - 1.0).abs() < 0.01, "mean {mean} var {var}");
    }
}
