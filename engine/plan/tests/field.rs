//! Force-field LTE (2.32)-(2.34): a straight reference through a sphere.

use mimic_lte::{Trajectory, Umbrella, similarity::e2};
use mimic_plan::field::{FieldParams, avoid};
use mimic_plan::obstacle::polyline_clearance;
use mimic_plan::{Obstacle, PlanError};

fn line(n: usize) -> Trajectory {
    let pts: Vec<f64> = (0..n).flat_map(|i| [-1.0 + 2.0 * i as f64 / (n - 1) as f64, 0.0]).collect();
    Trajectory::equitemporal(pts, 2, 0.01).unwrap()
}

fn params(phi: f64) -> FieldParams {
    FieldParams {
        alpha: 0.002,
        beta: 1.0,
        gamma: 2.0,
        phi,
        margin: 0.05,
        influence: 0.1,
        max_step: 0.02,
        iterations: 5000,
        tolerance: 1e-10,
        segment_distance: true,
        ..FieldParams::default()
    }
}

#[test]
fn straight_line_goes_around_a_sphere_locally_with_exact_ends() {
    let n = 201;
    let r = line(n);
    // centre slightly off the line, so the side is decided (exactly on it the gradient picks +x)
    let obs = [Obstacle::sphere(&[0.0, -0.03], 0.25).unwrap()];
    let mut e2s = Vec::new();
    for phi in [0.05, 0.1] {
        let p = params(phi);
        let out = avoid(&r, &obs, &p).unwrap();
        let pts = out.trajectory.points();
        let clear = polyline_clearance(&obs, pts, 2);
        let start = (pts[0] - -1.0f64).abs().max(pts[1].abs());
        let goal = (pts[2 * (n - 1)] - 1.0).abs().max(pts[2 * (n - 1) + 1].abs());
        // points farther than 0.55 from the obstacle centre (0.25 + margin + influence + 0.15)
        let mut far = 0.0f64;
        for i in 0..n {
            let x = r.point(i)[0];
            if x.abs() > 0.55 {
                far = far.max(pts[2 * i + 1].abs()).max((pts[2 * i] - x).abs());
            }
        }
        let e = e2(&r, &out.trajectory, Umbrella::Uniform).unwrap();
        println!(
            "phi = {phi}: iterations {}, clearance {clear:.4} (margin 0.05), max |y| {:.3}, start/goal error {start:.1e}/{goal:.1e}, far motion {far:.2e}, E2 {e:.3e}",
            out.iterations,
            pts.chunks(2).map(|p| p[1].abs()).fold(0.0, f64::max),
        );
        assert!(clear >= 0.05 - 1e-9, "clearance {clear}");
        assert!(start < 1e-5 && goal < 1e-5);
        assert!(far < 2e-2, "far motion {far}");
        e2s.push(e);
    }
    // a stronger attraction pulls the detour tighter around the obstacle: sharper bends, so
    // the shape (E2) departs more from the straight reference
    assert!(e2s[0] < e2s[1], "{e2s:?}");
}

#[test]
fn bad_input_gives_errors() {
    let r = line(21);
    let inside = [Obstacle::sphere(&[-1.0, 0.0], 0.1).unwrap()];
    assert!(matches!(avoid(&r, &inside, &FieldParams::default()), Err(PlanError::EndpointInCollision { which: "start", .. })));
    let obs = [Obstacle::sphere(&[0.0, 0.0, 0.0], 0.1).unwrap()];
    assert!(matches!(avoid(&r, &obs, &FieldParams::default()), Err(PlanError::DimensionMismatch { .. })));
    let p = FieldParams { beta: f64::NAN, ..FieldParams::default() };
    assert!(matches!(avoid(&r, &[], &p), Err(PlanError::InvalidParameter { name: "beta", .. })));
    // no obstacles: reference returned
    let out = avoid(&r, &[], &FieldParams::default()).unwrap();
    let dev = out.trajectory.points().iter().zip(r.points()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(dev < 1e-9, "{dev}");
}

#[test]
fn segment_distances_stop_the_path_slipping_through_a_small_obstacle() {
    // samples 0.1 apart, a sphere of radius 0.03 between two of them
    let r = line(21);
    let obs = [Obstacle::sphere(&[0.05, -0.005], 0.03).unwrap()];
    let base = FieldParams {
        alpha: 0.0005,
        beta: 1.0,
        phi: 0.05,
        margin: 0.0,
        influence: 0.005,
        max_step: 0.005,
        iterations: 3000,
        ..FieldParams::default()
    };
    let point = avoid(&r, &obs, &FieldParams { segment_distance: false, ..base.clone() }).unwrap();
    let seg = avoid(&r, &obs, &FieldParams { segment_distance: true, ..base }).unwrap();
    let cp = polyline_clearance(&obs, point.trajectory.points(), 2);
    let cs = polyline_clearance(&obs, seg.trajectory.points(), 2);
    println!("slip-through: polyline clearance unmodified {cp:.4}, modified (d_hat) {cs:.4}");
    assert!(cp < 0.0, "the unmodified scheme sees no sample near the obstacle");
    assert!(cs >= 0.0, "{cs}");
}

#[test]
fn laplacian_blending_and_bounded_attraction_keep_clearance_in_3d() {
    let n = 101;
    let pts: Vec<f64> = (0..n).flat_map(|i| [-1.0 + 2.0 * i as f64 / (n - 1) as f64, 0.0, 0.0]).collect();
    let r = Trajectory::equitemporal(pts, 3, 0.01).unwrap();
    let obs =
        [Obstacle::sphere(&[0.0, -0.02, 0.01], 0.2).unwrap(), Obstacle::capsule(&[0.5, -0.3, 0.3], &[0.5, 0.05, -0.3], 0.05).unwrap()];
    for (zeta, eps) in [(0.0, None), (0.3, Some(0.02))] {
        let p = FieldParams { zeta, epsilon: eps, ..params(0.05) };
        let out = avoid(&r, &obs, &p).unwrap();
        let pts = out.trajectory.points();
        let clear = polyline_clearance(&obs, pts, 3);
        let ends = pts[..3]
            .iter()
            .zip(r.point(0))
            .chain(pts[3 * (n - 1)..].iter().zip(r.point(n - 1)))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("3D zeta = {zeta}, eps = {eps:?}: clearance {clear:.4}, end error {ends:.1e}, iterations {}", out.iterations);
        assert!(clear >= 0.05 - 1e-9, "{clear}");
        assert!(ends < 1e-5);
    }
}

/// Fig. 2.9 (right), qualitatively: on a sinusoidal reference Elastic Strips flatten the shape,
/// the LTE force field keeps it.
#[test]
fn sinusoid_lte_keeps_the_shape_elastic_strips_flatten_it() {
    use mimic_plan::elastic::{ElasticParams, elastic_strips};
    let n = 201;
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let x = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
            [x, 0.2 * (2.0 * std::f64::consts::PI * x).sin()]
        })
        .collect();
    let r = Trajectory::equitemporal(pts, 2, 0.01).unwrap();
    let obs = [Obstacle::sphere(&[0.25, 0.05], 0.1).unwrap()];
    let lte = avoid(&r, &obs, &params(0.05)).unwrap().trajectory;
    let es = elastic_strips(&r, &obs, &ElasticParams { kc: 0.05, kr: 0.02, d0: 0.15, iterations: 20000 }).unwrap();
    let amp = |t: &Trajectory| t.points().chunks(2).map(|p| p[1].abs()).fold(0.0, f64::max);
    let far_amp = |t: &Trajectory| t.points().chunks(2).filter(|p| p[0] < -0.2).map(|p| p[1].abs()).fold(0.0, f64::max);
    let (e_lte, e_es) = (e2(&r, &lte, Umbrella::Uniform).unwrap(), e2(&r, &es, Umbrella::Uniform).unwrap());
    let (c_lte, c_es) = (polyline_clearance(&obs, lte.points(), 2), polyline_clearance(&obs, es.points(), 2));
    println!(
        "sinusoid (amplitude 0.2): LTE amplitude {:.3} (x < -0.2: {:.3}), E2 {e_lte:.3e}, clearance {c_lte:.3}; Elastic Strips amplitude {:.3} (x < -0.2: {:.3}), E2 {e_es:.3e}, clearance {c_es:.3}",
        amp(&lte),
        far_amp(&lte),
        amp(&es),
        far_amp(&es)
    );
    assert!(far_amp(&lte) > 0.19, "LTE keeps the waves away from the obstacle");
    assert!(far_amp(&es) < 0.1, "Elastic Strips flatten them");
    assert!(e_lte < e_es);
}

/// Fig. 2.9 with its own parameters (LTE: alpha_w 0.05, beta_w 0.05, gamma_w 2, phi_w 0.002,
/// zeta_w 0, omega 1e6, no influence cut-off, `FieldParams::default()`; Elastic Strips: k_c
/// 0.05, k_r 0.02, d_0 3, `ElasticParams::default()`), in a scene scaled to d_0 = 3: x in
/// [0, 40], n = 201, disc of radius 1.5 at x = 22.5. Both go around the disc on both
/// references; on the sinusoid (amplitude 2, period 10) Elastic Strips flatten the waves away
/// from the disc and LTE keeps them, E1 (2.18) measured. Measured (2026-12-14): straight:
/// clearance LTE 3.62, ES 0.77, E1 1.3e-3 vs 30.5; sinusoid: clearance 3.35 / 0.086, amplitude
/// for x < 12: LTE 2.11, ES 0.10, E1 1.0e-3 vs 43.2, E2 1.56 vs 165. Unlike the thesis' figure
/// the straight case differs too: without a cut-off the LTE repulsion acts on the whole path
/// and bends it wide, Elastic Strips only within d_0 of the disc.
#[test]
fn fig2_9_parameters_both_clear_elastic_strips_flatten_the_sinusoid() {
    use mimic_lte::OperatorSpec;
    use mimic_lte::similarity::e1;
    use mimic_plan::elastic::{ElasticParams, elastic_strips};
    for (shape, a) in [("straight", 0.0), ("sinusoid", 2.0)] {
        let n = 201;
        let pts: Vec<f64> = (0..n)
            .flat_map(|i| {
                let x = 40.0 * i as f64 / (n - 1) as f64;
                [x, a * (2.0 * std::f64::consts::PI * x / 10.0).sin()]
            })
            .collect();
        let r = Trajectory::equitemporal(pts, 2, 0.01).unwrap();
        let obs = [Obstacle::sphere(&[22.5, a - 0.3], 1.5).unwrap()];
        let lte = avoid(&r, &obs, &FieldParams { iterations: 5000, ..FieldParams::default() }).unwrap().trajectory;
        let es = elastic_strips(&r, &obs, &ElasticParams { iterations: 20_000, ..ElasticParams::default() }).unwrap();
        let far = |t: &Trajectory| t.points().chunks(2).filter(|p| p[0] < 12.0).map(|p| p[1].abs()).fold(0.0, f64::max);
        let (c_lte, c_es) = (polyline_clearance(&obs, lte.points(), 2), polyline_clearance(&obs, es.points(), 2));
        let spec = OperatorSpec::laplacian();
        let (e1_lte, e1_es) = (e1(&r, &lte, &spec).unwrap(), e1(&r, &es, &spec).unwrap());
        println!(
            "Fig. 2.9 {shape}: clearance LTE {c_lte:.3} ES {c_es:.3}; E1 LTE {e1_lte:.3e} ES {e1_es:.3e}; amplitude x < 12: LTE {:.3} ES {:.3}",
            far(&lte),
            far(&es)
        );
        assert!(c_lte > 0.0 && c_es > 0.0, "{shape}: both go around");
        assert!(e1_lte < 1e-2 * e1_es, "{shape}: E1 {e1_lte} vs {e1_es}");
        if a > 0.0 {
            assert!(far(&lte) > 0.9 * a, "LTE keeps the waves: {}", far(&lte));
            assert!(far(&es) < 0.1 * a, "Elastic Strips flatten them: {}", far(&es));
        }
    }
}
