//! Fig. 3.5 / Table 3.3: the particle with friction (3.19), standard LQR vs LQR/LTE cost
//! augmentation. Both converge to the reference (also after a push); with an obstacle added
//! to the LTE replanning only the augmented controller avoids it.
use mimic_control::lqr_lte::Replanning;
use mimic_control_studies::particle::{Config, Obstacle, Summary, run, variant};

fn go(augmented: bool, obstacle: bool, replanning: Replanning) -> (Summary, Vec<f64>) {
    let cfg = variant(&Config::default(), augmented, obstacle, replanning);
    let tr = run(&cfg, 0).unwrap();
    (tr.summary(&cfg), tr.x)
}

#[test]
fn both_controllers_converge_only_the_augmented_one_avoids_the_obstacle() {
    let surface = Obstacle::default().surface;
    let (lqr, _) = go(false, false, Replanning::Batch);
    let (aug, xa) = go(true, false, Replanning::Batch);
    let (lqr_obs, _) = go(false, true, Replanning::Batch);
    let (aug_obs, xo) = go(true, true, Replanning::Batch);
    for (name, r) in [
        ("standard LQR", &lqr),
        ("cost augmentation", &aug),
        ("standard LQR + obstacle", &lqr_obs),
        ("cost augmentation + obstacle", &aug_obs),
    ] {
        println!(
            "{name:30}: error before push {:.2e} m, max error in the second after the push {:.3} m, in the last second {:.2e} m, final {:.2e} m, peak x in [2, 4) s {:.4} m, {:.1} us/step",
            r.error_before_push, r.push_peak, r.late_peak, r.final_error, r.peak_in_window, r.mean_compute_us
        );
    }
    for r in [&lqr, &aug] {
        assert!(r.final_error < 1e-3, "converges to the reference end: {r:?}");
        assert!(r.late_peak < 0.25 * r.push_peak, "recovers from the push: {r:?}");
    }
    assert!(aug_obs.final_error < 1e-3, "the augmented run still converges");
    assert!(lqr_obs.peak_in_window > surface + 0.1, "standard LQR runs into the obstacle");
    assert!(aug_obs.peak_in_window < surface, "cost augmentation avoids it: {}", aug_obs.peak_in_window);
    // the obstacle changes nothing before it appears
    let k = Obstacle::default().appear_step - 1;
    assert!((xo[k] - xa[k]).abs() < 1e-12);
}

#[test]
fn rls_replanning_gives_the_same_control_as_batch() {
    let surface = Obstacle::default().surface;
    let (batch, xb) = go(true, false, Replanning::Batch);
    let (rls, xr) = go(true, false, Replanning::Rls { omega: 1e3 });
    let (rls_obs, _) = go(true, true, Replanning::Rls { omega: 1e3 });
    let diff = xb.iter().zip(&xr).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!(
        "RLS (omega 1e3) vs batch replanning: max trajectory difference {diff:.2e} m; {:.1} vs {:.1} us/step",
        rls.mean_compute_us, batch.mean_compute_us
    );
    assert!(diff < 1e-3, "{diff}");
    println!("RLS with the obstacle: peak in window {:.4} m, final error {:.1e} m", rls_obs.peak_in_window, rls_obs.final_error);
    assert!(rls_obs.peak_in_window < surface, "RLS replanning avoids the obstacle too");
}
