//! DTW against a brute-force search over all warping paths; GMR recovering a known mean and
//! variance; the prototype of time-warped demonstrations; strengths from variance; bad input.
mod pl_common;
use mimic_control::demo::{DemoError, Demonstration, EmOptions, PrototypeOptions, dtw, gmr, prototype, warp_onto};
use mimic_control::pl_field::{PlError, kappa_from_covariances};
use pl_common::{Rng, dist};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// The minimum over every monotone path from (0, 0) to (n-1, k-1), by exhaustive recursion.
fn brute_force(a: &[f64], b: &[f64], m: usize, i: usize, j: usize) -> f64 {
    let c = dist(&a[i * m..(i + 1) * m], &b[j * m..(j + 1) * m]);
    let (n, k) = (a.len() / m, b.len() / m);
    if i == n - 1 && j == k - 1 {
        return c;
    }
    let mut best = f64::INFINITY;
    if i + 1 < n {
        best = best.min(brute_force(a, b, m, i + 1, j));
    }
    if j + 1 < k {
        best = best.min(brute_force(a, b, m, i, j + 1));
    }
    if i + 1 < n && j + 1 < k {
        best = best.min(brute_force(a, b, m, i + 1, j + 1));
    }
    c + best
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: RngSeed::Fixed(0xd7e), failure_persistence: None, ..ProptestConfig::default() })]
    #[test]
    fn dtw_equals_brute_force(m in 1usize..=3, n in 1usize..=6, k in 1usize..=6, seed in any::<u64>()) {
        let mut rng = Rng(seed);
        let a: Vec<f64> = (0..n * m).map(|_| rng.range(-1.0, 1.0)).collect();
        let b: Vec<f64> = (0..k * m).map(|_| rng.range(-1.0, 1.0)).collect();
        let w = dtw(&a, &b, m).unwrap();
        let reference = brute_force(&a, &b, m, 0, 0);
        prop_assert!((w.cost - reference).abs() < 1e-12, "dtw {} brute force {}", w.cost, reference);
        // the path is valid and its cost is the reported one
        prop_assert_eq!(w.path[0], (0, 0));
        prop_assert_eq!(*w.path.last().unwrap(), (n - 1, k - 1));
        for s in w.path.windows(2) {
            let (di, dj) = (s[1].0 - s[0].0, s[1].1 - s[0].1);
            prop_assert!(di <= 1 && dj <= 1 && di + dj >= 1);
        }
        let along: f64 = w.path.iter().map(|&(i, j)| dist(&a[i * m..(i + 1) * m], &b[j * m..(j + 1) * m])).sum();
        prop_assert!((along - w.cost).abs() < 1e-12);
    }
}

#[test]
fn warping_undoes_a_time_stretch() {
    let a: Vec<f64> = (0..20).flat_map(|i| [(i as f64 * 0.3).sin(), i as f64 * 0.1]).collect();
    // b repeats every third sample of a: the same path, slower in places
    let b: Vec<f64> =
        (0..20).flat_map(|i| if i % 3 == 0 { vec![i; 3] } else { vec![i] }).flat_map(|i| a[2 * i..2 * i + 2].to_vec()).collect();
    let w = dtw(&a, &b, 2).unwrap();
    assert!(w.cost < 1e-12);
    let back = warp_onto(&a, &b, 2).unwrap();
    assert!(back.iter().zip(&a).all(|(x, y)| (x - y).abs() < 1e-12));
}

/// Demonstrations of `x(t) = (sin 2t, 0.5 t)` with noise of std `sigma(t)` per axis.
fn noisy(rng: &mut Rng, count: usize, sigma: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut samples = Vec::new();
    for _ in 0..count {
        for j in 0..100 {
            let t = j as f64 * 0.02;
            samples.extend_from_slice(&[t, (2.0 * t).sin() + sigma(t) * rng.normal(), 0.5 * t + sigma(t) * rng.normal()]);
        }
    }
    samples
}

#[test]
fn gmr_recovers_a_known_mean_and_variance() {
    let mut rng = Rng(21);
    let sigma = |t: f64| 0.01 + 0.04 * t / 2.0;
    let samples = noisy(&mut rng, 60, sigma);
    let g = gmr::fit(&samples, 3, &EmOptions { components: 8, ..EmOptions::default() }).unwrap();
    let (mut worst_mean, mut worst_std) = (0.0f64, 0.0f64);
    for j in 10..90 {
        let t = j as f64 * 0.02;
        let (mean, cov) = g.regress(t);
        worst_mean = worst_mean.max((mean[0] - (2.0 * t).sin()).abs()).max((mean[1] - 0.5 * t).abs());
        for d in 0..2 {
            worst_std = worst_std.max((cov[(d, d)].sqrt() / sigma(t) - 1.0).abs());
        }
    }
    println!("GMR (K = 8, 60 demos): worst mean error {worst_mean:.4}, worst relative std error {worst_std:.3}");
    // 8 local-linear components on sin(2t) over [0, 2]: a model bias of about 0.01 (measured 0.0103)
    assert!(worst_mean < 0.015, "mean off by {worst_mean}");
    assert!(worst_std < 0.3, "std off by {:.0} %", 100.0 * worst_std);
}

#[test]
fn gmr_with_one_component_is_linear_least_squares() {
    let mut rng = Rng(2);
    let samples: Vec<f64> = (0..200)
        .flat_map(|j| {
            let t = j as f64 * 0.01;
            [t, 0.3 + 1.7 * t + 0.05 * rng.normal()]
        })
        .collect();
    let g = gmr::fit(&samples, 2, &EmOptions { components: 1, reg: 0.0, ..EmOptions::default() }).unwrap();
    // closed-form least squares line
    let n = 200.0;
    let (st, sx) = samples.chunks(2).fold((0.0, 0.0), |(a, b), r| (a + r[0], b + r[1]));
    let (mt, mx) = (st / n, sx / n);
    let (stt, stx) = samples.chunks(2).fold((0.0, 0.0), |(a, b), r| (a + (r[0] - mt).powi(2), b + (r[0] - mt) * (r[1] - mx)));
    let slope = stx / stt;
    for t in [0.0, 0.7, 1.9] {
        let (mean, _) = g.regress(t);
        assert!((mean[0] - (mx + slope * (t - mt))).abs() < 1e-9);
    }
}

fn demos_through_a_gap(rng: &mut Rng, count: usize) -> Vec<Demonstration> {
    (0..count)
        .map(|k| {
            let start_y = 0.3 * (k as f64 - 2.0);
            let n = 80 + 15 * k; // different durations / speeds
            let times: Vec<f64> = (0..n).map(|j| j as f64 * 0.02).collect();
            let points = (0..n)
                .flat_map(|j| {
                    let s = (j as f64 / (n - 1) as f64).powf(0.8 + 0.1 * k as f64); // time warp
                    let y = start_y * (1.0 - (s / 0.5).min(1.0)).powi(2); // converges to 0 by s = 0.5
                    let noise = 0.002 + 0.02 * (1.0 - (s / 0.5).min(1.0));
                    [s, y + noise * rng.normal()]
                })
                .collect();
            Demonstration { times, points }
        })
        .collect()
}

#[test]
fn prototype_of_demonstrations_has_small_variance_where_they_agree() {
    let mut rng = Rng(8);
    let demos = demos_through_a_gap(&mut rng, 5);
    let p = prototype(&demos, 2, &PrototypeOptions { samples: 40, em: EmOptions { components: 6, reg: 1e-6, ..EmOptions::default() } })
        .unwrap();
    assert_eq!((p.times.len(), p.points.len(), p.covs.len()), (40, 80, 160));
    let det = |i: usize| p.covs[i * 4] * p.covs[i * 4 + 3] - p.covs[i * 4 + 1] * p.covs[i * 4 + 2];
    let (early, late) = (det(3), det(30));
    println!("prototype det Sigma: early {early:.3e}, late {late:.3e}");
    assert!(early > 20.0 * late, "spread at the start must exceed the spread in the gap");
    // the prototype runs through the gap (y ~ 0) in its second half
    for i in 25..40 {
        assert!(p.points[2 * i + 1].abs() < 0.02, "y = {} at sample {i}", p.points[2 * i + 1]);
    }
    let kappa = kappa_from_covariances(&p.covs, 2, 0.2, 10.0).unwrap();
    assert!(kappa[30] > 5.0 * kappa[3], "kappa ~ 1 / sqrt(det Sigma): {} vs {}", kappa[30], kappa[3]);
    let top = kappa.iter().cloned().fold(0.0, f64::max);
    assert!((top - 10.0).abs() < 1e-12 && kappa.iter().all(|k| *k >= 0.2));
}

#[test]
fn kappa_is_inversely_proportional_to_the_root_determinant() {
    // three points in 2D: Sigma = s^2 I, segment Sigma = mean of its ends
    let covs = [1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 4.0, 0.0, 0.0, 4.0];
    let k = kappa_from_covariances(&covs, 2, 1e-3, 8.0).unwrap();
    assert!((k[0] - 8.0).abs() < 1e-12);
    assert!((k[1] - 8.0 * 1.0 / 2.5).abs() < 1e-12); // det(2.5 I) = 6.25
}

#[test]
fn bad_demonstrations_give_typed_errors() {
    let o = PrototypeOptions::default();
    assert_eq!(prototype(&[], 2, &o).unwrap_err(), DemoError::NoDemonstrations);
    let d = Demonstration { times: vec![0.0, 1.0], points: vec![0.0, 0.0, 1.0] };
    assert!(matches!(prototype(&[d], 2, &o), Err(DemoError::Length { .. })));
    let d = Demonstration { times: vec![0.0], points: vec![0.0, 0.0] };
    assert!(matches!(prototype(&[d], 2, &o), Err(DemoError::TooShort { .. })));
    let d = Demonstration { times: vec![0.0, 1.0], points: vec![0.0, f64::NAN, 1.0, 1.0] };
    assert!(matches!(prototype(&[d], 2, &o), Err(DemoError::NonFinite { index: 1, .. })));
    let d = Demonstration { times: vec![0.0, 0.0], points: vec![0.0, 0.0, 1.0, 1.0] };
    assert!(matches!(prototype(&[d], 2, &o), Err(DemoError::NonIncreasingTime { demo: 0, index: 1 })));
    let d = Demonstration { times: vec![0.0, 1.0], points: vec![0.0, 0.0, 1.0, 1.0] };
    assert!(matches!(prototype(std::slice::from_ref(&d), 0, &o), Err(DemoError::ZeroDimension)));
    // too few samples for the GMM
    assert!(matches!(prototype(&[d], 2, &o), Err(DemoError::TooShort { what: "samples", .. })));
    assert!(matches!(dtw(&[], &[1.0], 1), Err(DemoError::TooShort { what: "a", .. })));
    assert!(matches!(dtw(&[1.0, 2.0], &[], 2), Err(DemoError::TooShort { what: "b", .. })));
    assert!(matches!(dtw(&[1.0, 2.0, 3.0], &[1.0, 2.0], 2), Err(DemoError::Length { .. })));
    assert!(matches!(
        gmr::fit(&[0.0; 30], 3, &EmOptions { components: 0, ..EmOptions::default() }),
        Err(DemoError::Parameter { what: "components", .. })
    ));
    assert!(matches!(
        gmr::fit(&[0.0; 30], 3, &EmOptions { components: 2, ..EmOptions::default() }),
        Err(DemoError::Parameter { what: "time span", .. })
    ));
    assert!(matches!(kappa_from_covariances(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], 2, 0.1, 1.0), Err(PlError::Strength { .. })));
    assert!(matches!(kappa_from_covariances(&[1.0; 8], 2, 2.0, 1.0), Err(PlError::Parameter { what: "kappa_max", .. })));
}
