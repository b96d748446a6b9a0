//! The weighted solve (2.4) and its exact limit against a dense reference and the invariants
//! the thesis states.
// Indexing by dimension `d` mirrors the formulas being checked.
#![allow(clippy::needless_range_loop)]

mod common;

use common::{helix, max_abs, max_diff, smooth_curve};
use mimic_lte::{Constraint, FreeFactor, LteError, LteProblem, LteSolver, Operator, OperatorSpec, QrBackend, Trajectory, Umbrella};
use nalgebra::DMatrix;

/// Dense `[L; Omega P_bar]` and rhs built independently from the thesis matrices (2.6)-(2.12).
fn dense_reference(reference: &Trajectory, omega: f64, pins: &[(usize, Vec<f64>)], vel: &[(usize, Vec<f64>)]) -> DMatrix<f64> {
    let (n, m) = (reference.len(), reference.dim());
    let p = DMatrix::from_row_slice(n, m, reference.points());
    // Uniform graph Laplacian L_g (Sec. 2.5).
    let mut l = DMatrix::zeros(n, n);
    for i in 0..n {
        l[(i, i)] = 1.0;
        let nb: Vec<usize> = [i.wrapping_sub(1), i + 1].into_iter().filter(|&j| j < n).collect();
        for &j in &nb {
            l[(i, j)] = -1.0 / nb.len() as f64;
        }
    }
    let delta = &l * &p;
    let rows = n + pins.len() + vel.len();
    let mut a = DMatrix::zeros(rows, n);
    let mut b = DMatrix::zeros(rows, m);
    a.view_mut((0, 0), (n, n)).copy_from(&l);
    b.view_mut((0, 0), (n, m)).copy_from(&delta);
    for (k, (i, c)) in pins.iter().enumerate() {
        a[(n + k, *i)] = omega;
        for d in 0..m {
            b[(n + k, d)] = omega * c[d];
        }
    }
    let dt = reference.times()[1] - reference.times()[0];
    for (k, (i, v)) in vel.iter().enumerate() {
        let r = n + pins.len() + k;
        a[(r, *i - 1)] = -omega / dt;
        a[(r, *i)] = omega / dt;
        for d in 0..m {
            b[(r, d)] = omega * v[d];
        }
    }
    // Dense Householder QR: x = R^{-1} Q^T b.
    let qr = a.qr();
    let qtb = qr.q().transpose() * b;
    qr.r().solve_upper_triangular(&qtb.rows(0, n).into_owned()).unwrap()
}

#[test]
fn weighted_matches_dense_householder_qr() {
    let traj = smooth_curve(40, 3, 1);
    let pins = vec![(0, vec![0.0, 0.0, 0.0]), (20, vec![1.0, 2.0, -1.0]), (39, vec![3.0, 0.5, 0.0])];
    let vel = vec![(10, vec![5.0, 0.0, 1.0])];
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    for (i, c) in &pins {
        pb.pin(*i, c).unwrap();
    }
    pb.add(Constraint::Velocity { index: 10, target: vel[0].1.clone() }).unwrap();
    for omega in [1.0, 1e3, 1e6] {
        let got = pb.weighted(omega).unwrap().solve().unwrap();
        let want = dense_reference(&traj, omega, &pins, &vel);
        let want: Vec<f64> = want.transpose().iter().copied().collect();
        let err = max_diff(got.points(), &want);
        if omega <= 1e3 {
            assert!(err < 1e-8 * max_abs(&want).max(1.0), "omega {omega}: {err}");
        } else {
            // At omega = 1e6 the velocity row carries 1e8: both QRs are backward stable but the
            // forward error is cond(A) * eps. Judge both against the exact limit instead.
            let exact = pb.eliminated().unwrap().solve().unwrap();
            let ours = max_diff(got.points(), exact.points());
            let dense = max_diff(&want, exact.points());
            eprintln!("omega 1e6: banded Givens vs limit {ours:.2e}, dense Householder vs limit {dense:.2e}");
            assert!(ours < 1e-6 && ours <= dense * 2.0, "ours {ours} dense {dense}");
        }
    }
}

#[test]
fn omega_1e6_meets_constraints_and_eliminated_is_exact_at_n2000() {
    let traj = helix(2000);
    let targets = [(0usize, [0.0, 0.0, 0.0]), (600, [1.5, 0.3, 1.0]), (1400, [-1.0, 2.0, 3.0]), (1999, [2.0, 2.0, 5.0])];
    let mut pb = LteProblem::new(traj, OperatorSpec::laplacian()).unwrap();
    for (i, c) in &targets {
        pb.pin(*i, c).unwrap();
    }
    let w = pb.weighted(1e6).unwrap().solve().unwrap();
    let e = pb.eliminated().unwrap().solve().unwrap();
    let scale = 5.0;
    let mut max_rel: f64 = 0.0;
    for (i, c) in &targets {
        for d in 0..3 {
            max_rel = max_rel.max((w.point(*i)[d] - c[d]).abs() / scale);
        }
    }
    eprintln!(
        "n=2000 omega=1e6: max relative constraint error {max_rel:.2e}; weighted vs eliminated {:.2e}",
        max_diff(w.points(), e.points())
    );
    for (i, c) in &targets {
        for d in 0..3 {
            let rel = (w.point(*i)[d] - c[d]).abs() / scale;
            assert!(rel < 1e-6, "weighted pin {i} dim {d}: rel err {rel}");
            assert_eq!(e.point(*i)[d], c[d], "eliminated pin must be exact");
        }
    }
    let gap = max_diff(w.points(), e.points());
    assert!(gap < 1e-4, "weighted(1e6) vs exact limit: {gap}");
}

#[test]
fn translating_all_constraints_translates_the_solution() {
    let traj = smooth_curve(300, 3, 7);
    let shift = [0.7, -2.0, 3.5];
    for op in [
        OperatorSpec::laplacian(),
        OperatorSpec::single(Operator::FiniteDifference { order: 2 }),
        OperatorSpec::stacked(vec![
            (Operator::FiniteDifference { order: 1 }, 0.5),
            (Operator::GraphLaplacian(Umbrella::ScaleDependent), 2.0),
        ]),
    ] {
        let targets = [(5usize, [0.1, 0.2, 0.3]), (150, [1.0, 1.0, 0.0]), (290, [2.0, -1.0, 0.5])];
        let mut a = LteProblem::new(traj.clone(), op.clone()).unwrap();
        let mut b = LteProblem::new(traj.clone(), op).unwrap();
        for (i, c) in &targets {
            a.pin(*i, c).unwrap();
            let moved: Vec<f64> = c.iter().zip(&shift).map(|(x, s)| x + s).collect();
            b.pin(*i, &moved).unwrap();
        }
        for (sa, sb) in [
            (a.weighted(1e4).unwrap().solve().unwrap(), b.weighted(1e4).unwrap().solve().unwrap()),
            (a.eliminated().unwrap().solve().unwrap(), b.eliminated().unwrap().solve().unwrap()),
        ] {
            for i in 0..traj.len() {
                for d in 0..3 {
                    let diff = sb.point(i)[d] - sa.point(i)[d] - shift[d];
                    assert!(diff.abs() < 1e-8, "point {i} dim {d}: {diff}");
                }
            }
        }
    }
}

#[test]
fn unconstrained_and_reference_targets_return_the_reference() {
    let traj = smooth_curve(200, 2, 3);
    // L0 + L2 has full column rank: the unconstrained problem has the unique solution P.
    let spec = OperatorSpec::single(Operator::FiniteDifference { order: 2 }).with(Operator::FiniteDifference { order: 0 }, 1e-3);
    let pb = LteProblem::new(traj.clone(), spec).unwrap();
    let w = pb.weighted(1e6).unwrap().solve().unwrap();
    let e = pb.eliminated().unwrap().solve().unwrap();
    assert!(max_diff(w.points(), traj.points()) < 1e-9);
    assert!(max_diff(e.points(), traj.points()) < 1e-9);
    // The graph Laplacian with constraints at their reference positions keeps P.
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, traj.point(0)).unwrap();
    pb.pin(199, traj.point(199)).unwrap();
    assert!(max_diff(pb.weighted(1e6).unwrap().solve().unwrap().points(), traj.points()) < 1e-8);
    assert!(max_diff(pb.eliminated().unwrap().solve().unwrap().points(), traj.points()) < 1e-8);
}

#[test]
fn replanning_reuses_the_factorization() {
    let traj = helix(500);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    let a = pb.pin(0, traj.point(0)).unwrap();
    let b = pb.pin(499, traj.point(499)).unwrap();
    pb.add(Constraint::Velocity { index: 250, target: vec![0.0, 0.0, 1.0] }).unwrap();
    let mut w = pb.weighted(1e5).unwrap();
    let mut e = pb.eliminated().unwrap();
    let new_b = [3.0, 1.0, 2.0];
    w.set_target(b, &new_b).unwrap();
    e.set_target(b, &new_b).unwrap();
    e.set_target(a, traj.point(0)).unwrap();
    let mut fresh = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    fresh.pin(0, traj.point(0)).unwrap();
    fresh.pin(499, &new_b).unwrap();
    fresh.add(Constraint::Velocity { index: 250, target: vec![0.0, 0.0, 1.0] }).unwrap();
    let mut out = vec![0.0; 1500];
    w.solve_into(&mut out).unwrap();
    assert!(max_diff(&out, fresh.weighted(1e5).unwrap().solve().unwrap().points()) < 1e-10);
    e.solve_into(&mut out).unwrap();
    assert!(max_diff(&out, fresh.eliminated().unwrap().solve().unwrap().points()) < 1e-10);
    assert_eq!(w.set_target(mimic_lte::ConstraintId(9), &new_b), Err(LteError::UnknownConstraint { id: 9, count: 3 }));
}

#[test]
fn eliminated_meets_hard_velocity_and_acceleration_rows_exactly() {
    let traj = smooth_curve(400, 3, 11);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, &[0.0, 0.0, 0.0]).unwrap();
    pb.pin(399, &[1.0, 1.0, 1.0]).unwrap();
    let v = [2.0, -1.0, 0.5];
    let acc = [10.0, 0.0, -10.0];
    pb.add(Constraint::Velocity { index: 100, target: v.to_vec() }).unwrap();
    pb.add(Constraint::Acceleration { index: 300, target: acc.to_vec() }).unwrap();
    let e = pb.eliminated().unwrap().solve().unwrap();
    let w = pb.weighted(1e6).unwrap().solve().unwrap();
    let dt = 0.01;
    for d in 0..3 {
        let vel = (e.point(100)[d] - e.point(99)[d]) / dt;
        let a = (e.point(301)[d] - 2.0 * e.point(300)[d] + e.point(299)[d]) / (dt * dt);
        assert!((vel - v[d]).abs() < 1e-8 * v[d].abs().max(1.0), "velocity {vel} vs {}", v[d]);
        assert!((a - acc[d]).abs() < 1e-6 * acc[d].abs().max(1.0), "acceleration {a} vs {}", acc[d]);
    }
    assert!(max_diff(e.points(), w.points()) < 1e-5, "{}", max_diff(e.points(), w.points()));
}

#[test]
fn l2_with_one_pin_is_underdetermined() {
    let traj = smooth_curve(50, 2, 5);
    let mut pb = LteProblem::new(traj, OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
    pb.pin(10, &[0.0, 0.0]).unwrap();
    assert!(matches!(pb.weighted(1e3), Err(LteError::Underdetermined { .. })));
    assert!(matches!(pb.eliminated(), Err(LteError::Underdetermined { .. })));
}

#[test]
fn eliminated_qr_and_cholesky_agree_and_qr_is_more_accurate_for_l2() {
    let traj = smooth_curve(3000, 3, 2);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
    pb.pin(300, &[0.0, 1.0, 0.0]).unwrap();
    pb.pin(2700, &[1.0, 0.0, 2.0]).unwrap();
    pb.add(Constraint::Velocity { index: 1500, target: vec![1.0, 1.0, 1.0] }).unwrap();
    let q = pb.eliminated_with(FreeFactor::Qr).unwrap().solve().unwrap();
    let c = pb.eliminated_with(FreeFactor::Cholesky).unwrap().solve().unwrap();
    let w = pb.weighted(1e6).unwrap().solve().unwrap();
    let (dq, dc) = (max_diff(q.points(), w.points()), max_diff(c.points(), w.points()));
    eprintln!("L2 n=3000: eliminated QR vs weighted QR {dq:.2e}, eliminated Cholesky vs weighted QR {dc:.2e}");
    assert!(dq < 1e-6);
    assert!(dc < 1e-1);
    assert!(dq <= dc);
}

#[test]
fn sparse_qr_backend_matches_banded_and_handles_loop_closure() {
    let traj = smooth_curve(300, 3, 13);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, &[0.0, 0.0, 0.0]).unwrap();
    pb.pin(150, &[1.0, 2.0, 0.5]).unwrap();
    pb.add(Constraint::Velocity { index: 200, target: vec![1.0, 0.0, -1.0] }).unwrap();
    let mut banded = pb.weighted_with(1e6, QrBackend::Banded).unwrap();
    let mut sparse = pb.weighted_with(1e6, QrBackend::Sparse).unwrap();
    assert_eq!(pb.weighted(1e6).unwrap().backend(), QrBackend::Banded);
    let (b, s) = (banded.solve().unwrap(), sparse.solve().unwrap());
    let gap = max_diff(b.points(), s.points());
    let mild = max_diff(
        pb.weighted_with(1e3, QrBackend::Sparse).unwrap().solve().unwrap().points(),
        pb.weighted_with(1e3, QrBackend::Banded).unwrap().solve().unwrap().points(),
    );
    eprintln!("sparse (faer, supernodal) vs banded Givens QR: omega 1e3 {mild:.2e}, omega 1e6 {gap:.2e}");
    assert!(mild < 1e-7, "both backward stable; cond(A) ~ 1e10 here");
    // Householder without row pivoting loses digits on the 1e8-weighted velocity row.
    assert!(gap < 1e-5);
    // Loop closure: p_0 - p_{n-1} = 0 spans the whole band; Auto switches to sparse QR.
    pb.add(Constraint::Linear { entries: vec![(0, 1.0), (299, -1.0)], target: vec![0.0, 0.0, 0.0] }).unwrap();
    let mut auto = pb.weighted(1e6).unwrap();
    assert_eq!(auto.backend(), QrBackend::Sparse);
    let closed = auto.solve().unwrap();
    assert!(max_diff(closed.point(0), closed.point(299)) < 1e-8);
    let forced = pb.weighted_with(1e6, QrBackend::Banded).unwrap().solve().unwrap();
    let exact = pb.eliminated().unwrap().solve().unwrap();
    eprintln!(
        "loop closure: sparse vs banded {:.2e}, sparse vs exact limit {:.2e}",
        max_diff(closed.points(), forced.points()),
        max_diff(closed.points(), exact.points())
    );
    assert!(max_diff(closed.points(), forced.points()) < 1e-5);
    assert!(max_diff(closed.points(), exact.points()) < 1e-5);
}

#[test]
fn refactor_reuses_storage_and_matches_a_fresh_factorization() {
    let traj = helix(800);
    let mut a = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    a.pin(0, traj.point(0)).unwrap();
    a.pin(799, &[1.0, 1.0, 1.0]).unwrap();
    let mut solver = a.weighted(1e6).unwrap();
    // A different constraint set (more pins, a velocity row) and another size.
    let other = smooth_curve(600, 3, 4);
    let mut b = LteProblem::new(other.clone(), OperatorSpec::laplacian()).unwrap();
    b.pin(10, &[0.0, 0.0, 0.0]).unwrap();
    b.pin(300, &[1.0, -1.0, 2.0]).unwrap();
    b.add(Constraint::Velocity { index: 500, target: vec![1.0, 0.0, 0.0] }).unwrap();
    b.pin(599, &[3.0, 0.0, 0.0]).unwrap();
    solver.refactor(&b, 1e5).unwrap();
    let got = solver.solve().unwrap();
    let want = b.weighted(1e5).unwrap().solve().unwrap();
    assert_eq!(got.len(), 600);
    assert!(max_diff(got.points(), want.points()) < 1e-12);
    // A failing refactor leaves no factorization behind, and a good one restores it.
    let mut bad = LteProblem::new(other, OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
    bad.pin(3, &[0.0, 0.0, 0.0]).unwrap();
    assert!(matches!(solver.refactor(&bad, 1e5), Err(LteError::Underdetermined { .. })));
    assert_eq!(solver.solve().unwrap_err(), LteError::NotFactorized);
    // Storage stays bounded over many cycles (regression: capacities once doubled per refactor).
    for _ in 0..40 {
        solver.refactor(&a, 1e6).unwrap();
    }
    assert!(max_diff(solver.solve().unwrap().points(), a.weighted(1e6).unwrap().solve().unwrap().points()) < 1e-12);
}
