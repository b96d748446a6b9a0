//! Two-sample tests on win counts (the thesis uses a two-sample t-test, Fig. 4.7/4.8).

use crate::normal::phi;

/// Result of a two-sample test.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TestResult {
    /// Test statistic (t or z).
    pub statistic: f64,
    /// Two-sided p-value.
    pub p_value: f64,
}

/// Welch's two-sample t-test on Bernoulli samples: `k1` successes out of `n1` against `k2`
/// out of `n2` (sample variances with n - 1; Welch-Satterthwaite degrees of freedom; the
/// t distribution through the regularised incomplete beta function).
pub fn welch_t_bernoulli(k1: usize, n1: usize, k2: usize, n2: usize) -> TestResult {
    let (n1f, n2f) = (n1 as f64, n2 as f64);
    let (m1, m2) = (k1 as f64 / n1f, k2 as f64 / n2f);
    let v1 = m1 * (1.0 - m1) * n1f / (n1f - 1.0);
    let v2 = m2 * (1.0 - m2) * n2f / (n2f - 1.0);
    let se2 = v1 / n1f + v2 / n2f;
    if se2 <= 0.0 {
        return TestResult { statistic: 0.0, p_value: if m1 == m2 { 1.0 } else { 0.0 } };
    }
    let t = (m1 - m2) / se2.sqrt();
    let df = se2 * se2 / ((v1 / n1f).powi(2) / (n1f - 1.0) + (v2 / n2f).powi(2) / (n2f - 1.0));
    TestResult { statistic: t, p_value: student_t_two_sided(t, df) }
}

/// Two-proportion z-test (pooled), two-sided.
pub fn two_proportion_z(k1: usize, n1: usize, k2: usize, n2: usize) -> TestResult {
    let (n1f, n2f) = (n1 as f64, n2 as f64);
    let p = (k1 + k2) as f64 / (n1f + n2f);
    let se = (p * (1.0 - p) * (1.0 / n1f + 1.0 / n2f)).sqrt();
    if se == 0.0 {
        return TestResult { statistic: 0.0, p_value: 1.0 };
    }
    let z = (k1 as f64 / n1f - k2 as f64 / n2f) / se;
    TestResult { statistic: z, p_value: 2.0 * (1.0 - phi(z.abs())) }
}

/// Paired wins of two arms on the same games (McNemar's situation): `b` games won by arm
/// a only, `c` won by arm b only (the concordant games carry no information on the
/// difference). The exact two-sided binomial test of `b` against Bin(b + c, 1/2):
/// `p = min(1, 2 P(X <= min(b, c)))`; the statistic is McNemar's `(b - c)^2 / (b + c)`.
pub fn mcnemar_exact(b: usize, c: usize) -> TestResult {
    let n = b + c;
    if n == 0 {
        return TestResult { statistic: 0.0, p_value: 1.0 };
    }
    let k = b.min(c);
    let ln_half_n = n as f64 * 0.5f64.ln();
    let ln_choose = |i: usize| ln_gamma(n as f64 + 1.0) - ln_gamma(i as f64 + 1.0) - ln_gamma((n - i) as f64 + 1.0);
    let tail: f64 = (0..=k).map(|i| (ln_choose(i) + ln_half_n).exp()).sum();
    let d = b as f64 - c as f64;
    TestResult { statistic: d * d / n as f64, p_value: (2.0 * tail).min(1.0) }
}

/// `P(|T| > |t|)` for Student's t with `df` degrees of freedom: `I_{df/(df+t^2)}(df/2, 1/2)`.
pub fn student_t_two_sided(t: f64, df: f64) -> f64 {
    incomplete_beta(0.5 * df, 0.5, df / (df + t * t))
}

/// Regularised incomplete beta `I_x(a, b)` (continued fraction, Numerical Recipes `betai`).
pub fn incomplete_beta(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln();
    if x < (a + 1.0) / (a + b + 2.0) { ln_front.exp() * beta_cf(a, b, x) / a } else { 1.0 - ln_front.exp() * beta_cf(b, a, 1.0 - x) / b }
}

fn beta_cf(a: f64, b: f64, x: f64) -> f64 {
    let tiny = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < tiny {
        d = tiny;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < tiny { tiny } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < tiny { tiny } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 3e-14 {
            break;
        }
    }
    h
}

/// ln Gamma(x) by the Lanczos approximation (g = 7, 9 terms), x > 0.
pub fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_distribution_matches_tables() {
        // t = 2.228 at df = 10 is the 97.5 % quantile; t = 1.96 at large df ~ 5 %.
        assert!((student_t_two_sided(2.228, 10.0) - 0.05).abs() < 2e-4);
        assert!((student_t_two_sided(1.959_964, 1e6) - 0.05).abs() < 1e-5);
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
    }

    #[test]
    fn mcnemar_exact_matches_hand_computed_binomial_tails() {
        // b = 2, c = 8: 2 * (C(10,0) + C(10,1) + C(10,2)) / 2^10 = 2 * 56 / 1024 = 0.109375.
        let r = mcnemar_exact(2, 8);
        assert!((r.p_value - 0.109_375).abs() < 1e-12, "{r:?}");
        assert!((r.statistic - 3.6).abs() < 1e-12);
        // b = 0, c = 6: 2 / 64 = 0.03125; symmetric in (b, c); ties give 1.
        assert!((mcnemar_exact(0, 6).p_value - 0.031_25).abs() < 1e-12);
        assert_eq!(mcnemar_exact(6, 0).p_value, mcnemar_exact(0, 6).p_value);
        assert_eq!(mcnemar_exact(5, 5).p_value, 1.0);
        assert_eq!(mcnemar_exact(0, 0).p_value, 1.0);
        // Large n: 100 vs 140 discordant (normal approximation z = 40 / sqrt(240) = 2.582,
        // two-sided 0.0098; the exact tail is a little larger).
        let big = mcnemar_exact(100, 140).p_value;
        assert!(big > 0.009 && big < 0.0135, "{big}");
    }

    #[test]
    fn thesis_counts_give_small_p_values() {
        // 720 vs 794 of 2400 (Fig. 4.7): a difference of 74 games.
        let r = welch_t_bernoulli(794, 2400, 720, 2400);
        let z = two_proportion_z(794, 2400, 720, 2400);
        assert!(r.p_value < 0.05 && (r.p_value - z.p_value).abs() < 1e-3, "{r:?} {z:?}");
        assert_eq!(welch_t_bernoulli(10, 20, 10, 20).p_value, 1.0);
    }
}
