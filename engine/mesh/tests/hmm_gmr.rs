//! The CHMM (Baum-Welch, forward algorithm) and GMR of thesis Sec. 3.6 against independent
//! references written here: a brute-force sum over all state paths, recovery of a known
//! model from its samples, and GMR of a known mixture computed by hand.

use approx::assert_relative_eq;
use mimic_mesh::MeshError;
use mimic_mesh::gmr::{Gmr, GmrVariance};
use mimic_mesh::hmm::{Chmm, ChmmParameters, Demonstration, Topology, TrainOptions, train};

/// SplitMix64 with Box-Muller: a small, seeded generator so the tests need no dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// The bivariate normal density of `(x, y)` with mean `(mx, my)` and covariance
/// `[[sxx, sxy], [sxy, syy]]`, written out (no factorisation).
fn normal2(x: f64, y: f64, mx: f64, my: f64, sxx: f64, sxy: f64, syy: f64) -> f64 {
    let det = sxx * syy - sxy * sxy;
    let (dx, dy) = (x - mx, y - my);
    let q = (syy * dx * dx - 2.0 * sxy * dx * dy + sxx * dy * dy) / det;
    (-0.5 * q).exp() / (std::f64::consts::TAU * det.sqrt())
}

fn normal1(x: f64, m: f64, v: f64) -> f64 {
    (-0.5 * (x - m).powi(2) / v).exp() / (std::f64::consts::TAU * v).sqrt()
}

/// The emission density as the thesis writes the model: for each dimension a 2-D Gaussian
/// over `(d_i, t)`; dimensions independent given `t`, so
/// `b(t, d) = Π_i N2((d_i, t)) / N(t)^{m-1}`.
fn emission_ref(p: &ChmmParameters, g: usize, t: f64, d: &[f64]) -> f64 {
    let m = d.len();
    let mut b = 1.0;
    for (i, &di) in d.iter().enumerate() {
        let idx = g * m + i;
        b *= normal2(di, t, p.mu_s[idx], p.mu_t[g], p.var_s[idx], p.cov_ts[idx], p.var_t[g]);
    }
    b / normal1(t, p.mu_t[g], p.var_t[g]).powi(m as i32 - 1)
}

/// `p(X)` by summing `π_{s0} b_{s0}(x_0) Π a_{s_{j-1} s_j} b_{s_j}(x_j)` over all `K^T`
/// state paths.
fn brute_force_likelihood(p: &ChmmParameters, times: &[f64], mesh: &[f64], m: usize) -> f64 {
    let k = p.prior.len();
    let t_len = times.len();
    let mut total = 0.0;
    let paths = k.pow(t_len as u32);
    for code in 0..paths {
        let mut c = code;
        let mut path = Vec::with_capacity(t_len);
        for _ in 0..t_len {
            path.push(c % k);
            c /= k;
        }
        let mut pr = p.prior[path[0]];
        for j in 0..t_len {
            if j > 0 {
                pr *= p.transition[path[j - 1] * k + path[j]];
            }
            pr *= emission_ref(p, path[j], times[j], &mesh[j * m..(j + 1) * m]);
        }
        total += pr;
    }
    total
}

fn tiny_model(k: usize, left_right: bool) -> ChmmParameters {
    let m = 2;
    let mut transition = vec![0.0; k * k];
    for g in 0..k {
        for h in 0..k {
            transition[g * k + h] = if left_right {
                match h as isize - g as isize {
                    0 if g + 1 == k => 1.0,
                    0 => 0.7,
                    1 => 0.3,
                    _ => 0.0,
                }
            } else if g == h {
                0.6
            } else {
                0.4 / (k - 1) as f64
            };
        }
    }
    let mut prior = vec![0.0; k];
    if left_right {
        prior[0] = 1.0;
    } else {
        prior.iter_mut().enumerate().for_each(|(g, p)| *p = (g + 1) as f64);
        let s: f64 = prior.iter().sum();
        prior.iter_mut().for_each(|p| *p /= s);
    }
    let mut mu_s = Vec::new();
    let mut cov_ts = Vec::new();
    let mut var_s = Vec::new();
    for g in 0..k {
        for i in 0..m {
            mu_s.push(1.0 + 0.5 * g as f64 - 0.3 * i as f64);
            cov_ts.push(0.01 * (1.0 + g as f64) * if i == 0 { 1.0 } else { -1.0 });
            var_s.push(0.04 + 0.01 * (g + i) as f64);
        }
    }
    ChmmParameters {
        prior,
        transition,
        weight: vec![1.0 / k as f64; k],
        mu_t: (0..k).map(|g| (g as f64 + 0.5) / k as f64).collect(),
        var_t: (0..k).map(|g| 0.02 + 0.005 * g as f64).collect(),
        mu_s,
        cov_ts,
        var_s,
    }
}

#[test]
fn emission_factorisation_matches_the_bivariate_form() {
    let p = tiny_model(3, false);
    let model = Chmm::from_parameters(p.clone()).unwrap();
    for (g, t, d) in [(0, 0.1, [1.1, 0.6]), (1, 0.5, [1.4, 1.3]), (2, 0.93, [2.3, 1.6])] {
        assert_relative_eq!(model.log_emission(g, t, &d).unwrap(), emission_ref(&p, g, t, &d).ln(), max_relative = 1e-12);
    }
}

#[test]
fn forward_equals_brute_force_sum_over_all_paths() {
    let mut rng = Rng(7);
    for (k, t_len, left_right) in [(2, 7, false), (3, 6, false), (3, 5, true), (2, 1, false)] {
        let p = tiny_model(k, left_right);
        let model = Chmm::from_parameters(p.clone()).unwrap();
        let times: Vec<f64> = (0..t_len).map(|j| j as f64 / t_len as f64).collect();
        let mesh: Vec<f64> = (0..t_len * 2).map(|_| 1.0 + 0.3 * rng.normal()).collect();
        let demo = Demonstration::new(&times, &mesh, 2).unwrap();
        let ll = model.log_likelihood(&demo).unwrap();
        let reference = brute_force_likelihood(&p, &times, &mesh, 2).ln();
        assert_relative_eq!(ll, reference, max_relative = 1e-11, epsilon = 1e-11);
    }
}

/// Demonstrations of a smooth motion with `m` mesh elements, different lengths and speeds.
fn motion_demos(m: usize, lengths: &[usize], noise: f64, seed: u64) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut rng = Rng(seed);
    lengths
        .iter()
        .enumerate()
        .map(|(n, &t_len)| {
            let times: Vec<f64> = (0..t_len).map(|j| j as f64 / (t_len - 1) as f64).collect();
            let amp = 1.0 + 0.1 * n as f64;
            let mut mesh = Vec::with_capacity(t_len * m);
            for &t in &times {
                for i in 0..m {
                    let base = 0.5 + 0.5 * i as f64 / m as f64;
                    let wave = 0.2 * amp * (std::f64::consts::PI * (t + 0.3 * i as f64)).sin();
                    mesh.push(base + wave + noise * rng.normal());
                }
            }
            (times, mesh)
        })
        .collect()
}

#[test]
fn baum_welch_log_likelihood_rises_monotonically() {
    let data = motion_demos(6, &[60, 75, 90, 68], 0.02, 11);
    let demos: Vec<_> = data.iter().map(|(t, d)| Demonstration::new(t, d, 6).unwrap()).collect();
    for topology in [Topology::LeftRight, Topology::Ergodic] {
        let opts = TrainOptions { states: 5, topology, max_iter: 60, tol: 0.0, ..TrainOptions::default() };
        let (model, report) = train(&demos, &opts).unwrap();
        let ll = &report.log_likelihood;
        assert!(ll.len() >= 10, "{topology:?}: only {} E-steps", ll.len());
        for w in ll.windows(2) {
            assert!(w[1] >= w[0] - 1e-9 * w[0].abs(), "{topology:?}: log-likelihood fell {} -> {}", w[0], w[1]);
        }
        assert!(ll.last().unwrap() > &(ll[0] + 1.0), "{topology:?}: {ll:?}");
        // The report's last entry is the returned model's likelihood.
        let total: f64 = demos.iter().map(|d| model.log_likelihood(d).unwrap()).sum();
        assert_relative_eq!(total, *ll.last().unwrap(), max_relative = 1e-10);
        if topology == Topology::LeftRight {
            let p = model.parameters();
            // Zero transitions stay zero: the states remain ordered in time.
            for g in 0..5 {
                for h in 0..5 {
                    if h < g || h > g + 1 {
                        assert_eq!(p.transition[g * 5 + h], 0.0);
                    }
                }
                if g > 0 {
                    assert!(p.mu_t[g] > p.mu_t[g - 1]);
                }
            }
        }
    }
}

#[test]
fn convergence_test_stops_before_max_iter() {
    let data = motion_demos(3, &[50, 60], 0.02, 3);
    let demos: Vec<_> = data.iter().map(|(t, d)| Demonstration::new(t, d, 3).unwrap()).collect();
    let opts = TrainOptions { states: 3, max_iter: 500, tol: 1e-8, ..TrainOptions::default() };
    let (_, report) = train(&demos, &opts).unwrap();
    assert!(report.converged);
    assert!(report.iterations < 500);
    assert_eq!(report.log_likelihood.len(), report.iterations + 1);
}

/// Samples a sequence from a CHMM: a state path from `π, a`, then per state `t ~ N(µ_t,
/// Σ_t)` and `d_i | t` from the conditional Gaussian.
fn sample(p: &ChmmParameters, m: usize, t_len: usize, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let k = p.prior.len();
    let pick = |probs: &[f64], u: f64| {
        let mut acc = 0.0;
        for (g, &pg) in probs.iter().enumerate() {
            acc += pg;
            if u < acc {
                return g;
            }
        }
        probs.len() - 1
    };
    let mut g = pick(&p.prior, rng.uniform());
    let (mut times, mut mesh) = (Vec::new(), Vec::new());
    for j in 0..t_len {
        if j > 0 {
            g = pick(&p.transition[g * k..(g + 1) * k], rng.uniform());
        }
        let t = p.mu_t[g] + p.var_t[g].sqrt() * rng.normal();
        times.push(t);
        for i in 0..m {
            let idx = g * m + i;
            let b = p.cov_ts[idx] / p.var_t[g];
            let cv = p.var_s[idx] - b * p.cov_ts[idx];
            mesh.push(p.mu_s[idx] + b * (t - p.mu_t[g]) + cv.sqrt() * rng.normal());
        }
    }
    (times, mesh)
}

#[test]
fn training_recovers_a_known_two_state_model() {
    let m = 3;
    let truth = ChmmParameters {
        prior: vec![1.0, 0.0],
        transition: vec![0.95, 0.05, 0.0, 1.0],
        weight: vec![0.5, 0.5],
        mu_t: vec![0.25, 0.75],
        var_t: vec![0.01, 0.015],
        mu_s: vec![1.0, 2.0, 0.5, 1.6, 1.2, 0.9],
        cov_ts: vec![0.01, -0.008, 0.0, -0.006, 0.012, 0.003],
        var_s: vec![0.05, 0.04, 0.02, 0.03, 0.05, 0.02],
    };
    let mut rng = Rng(2024);
    let data: Vec<_> = (0..40).map(|_| sample(&truth, m, 40, &mut rng)).collect();
    let demos: Vec<_> = data.iter().map(|(t, d)| Demonstration::new(t, d, m).unwrap()).collect();
    let opts = TrainOptions { states: 2, max_iter: 200, tol: 1e-10, ..TrainOptions::default() };
    let (model, report) = train(&demos, &opts).unwrap();
    assert!(report.converged, "{report:?}");
    let p = model.parameters();
    // About 800 samples per state: standard errors of the means are below 0.01 (spatial,
    // sd <= 0.23) and 0.005 (temporal); the tolerances are ~5 standard errors.
    for g in 0..2 {
        assert!((p.mu_t[g] - truth.mu_t[g]).abs() < 0.02, "mu_t {:?}", p.mu_t);
        assert!((p.var_t[g] - truth.var_t[g]).abs() < 0.003, "var_t {:?}", p.var_t);
        for i in 0..m {
            let idx = g * m + i;
            assert!((p.mu_s[idx] - truth.mu_s[idx]).abs() < 0.04, "mu_s {:?}", p.mu_s);
            assert!((p.var_s[idx] - truth.var_s[idx]).abs() < 0.3 * truth.var_s[idx], "var_s {:?}", p.var_s);
        }
    }
    assert!((p.transition[0] - 0.95).abs() < 0.02, "a {:?}", p.transition);
    assert_eq!(p.transition[2], 0.0);
}

#[test]
fn high_dimensional_mesh_trains_and_gmr_follows_the_motion() {
    let m = 500;
    let data = motion_demos(m, &[100, 120, 90], 0.01, 5);
    let demos: Vec<_> = data.iter().map(|(t, d)| Demonstration::new(t, d, m).unwrap()).collect();
    let opts = TrainOptions { states: 8, max_iter: 30, ..TrainOptions::default() };
    let (model, report) = train(&demos, &opts).unwrap();
    assert!(report.log_likelihood.iter().all(|l| l.is_finite()));
    let gmr = Gmr::new(&model);
    let (mut d_hat, mut var) = (vec![0.0; m], vec![0.0; m]);
    let mut worst: f64 = 0.0;
    for q in 0..=20 {
        let t = q as f64 / 20.0;
        gmr.regress(t, &mut d_hat, &mut var).unwrap();
        for i in 0..m {
            // The mean of the three demonstrations (amplitudes 1.0, 1.1, 1.2).
            let truth = 0.5 + 0.5 * i as f64 / m as f64 + 0.22 * (std::f64::consts::PI * (t + 0.3 * i as f64)).sin();
            worst = worst.max((d_hat[i] - truth).abs());
            assert!(var[i] > 0.0);
        }
    }
    // 8 piecewise-linear states over a half sine of amplitude 0.22: a few cm at most.
    assert!(worst < 0.04, "worst GMR error {worst}");
}

fn known_mixture() -> ChmmParameters {
    ChmmParameters {
        prior: vec![0.5, 0.5],
        transition: vec![0.5, 0.5, 0.5, 0.5],
        weight: vec![0.3, 0.7],
        mu_t: vec![1.0, 2.0],
        var_t: vec![0.25, 0.5],
        mu_s: vec![3.0, -1.0, 5.0, 0.0],
        cov_ts: vec![0.2, 0.1, -0.3, 0.05],
        var_s: vec![0.5, 0.2, 0.8, 0.1],
    }
}

#[test]
fn gmr_reproduces_a_known_mixture_by_hand() {
    let p = known_mixture();
    let model = Chmm::from_parameters(p.clone()).unwrap();
    let m = 2;
    for t in [0.5, 1.4, 1.9, 3.0] {
        // By hand: h_g ∝ w_g N(t), conditional mean and variance by the Schur complement.
        let raw: Vec<f64> = (0..2).map(|g| p.weight[g] * normal1(t, p.mu_t[g], p.var_t[g])).collect();
        let h: Vec<f64> = raw.iter().map(|r| r / (raw[0] + raw[1])).collect();
        let mut hg = [0.0; 2];
        Gmr::new(&model).responsibilities(t, &mut hg).unwrap();
        assert_relative_eq!(hg[0], h[0], max_relative = 1e-12);
        assert_relative_eq!(hg[1], h[1], max_relative = 1e-12);
        for variance in [GmrVariance::Calinon, GmrVariance::TotalVariance] {
            let (mut d_hat, mut var) = ([0.0; 2], [0.0; 2]);
            Gmr::new(&model).with_variance(variance).regress(t, &mut d_hat, &mut var).unwrap();
            for i in 0..m {
                let (mut mean, mut v_cal, mut second) = (0.0, 0.0, 0.0);
                let mut v_within = 0.0;
                for (g, &hg) in h.iter().enumerate() {
                    let idx = g * m + i;
                    let mg = p.mu_s[idx] + p.cov_ts[idx] / p.var_t[g] * (t - p.mu_t[g]);
                    let vg = p.var_s[idx] - p.cov_ts[idx] * p.cov_ts[idx] / p.var_t[g];
                    mean += hg * mg;
                    v_cal += hg * hg * vg;
                    v_within += hg * vg;
                    second += hg * mg * mg;
                }
                let v_total = v_within + second - mean * mean;
                assert_relative_eq!(d_hat[i], mean, max_relative = 1e-12);
                let expected = match variance {
                    GmrVariance::Calinon => v_cal,
                    GmrVariance::TotalVariance => v_total,
                };
                assert_relative_eq!(var[i], expected, max_relative = 1e-10);
            }
        }
    }
}

#[test]
fn gmr_total_variance_bounds_the_calinon_form() {
    let model = Chmm::from_parameters(known_mixture()).unwrap();
    let (mut d1, mut v1, mut d2, mut v2) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 2]);
    for q in 0..50 {
        let t = q as f64 * 0.1 - 1.0;
        Gmr::new(&model).regress(t, &mut d1, &mut v1).unwrap();
        Gmr::new(&model).with_variance(GmrVariance::TotalVariance).regress(t, &mut d2, &mut v2).unwrap();
        assert_eq!(d1, d2);
        for i in 0..2 {
            assert!(v2[i] >= v1[i] - 1e-15);
        }
    }
    // Far from state 0, state 1 takes all: its conditional, exactly.
    Gmr::new(&model).regress(40.0, &mut d1, &mut v1).unwrap();
    let p = known_mixture();
    assert_relative_eq!(d1[0], 5.0 - 0.3 / 0.5 * 38.0, max_relative = 1e-12);
    assert_relative_eq!(v1[0], 0.8 - 0.09 / 0.5, max_relative = 1e-12);
    assert_eq!(p.weight.len(), 2);
}

#[test]
fn bad_inputs_are_refused() {
    let mut p = known_mixture();
    p.var_s[0] = 0.01; // 0.01·0.25 < 0.2²: not positive definite
    assert!(matches!(Chmm::from_parameters(p), Err(MeshError::BadValue { .. })));
    let mut p = known_mixture();
    p.transition[1] = 0.6;
    assert!(Chmm::from_parameters(p).is_err());
    let model = Chmm::from_parameters(known_mixture()).unwrap();
    assert!(matches!(Gmr::new(&model).regress(0.0, &mut [0.0; 3], &mut [0.0; 2]), Err(MeshError::WrongSize { .. })));
    assert!(Gmr::new(&model).regress(f64::NAN, &mut [0.0; 2], &mut [0.0; 2]).is_err());
    assert!(matches!(Demonstration::new(&[0.0, 1.0], &[1.0; 3], 2), Err(MeshError::WrongSize { .. })));
    assert!(matches!(train(&[], &TrainOptions::default()), Err(MeshError::Empty { .. })));
    // Two samples cannot fill five states.
    let demo = Demonstration::new(&[0.0, 1.0], &[1.0, 2.0], 1).unwrap();
    assert!(matches!(train(&[demo], &TrainOptions::default()), Err(MeshError::Empty { .. })));
    assert!(model.log_emission(2, 0.0, &[0.0; 2]).is_err());
    let demo3 = Demonstration::new(&[0.0], &[1.0, 2.0, 3.0], 3).unwrap();
    assert!(model.log_likelihood(&demo3).is_err());
}

#[test]
fn consistent_elements_get_the_larger_weights() {
    // Element 0 is the same in every demonstration (up to 2 mm noise), element 1 varies by
    // ±5 cm between demonstrations: CHMM → GMR → W_t must rank element 0 first at all times.
    let mut rng = Rng(99);
    let data: Vec<(Vec<f64>, Vec<f64>)> = (0..6)
        .map(|n| {
            let t_len = 80 + 7 * n;
            let times: Vec<f64> = (0..t_len).map(|j| j as f64 / (t_len - 1) as f64).collect();
            let offset = 0.05 * (n as f64 - 2.5) / 2.5;
            let mut mesh = Vec::new();
            for &t in &times {
                mesh.push(0.3 + 0.1 * t + 0.002 * rng.normal());
                mesh.push(0.8 - 0.2 * t + offset + 0.002 * rng.normal());
            }
            (times, mesh)
        })
        .collect();
    let demos: Vec<_> = data.iter().map(|(t, d)| Demonstration::new(t, d, 2).unwrap()).collect();
    let opts = TrainOptions { states: 4, ..TrainOptions::default() };
    let (model, _) = train(&demos, &opts).unwrap();
    let gmr = Gmr::new(&model);
    let (mut d_hat, mut var, mut w) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    for q in 0..=10 {
        gmr.regress(q as f64 / 10.0, &mut d_hat, &mut var).unwrap();
        mimic_mesh::cost::weights_from_variance(&var, 0.0, &mut w).unwrap();
        assert_eq!(w[0], 1.0);
        assert!(w[1] < 0.05, "t = {}: W = {w:?}", q as f64 / 10.0);
    }
}
