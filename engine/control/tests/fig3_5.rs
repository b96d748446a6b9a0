//! Fig. 3.5 / Table 3.3: the particle with friction (3.19), standard LQR vs LQR/LTE cost
//! augmentation. Both converge to the reference (also after a push); with an obstacle added
//! to the LTE replanning only the augmented controller avoids it.
use mimic_control::lqr_lte::{Replanning, Tracker, TrackerParams};
use std::time::Instant;

const N: usize = 601; // 6 s at dt = 0.01
const PUSH_STEP: usize = 100; // t = 1 s: velocity kick
const PUSH: f64 = 0.5;
const OBSTACLE_STEP: usize = 150; // t = 1.5 s: the obstacle appears
const WINDOW: (usize, usize) = (200, 400); // t in [2, 4) s
const SURFACE: f64 = 0.8; // obstacle: x > 0.8 is blocked
const MARGIN: f64 = 0.02;
const TAIL: usize = 150; // 1.5 s at rest after the reference ends

fn reference() -> Vec<f64> {
    (0..N)
        .map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 * 0.01 / 6.0).cos()))
        .collect()
}

#[derive(Debug)]
struct Run {
    xs: Vec<f64>,
    peak_in_window: f64,
    final_error: f64,
    error_before_push: f64,
    /// Largest error in the second after the push, and in the last second of the reference.
    push_peak: f64,
    late_peak: f64,
    us_per_step: f64,
}

fn run(augmented: bool, obstacle: bool, replanning: Replanning) -> Run {
    let xr = reference();
    let params = TrackerParams {
        augmented,
        replanning,
        ..TrackerParams::default()
    };
    let mut tr = Tracker::new(&xr, params).unwrap();
    let pt = params_particle();
    let mut s = [0.0, 1.0]; // (3.19) initial state
    let mut xs = vec![s[0]];
    let t0 = Instant::now();
    for k in 0..N + TAIL {
        if obstacle && k == OBSTACLE_STEP {
            tr.add_upper_bound(WINDOW.0, WINDOW.1, SURFACE - MARGIN).unwrap();
        }
        let u = tr.step(s).unwrap();
        s = pt.step(s, u);
        if k + 1 == PUSH_STEP {
            s[1] += PUSH;
        }
        xs.push(s[0]);
    }
    let us = t0.elapsed().as_secs_f64() * 1e6 / (N + TAIL) as f64;
    let err = |k: usize| (xs[k] - xr[k.min(N - 1)]).abs();
    Run {
        peak_in_window: xs[WINDOW.0..WINDOW.1].iter().cloned().fold(f64::MIN, f64::max),
        final_error: err(N + TAIL - 1),
        error_before_push: err(PUSH_STEP - 1),
        push_peak: (PUSH_STEP..PUSH_STEP + 100).map(err).fold(0.0, f64::max),
        late_peak: (N - 100..N).map(err).fold(0.0, f64::max),
        us_per_step: us,
        xs,
    }
}

fn params_particle() -> mimic_control::particle::Particle {
    mimic_control::particle::Particle::default()
}

#[test]
fn both_controllers_converge_only_the_augmented_one_avoids_the_obstacle() {
    let lqr = run(false, false, Replanning::Batch);
    let aug = run(true, false, Replanning::Batch);
    let lqr_obs = run(false, true, Replanning::Batch);
    let aug_obs = run(true, true, Replanning::Batch);
    for (name, r) in [
        ("standard LQR", &lqr),
        ("cost augmentation", &aug),
        ("standard LQR + obstacle", &lqr_obs),
        ("cost augmentation + obstacle", &aug_obs),
    ] {
        println!(
            "{name:30}: error before push {:.2e} m, max error in the second after the push {:.3} m, in the last second {:.2e} m, final {:.2e} m, peak x in [2, 4) s {:.4} m, {:.1} us/step",
            r.error_before_push, r.push_peak, r.late_peak, r.final_error, r.peak_in_window, r.us_per_step
        );
    }
    for r in [&lqr, &aug] {
        assert!(r.final_error < 1e-3, "converges to the reference end: {r:?}");
        assert!(r.late_peak < 0.25 * r.push_peak, "recovers from the push: {} vs {}", r.late_peak, r.push_peak);
    }
    assert!(aug_obs.final_error < 1e-3, "the augmented run still converges");
    assert!(lqr_obs.peak_in_window > SURFACE + 0.1, "standard LQR runs into the obstacle");
    assert!(aug_obs.peak_in_window < SURFACE, "cost augmentation avoids it: {}", aug_obs.peak_in_window);
    // the obstacle changes nothing before it appears
    assert!((aug_obs.xs[OBSTACLE_STEP - 1] - aug.xs[OBSTACLE_STEP - 1]).abs() < 1e-12);
}

#[test]
fn rls_replanning_gives_the_same_control_as_batch() {
    let batch = run(true, false, Replanning::Batch);
    let rls = run(true, false, Replanning::Rls { omega: 1e3 });
    let rls_obs = run(true, true, Replanning::Rls { omega: 1e3 });
    let diff = batch.xs.iter().zip(&rls.xs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!(
        "RLS (omega 1e3) vs batch replanning: max trajectory difference {diff:.2e} m; {:.1} vs {:.1} us/step; ",
        rls.us_per_step, batch.us_per_step
    );
    assert!(diff < 1e-3, "{diff}");
    println!("RLS with the obstacle: peak in window {:.4} m, final error {:.1e} m", rls_obs.peak_in_window, rls_obs.final_error);
    assert!(rls_obs.peak_in_window < SURFACE, "RLS replanning avoids the obstacle too");
}
