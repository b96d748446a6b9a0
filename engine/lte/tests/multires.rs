//! Multiresolution LTE (Sec. 2.7): convergence to full ARAP, reconstruction flavours, smoothing,
//! rotation interpolation.

mod common;

use common::{helix, max_diff};
use mimic_lte::multires::{
    MultiresOptions, Reconstruction, RotationInterp, Smoothing, affine_condition, interpolate_rotation, multires, smooth,
};
use mimic_lte::rotation::arun;
use mimic_lte::similarity::e2;
use mimic_lte::{ArapOptions, LteProblem, OperatorSpec, Umbrella, arap_problem};

fn pins() -> Vec<(usize, Vec<f64>)> {
    vec![(0, vec![1.0, 0.0, 0.0]), (65, vec![0.0, 1.8, 1.2]), (135, vec![-1.5, 0.5, 2.0]), (199, vec![1.0, -1.0, 3.5])]
}

#[test]
fn multires_approaches_full_arap_as_support_grows() {
    let traj = helix(200);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    for (i, c) in pins() {
        pb.pin(i, &c).unwrap();
    }
    let full = arap_problem(&pb, ArapOptions { max_iterations: 5000, tolerance: 1e-11 }).unwrap();
    let e_full = e2(&traj, &full.trajectory, Umbrella::Uniform).unwrap();
    let mut rel = Vec::new();
    let mut gaps = Vec::new();
    for count in [10usize, 20, 40, 80, 200] {
        let opts =
            MultiresOptions { support_points: count, arap: ArapOptions { max_iterations: 5000, tolerance: 1e-11 }, ..Default::default() };
        let r = multires(&traj, &pins(), &opts).unwrap();
        for (i, c) in pins() {
            assert!(max_diff(r.trajectory.point(i), &c) < 1e-12, "pin {i} must hold exactly");
        }
        let e = e2(&traj, &r.trajectory, Umbrella::Uniform).unwrap();
        rel.push((e - e_full) / e_full);
        gaps.push(max_diff(r.trajectory.points(), full.trajectory.points()));
    }
    eprintln!(
        "full ARAP E2 {e_full:.4e} ({} rounds); multires relative E2 excess for 10..200 support points: {rel:.3?}; max gap {gaps:.3?}",
        full.iterations
    );
    assert!(rel.iter().all(|&r| r > -1e-6), "full ARAP is the E2 minimum: {rel:?}");
    assert!(rel[0] > rel[2] && rel[2] > rel[3], "{rel:?}");
    assert!(gaps[0] > gaps[3], "{gaps:?}");
    assert!(*rel.last().unwrap() < 1e-6 && *gaps.last().unwrap() < 1e-6, "all points as support = full ARAP");
}

#[test]
fn affine_reconstruction_and_condition_term() {
    let traj = helix(600);
    let base = MultiresOptions { support_points: 30, reconstruction: Reconstruction::Affine, ..Default::default() };
    let plain = multires(&traj, &pins_600(), &base).unwrap();
    let cond = multires(&traj, &pins_600(), &MultiresOptions { condition_weights: Some((1.0, 1e-3)), ..base }).unwrap();
    let lap = multires(&traj, &pins_600(), &MultiresOptions { reconstruction: Reconstruction::Laplacian(RotationInterp::Slerp), ..base })
        .unwrap();
    let max_kappa = |s: &[usize]| s.windows(2).map(|w| affine_condition(traj.points(), w[0], w[1]).unwrap()).fold(0.0, f64::max);
    let (k0, k1) = (max_kappa(&plain.support), max_kappa(&cond.support));
    let (ea, el) = (e2(&traj, &cond.trajectory, Umbrella::Uniform).unwrap(), e2(&traj, &lap.trajectory, Umbrella::Uniform).unwrap());
    eprintln!("affine: max kappa(V_k) {k0:.3e} -> {k1:.3e} with the condition term; E2 affine {ea:.4e}, Laplacian {el:.4e}");
    assert!(k1 <= k0);
    for (i, c) in pins_600() {
        assert!(max_diff(cond.trajectory.point(i), &c) < 1e-9);
    }
    assert!(ea < 10.0 * el, "affine reconstruction stays comparable to the Laplacian one");
    assert!(multires(&common::smooth_curve(50, 2, 1), &[], &base).is_err(), "affine needs 3D");
}

fn pins_600() -> Vec<(usize, Vec<f64>)> {
    vec![(0, vec![1.0, 0.0, 0.0]), (200, vec![0.0, 1.8, 1.2]), (400, vec![-1.5, 0.5, 2.0]), (599, vec![1.0, -1.0, 3.5])]
}

#[test]
fn smoothing_filters_noise_and_keeps_lines() {
    let n = 256;
    let line: Vec<f64> = (0..n).flat_map(|i| [i as f64 * 0.1, 2.0 - i as f64 * 0.05]).collect();
    for how in [Smoothing::MovingAverage { half_window: 3 }, Smoothing::Fourier { keep: 0.1 }] {
        let s = smooth(&line, 2, how).unwrap();
        let err = max_diff(&s, &line);
        assert!(err < 2e-2, "{how:?}: a line stays (nearly) a line: {err}");
        let noisy: Vec<f64> = line.iter().enumerate().map(|(k, v)| v + 0.05 * if (k / 2) % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let s = smooth(&noisy, 2, how).unwrap();
        let rough = |x: &[f64]| x.chunks(2).collect::<Vec<_>>().windows(3).map(|w| (w[0][0] - 2.0 * w[1][0] + w[2][0]).abs()).sum::<f64>();
        assert!(rough(&s) < 0.2 * rough(&noisy), "{how:?} removes alternating noise");
    }
}

#[test]
fn rotation_interpolation_endpoints_and_midpoint() {
    let r = |axis: [f64; 3], ang: f64| {
        let (s, c) = ang.sin_cos();
        let u = axis;
        let t = 1.0 - c;
        vec![
            c + u[0] * u[0] * t,
            u[0] * u[1] * t - u[2] * s,
            u[0] * u[2] * t + u[1] * s,
            u[1] * u[0] * t + u[2] * s,
            c + u[1] * u[1] * t,
            u[1] * u[2] * t - u[0] * s,
            u[2] * u[0] * t - u[1] * s,
            u[2] * u[1] * t + u[0] * s,
            c + u[2] * u[2] * t,
        ]
    };
    let a = r([0.0, 0.0, 1.0], 0.2);
    let b = r([0.0, 0.0, 1.0], 1.4);
    let mut out = vec![0.0; 9];
    for how in [RotationInterp::Slerp, RotationInterp::Nlerp] {
        interpolate_rotation(&a, &b, 0.0, 3, how, &mut out).unwrap();
        assert!(max_diff(&out, &a) < 1e-12);
        interpolate_rotation(&a, &b, 1.0, 3, how, &mut out).unwrap();
        assert!(max_diff(&out, &b) < 1e-12);
        interpolate_rotation(&a, &b, 0.5, 3, how, &mut out).unwrap();
        assert!(max_diff(&out, &r([0.0, 0.0, 1.0], 0.8)) < 1e-12, "{how:?}: same-axis midpoint");
    }
    // SLERP is uniform in angle, NLERP is not.
    interpolate_rotation(&a, &b, 0.25, 3, RotationInterp::Slerp, &mut out).unwrap();
    assert!(max_diff(&out, &r([0.0, 0.0, 1.0], 0.5)) < 1e-12);
    // 2D: angle interpolation across the +-pi seam.
    let a2 = [(3.0f64).cos(), -(3.0f64).sin(), (3.0f64).sin(), (3.0f64).cos()];
    let b2 = [(-3.0f64).cos(), -(-3.0f64).sin(), (-3.0f64).sin(), (-3.0f64).cos()];
    let mut o2 = [0.0; 4];
    interpolate_rotation(&a2, &b2, 0.5, 2, RotationInterp::Slerp, &mut o2).unwrap();
    assert!((o2[0] + 1.0).abs() < 1e-12, "midpoint of 3 and -3 rad is pi: {o2:?}");
    // m = 4: the polar projection of a blend is a rotation and exact at the ends.
    let q: Vec<f64> = (0..40).map(|k| ((k * 37 % 11) as f64 - 5.0) * 0.1).collect();
    let q2: Vec<f64> = (0..40).map(|k| ((k * 13 % 7) as f64 - 3.0) * 0.2).collect();
    let a4 = arun(&q, &q2, 4).unwrap().rotation;
    let mut o4 = vec![0.0; 16];
    interpolate_rotation(&a4, &a4, 0.3, 4, RotationInterp::Slerp, &mut o4).unwrap();
    assert!(max_diff(&o4, &a4) < 1e-12);
}
