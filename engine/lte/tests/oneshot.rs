//! The one-shot batch solve `LteProblem::solve_weighted` (streamed rows, fused right-hand
//! side) against the factorizing solvers: the banded Givens `WeightedSolver` (same numerics:
//! agreement to rounding), faer's sparse QR (an independent kernel) and the exact limit.

mod common;

use common::{helix, max_abs, max_diff, smooth_curve};
use mimic_lte::{Constraint, LteError, LteProblem, LteSolver, Operator, OperatorSpec, QrBackend, Umbrella};

fn specs() -> Vec<(&'static str, OperatorSpec)> {
    vec![
        ("L_g uniform", OperatorSpec::laplacian()),
        ("L_g scale-dependent", OperatorSpec::single(Operator::GraphLaplacian(Umbrella::ScaleDependent))),
        ("L1", OperatorSpec::single(Operator::FiniteDifference { order: 1 })),
        ("L2", OperatorSpec::single(Operator::FiniteDifference { order: 2 })),
        ("L3", OperatorSpec::single(Operator::FiniteDifference { order: 3 })),
        ("L4", OperatorSpec::single(Operator::FiniteDifference { order: 4 })),
        (
            "L0 + L2 stacked",
            OperatorSpec::single(Operator::FiniteDifference { order: 0 }).with(Operator::FiniteDifference { order: 2 }, 3.0),
        ),
        (
            "L1 + L_g stacked",
            OperatorSpec::single(Operator::FiniteDifference { order: 1 }).with(Operator::GraphLaplacian(Umbrella::Uniform), 0.5),
        ),
    ]
}

/// Pins at both ends and two interior points, a velocity row and an acceleration row.
fn problem(n: usize, m: usize, spec: OperatorSpec, seed: u64) -> LteProblem {
    let reference = smooth_curve(n, m, seed);
    let mut pb = LteProblem::new(reference.clone(), spec).unwrap();
    let shift = |i: usize, s: f64| -> Vec<f64> { reference.point(i).iter().enumerate().map(|(d, v)| v + s * (d as f64 + 1.0)).collect() };
    pb.pin(0, &shift(0, 0.0)).unwrap();
    pb.pin(n / 3, &shift(n / 3, 0.4)).unwrap();
    pb.pin(2 * n / 3, &shift(2 * n / 3, -0.3)).unwrap();
    pb.pin(n - 1, &shift(n - 1, 0.2)).unwrap();
    pb.add(Constraint::Velocity { index: n / 2, target: vec![0.5; m] }).unwrap();
    pb.add(Constraint::Acceleration { index: n / 4, target: vec![-1.0; m] }).unwrap();
    pb
}

#[test]
fn oneshot_equals_the_factorizing_solver_for_every_operator_and_dimension() {
    let mut worst = 0.0f64;
    for (name, spec) in specs() {
        for m in [1, 2, 3, 4] {
            for omega in [1e-2, 1.0, 1e3, 1e6] {
                if name == "L4" && omega > 1e3 {
                    // Both solvers' rank test is relative to the largest pivot (here omega):
                    // L4's free pivots at n = 300 fall below 1e-13 of it. Known limitation.
                    continue;
                }
                let pb = problem(300, m, spec.clone(), 7 + m as u64);
                let fresh = match pb.weighted(omega) {
                    Ok(mut s) => s.solve().unwrap(),
                    Err(e) => panic!("{name} m={m} omega={omega}: {e}"),
                };
                let once = pb.solve_weighted(omega).unwrap();
                let scale = max_abs(fresh.points()).max(1.0);
                let gap = max_diff(fresh.points(), once.points()) / scale;
                assert!(gap < 1e-11, "{name} m={m} omega={omega}: one-shot vs solver {gap:.2e}");
                assert_eq!(once.times(), fresh.times());
                worst = worst.max(gap);
            }
        }
    }
    eprintln!("one-shot vs factorizing banded solver: worst relative gap {worst:.2e}");
}

#[test]
fn oneshot_matches_an_independent_sparse_qr_and_the_exact_limit() {
    let mut pb = LteProblem::new(helix(2000), OperatorSpec::laplacian()).unwrap();
    for (i, c) in [(0, [1.0, 0.0, 0.0]), (666, [0.0, 1.8, 1.2]), (1333, [-1.5, 0.5, 2.0]), (1999, [1.0, -1.0, 3.5])] {
        pb.pin(i, &c).unwrap();
    }
    // faer's supernodal Householder QR: a different algorithm, accurate at moderate omega.
    let sparse = pb.weighted_with(1e3, QrBackend::Sparse).unwrap().solve().unwrap();
    let once = pb.solve_weighted(1e3).unwrap();
    let gap = max_diff(sparse.points(), once.points());
    // Exact limit: at omega = 1e6 the weighted solution is within O(1/omega^2) of it.
    let exact = pb.eliminated().unwrap().solve().unwrap();
    let limit = max_diff(exact.points(), pb.solve_weighted(1e6).unwrap().points());
    eprintln!("n = 2000: one-shot vs faer sparse QR (omega 1e3) {gap:.2e}; vs exact limit (omega 1e6) {limit:.2e}");
    assert!(gap < 1e-7, "vs sparse QR {gap:.2e}");
    assert!(limit < 1e-9, "vs exact limit {limit:.2e}");
    // The pin at sample 666 is met to 1e-6 relative at omega = 1e6.
    let p = pb.solve_weighted(1e6).unwrap();
    assert!(max_diff(p.point(666), &[0.0, 1.8, 1.2]) < 1e-6 * 1.8, "pin met");
}

#[test]
fn oneshot_falls_back_for_wide_rows_and_reports_bad_input() {
    // A loop closure row spans the whole trajectory: the streamed kernel hands over.
    let reference = smooth_curve(120, 2, 3);
    let mut pb = LteProblem::new(reference.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, reference.point(0)).unwrap();
    pb.add(Constraint::Linear { entries: vec![(0, 1.0), (119, -1.0)], target: vec![0.0, 0.0] }).unwrap();
    let once = pb.solve_weighted(1e3).unwrap();
    let fresh = pb.weighted(1e3).unwrap().solve().unwrap();
    assert!(max_diff(once.points(), fresh.points()) < 1e-10);
    assert!(max_diff(once.point(0), once.point(119)) < 1e-3);
    // Bad weights and buffers are typed errors; L2 with a single pin is underdetermined.
    assert!(matches!(pb.solve_weighted(0.0), Err(LteError::InvalidWeight { .. })));
    assert!(matches!(pb.solve_weighted(f64::NAN), Err(LteError::InvalidWeight { .. })));
    let mut short = vec![0.0; 5];
    assert!(matches!(pb.solve_weighted_into(1.0, &mut short), Err(LteError::ShapeMismatch { .. })));
    let mut l2 = LteProblem::new(reference.clone(), OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
    l2.pin(5, reference.point(5)).unwrap();
    assert!(matches!(l2.solve_weighted(1e6), Err(LteError::Underdetermined { .. })));
}
