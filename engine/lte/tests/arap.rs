//! Arun's method, ARAP and the similarity measures.

mod common;

use common::{helix, max_diff, smooth_curve};
use mimic_lte::rotation::{arun, best_rotation};
use mimic_lte::similarity::{e1, e2, e3, e4};
use mimic_lte::{ArapOptions, LteProblem, LteSolver, OperatorSpec, Trajectory, Umbrella, arap, arap_problem};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cost(a: &[f64], b: &[f64], r: &[f64], m: usize) -> f64 {
    a.chunks(m)
        .zip(b.chunks(m))
        .map(|(x, y)| (0..m).map(|i| (y[i] - (0..m).map(|j| r[i * m + j] * x[j]).sum::<f64>()).powi(2)).sum::<f64>())
        .sum()
}

/// Kabsch by SVD as an independent reference (nalgebra, m = 3).
fn svd_rotation(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut h = nalgebra::Matrix3::<f64>::zeros();
    for (x, y) in a.chunks(3).zip(b.chunks(3)) {
        h += nalgebra::Vector3::from_row_slice(y) * nalgebra::Vector3::from_row_slice(x).transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let d = (u * vt).determinant().signum();
    let r = u * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, d)) * vt;
    (0..9).map(|k| r[(k / 3, k % 3)]).collect()
}

#[test]
fn closed_form_3d_rotation_is_as_good_as_svd() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..2000 {
        let a: Vec<f64> = (0..6).map(|_| rng.random_range(-1.0..1.0)).collect();
        let b: Vec<f64> = (0..6).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut r = vec![0.0; 9];
        best_rotation(&a, &b, 3, &mut r).unwrap();
        let reference = svd_rotation(&a, &b);
        let (c1, c2) = (cost(&a, &b, &r, 3), cost(&a, &b, &reference, 3));
        assert!(c1 <= c2 + 1e-10, "closed form {c1} vs svd {c2}");
        // proper rotation
        let m = nalgebra::Matrix3::from_row_slice(&r);
        assert!((m.determinant() - 1.0).abs() < 1e-10);
        assert!((m * m.transpose() - nalgebra::Matrix3::identity()).norm() < 1e-10);
    }
}

#[test]
fn closed_form_2d_and_general_svd_agree_with_arun() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for m in [2usize, 4, 5] {
        // Known similarity: random rotation from Arun on random data, scale 1.7, shift.
        let pr: Vec<f64> = (0..10 * m).map(|_| rng.random_range(-1.0..1.0)).collect();
        let q: Vec<f64> = (0..10 * m).map(|_| rng.random_range(-1.0..1.0)).collect();
        let rot = arun(&pr, &q, m).unwrap().rotation;
        let t: Vec<f64> = (0..m).map(|d| d as f64 - 1.0).collect();
        let mut pd = vec![0.0; pr.len()];
        for (x, y) in pr.chunks(m).zip(pd.chunks_mut(m)) {
            for i in 0..m {
                y[i] = 1.7 * (0..m).map(|j| rot[i * m + j] * x[j]).sum::<f64>() + t[i];
            }
        }
        let s = arun(&pr, &pd, m).unwrap();
        assert!((s.scale - 1.7).abs() < 1e-10, "m {m}: scale {}", s.scale);
        assert!(max_diff(&s.rotation, &rot) < 1e-10);
        assert!(max_diff(&s.translation, &t) < 1e-10);
        let mut r = vec![0.0; m * m];
        best_rotation(&pr, &pd, m, &mut r).unwrap();
        let centred = arun(&pr, &pd, m).unwrap();
        // best_rotation does not centre; compare costs against the SVD of the uncentred data.
        assert!(cost(&pr, &pd, &r, m) <= cost(&pr, &pd, &centred.rotation, m) + 1e-9);
    }
}

/// A "Hello"-like wiggly word along x; the first and last two points are pinned at their
/// rigidly rotated positions (90 degrees about the first point).
fn word(n: usize) -> Trajectory {
    let mut pts = Vec::new();
    for i in 0..n {
        let s = i as f64 / (n - 1) as f64 * 5.0;
        pts.extend_from_slice(&[s + 0.3 * (7.0 * s).sin(), 0.6 * (5.0 * s).sin() * (1.3 * s).cos()]);
    }
    Trajectory::equitemporal(pts, 2, 0.01).unwrap()
}

#[test]
fn rotated_constraints_shear_linear_lte_but_not_arap() {
    let traj = word(300);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    let rot = |p: &[f64]| {
        let (x, y) = (p[0] - traj.point(0)[0], p[1] - traj.point(0)[1]);
        [traj.point(0)[0] - y, traj.point(0)[1] + x]
    };
    for i in [0usize, 1, 298, 299] {
        pb.pin(i, &rot(traj.point(i))).unwrap();
    }
    let mut solver = pb.eliminated().unwrap();
    let linear = solver.solve().unwrap();
    let result = arap_problem(&pb, ArapOptions { max_iterations: 2000, tolerance: 1e-10 }).unwrap();
    let e2_lin = e2(&traj, &linear, Umbrella::Uniform).unwrap();
    let e2_arap = e2(&traj, &result.trajectory, Umbrella::Uniform).unwrap();
    eprintln!("E2 linear {e2_lin:.3e}, ARAP {e2_arap:.3e} after {} rounds", result.iterations);
    assert!(e2_arap < 1e-3 * e2_lin, "ARAP must not shear: {e2_arap} vs {e2_lin}");
    // Edge lengths: ARAP keeps them, the sheared linear solution does not.
    let stretch = |t: &Trajectory| (1..300).map(|i| (t.distance(i, i - 1) / traj.distance(i, i - 1) - 1.0).abs()).fold(0.0, f64::max);
    let (s_lin, s_arap) = (stretch(&linear), stretch(&result.trajectory));
    eprintln!("max edge stretch linear {s_lin:.3e}, ARAP {s_arap:.3e}");
    assert!(s_arap < 0.1 * s_lin);
    // The linear solution keeps E1 at its minimum; ARAP trades E1 for E2.
    let spec = OperatorSpec::laplacian();
    assert!(e1(&traj, &linear, &spec).unwrap() <= e1(&traj, &result.trajectory, &spec).unwrap());
    // Solver is left reusable with its original Delta.
    assert!(max_diff(solver.solve().unwrap().points(), linear.points()) < 1e-12);
}

#[test]
fn similarity_measures_vanish_on_identity_and_see_rigid_motion_correctly() {
    let traj = helix(100);
    for (i, f) in [e2, e3].into_iter().enumerate() {
        assert!(f(&traj, &traj, Umbrella::Uniform).unwrap() < 1e-20, "E{}", i + 2);
    }
    assert_eq!(e4(&traj, &traj).unwrap(), 0.0);
    assert!(e1(&traj, &traj, &OperatorSpec::laplacian()).unwrap() < 1e-20);
    // Rigid rotation + translation: E2 = E3 = 0, E4 > 0.
    let r = mimic_lte::rotation::arun(&[1.0, 0.0, 0.0, 0.0, 1.0, 0.0], &[0.0, 1.0, 0.0, -1.0, 0.0, 0.0], 3).unwrap().rotation;
    let moved: Vec<f64> = traj
        .points()
        .chunks(3)
        .flat_map(|p| (0..3).map(|i| (0..3).map(|j| r[i * 3 + j] * p[j]).sum::<f64>() + 2.0).collect::<Vec<_>>())
        .collect();
    let moved = Trajectory::new(moved, traj.times().to_vec(), 3).unwrap();
    assert!(e2(&traj, &moved, Umbrella::ScaleDependent).unwrap() < 1e-18);
    assert!(e4(&traj, &moved).unwrap() > 1.0);
    // Uniform scaling by 2: E2 > 0, E3 = 0.
    let scaled = Trajectory::new(traj.points().iter().map(|v| 2.0 * v).collect(), traj.times().to_vec(), 3).unwrap();
    assert!(e2(&traj, &scaled, Umbrella::Uniform).unwrap() > 1e-4);
    assert!(e3(&traj, &scaled, Umbrella::Uniform).unwrap() < 1e-18);
}

#[test]
fn rotation_helpers_reject_bad_shapes() {
    let mut out = [0.0; 9];
    assert!(matches!(best_rotation(&[1.0, 0.0, 0.0], &[1.0, 0.0], 3, &mut out), Err(mimic_lte::LteError::ShapeMismatch { .. })));
    assert!(matches!(best_rotation(&[1.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 3, &mut out[..4]), Err(mimic_lte::LteError::ShapeMismatch { .. })));
    assert!(matches!(arun(&[], &[], 0), Err(mimic_lte::LteError::InvalidDimension { m: 0 })));
    assert!(matches!(arun(&[f64::NAN, 0.0], &[0.0, 0.0], 2), Err(mimic_lte::LteError::NonFinite { .. })));
}

#[test]
fn arap_reduces_e2_on_a_3d_deformation() {
    let traj = smooth_curve(400, 3, 21);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, traj.point(0)).unwrap();
    pb.pin(200, &[3.0, -2.0, 1.0]).unwrap();
    pb.pin(399, &[0.0, 4.0, 0.0]).unwrap();
    let mut s = pb.weighted(1e6).unwrap();
    let lin = s.solve().unwrap();
    let res = arap(&mut s, ArapOptions::default()).unwrap();
    let (a, b) = (e2(&traj, &lin, Umbrella::Uniform).unwrap(), e2(&traj, &res.trajectory, Umbrella::Uniform).unwrap());
    eprintln!("3D E2 linear {a:.3e} ARAP {b:.3e}");
    assert!(b < a);
}
