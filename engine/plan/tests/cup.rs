//! Lift-the-cup comparison (Sec. 2.10.3, Fig. 2.27 / 2.28, Table 2.4): in 3D around a stack of
//! books, Laplacian-RRT* keeps the demonstration's velocity/acceleration far better than the
//! potential-field baseline `V = 1/2 k_r (d_0 - d)^2`.

mod common;

use mimic_plan::collide::ParryScene;
use mimic_plan::potential::{PotentialParams, potential_field};
use mimic_plan::rrt::{AlwaysValid, LaplacianParams, LteMetric, laplacian_rrt_star};

#[test]
fn laplacian_rrt_star_beats_the_potential_field_in_d_sum() {
    let (reference, scene) = common::cup_scene();
    let parry = ParryScene::new(scene.obstacles(), 3).unwrap();
    assert!(parry.first_violation(reference.points(), 0.0).is_some(), "the demo hits the books");
    // Table 2.4: n_r = 1000, w1 = 0.1, w2 = 1, phi_r = 1e-4, kappa_r = 0.6, sigma_r = 10.
    let mut params = LaplacianParams::biased(1000, 0.02, 0);
    params.phi_r = 1e-4;
    params.kappa_r = 0.6;
    params.sigma_r = 10;
    let mut d_lap = Vec::new();
    for seed in 0..5 {
        params.seed = seed;
        let r = laplacian_rrt_star(&reference, &scene, &params, &mut AlwaysValid).expect("Table 2.4 parameters find a path");
        assert!(parry.first_violation(r.path.points(), 0.0).is_none());
        d_lap.push(r.d_sum);
    }
    // The collision-free setting with the lowest d_sum of a 96-point gain grid
    // (k_r 0.2-2, d_0 0.03/0.05, k_a 0.1-0.5, max_step 0.01-0.05; see docs/planning.md).
    let pf = potential_field(&reference, scene.obstacles(), &PotentialParams { kr: 1.0, d0: 0.05, ka: 0.2, max_step: 0.05 }).unwrap();
    let end_error = pf.end_error;
    let pf = pf.path;
    let metric = LteMetric::new(&reference, 0.1, 1.0, 1).unwrap();
    let d_pf = metric.d_sum(pf.points()).unwrap();
    let clear_pf = parry.clearance(pf.points());
    let worst_lap = d_lap.iter().cloned().fold(0.0, f64::max);
    println!(
        "lift-the-cup: d_sum Laplacian-RRT* {:?} (worst {worst_lap:.3e}), potential field {d_pf:.3e} \
         (clearance {clear_pf:.4}, ends {end_error:.3} m from the goal); ratio {:.1}",
        d_lap.iter().map(|d| format!("{d:.3e}")).collect::<Vec<_>>(),
        d_pf / worst_lap
    );
    assert!(clear_pf > 0.0, "the baseline also clears the books");
    assert!(d_pf / worst_lap > 3.0, "ratio {}", d_pf / worst_lap);
    // The online field gets held up behind the books (a local minimum) and ends short of the
    // goal, while every Laplacian-RRT* path ends exactly on it (pinned).
    assert!(end_error > 0.05, "{end_error}");
}
