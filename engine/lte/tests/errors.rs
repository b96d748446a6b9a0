//! Bad input gives a typed `LteError` whose message names the culprit; nothing panics.

mod common;

use common::smooth_curve;
use mimic_lte::bounds::{SplineKind, SplineLte};
use mimic_lte::{ArapOptions, Constraint, LteError, LteProblem, LteSolver, Operator, OperatorSpec, Trajectory, arap};
use proptest::prelude::*;

#[test]
fn non_finite_points_and_times() {
    let e = Trajectory::equitemporal(vec![0.0, 1.0, f64::NAN, 2.0], 2, 0.1).unwrap_err();
    assert!(matches!(e, LteError::NonFinite { what: "points", row: 1, col: 0, value } if value.is_nan()), "{e}");
    assert!(e.to_string().contains("points") && e.to_string().contains("row 1"), "{e}");
    let e = Trajectory::new(vec![0.0, 1.0], vec![0.0, f64::INFINITY], 1).unwrap_err();
    assert!(matches!(e, LteError::NonFinite { what: "timestamps", row: 1, .. }), "{e}");
    let e = Trajectory::new(vec![0.0, 1.0], vec![0.0, 0.0], 1).unwrap_err();
    assert!(matches!(e, LteError::NonIncreasingTime { index: 1, .. }), "{e}");
    assert!(matches!(Trajectory::new(vec![0.0; 5], vec![0.0, 1.0], 2), Err(LteError::ShapeMismatch { expected: 4, got: 5, .. })));
    assert!(matches!(Trajectory::new(vec![], vec![], 0), Err(LteError::InvalidDimension { m: 0 })));
    assert!(matches!(Trajectory::equitemporal(vec![0.0; 4], 2, -1.0), Err(LteError::InvalidParameter { what: "dt", .. })));
    // A finite dt whose timestamps overflow: (n - 1) dt = inf.
    let e = Trajectory::equitemporal(vec![0.0; 6], 2, f64::MAX).unwrap_err();
    assert!(matches!(e, LteError::InvalidParameter { what: "dt", .. }), "{e}");
    assert!(e.to_string().contains("dt"), "{e}");
    // Points not a whole number of rows.
    assert!(matches!(Trajectory::equitemporal(vec![0.0; 5], 2, 0.1), Err(LteError::ShapeMismatch { expected: 4, got: 5, .. })));
}

#[test]
fn fewer_points_than_operator_order() {
    let t = smooth_curve(3, 2, 0);
    let e = LteProblem::new(t.clone(), OperatorSpec::single(Operator::FiniteDifference { order: 3 })).unwrap_err();
    assert_eq!(e, LteError::TooFewPoints { what: "finite-difference operator", needed: 4, n: 3 });
    assert!(e.to_string().contains("at least 4"), "{e}");
    let one = Trajectory::equitemporal(vec![0.0, 0.0], 2, 0.1).unwrap();
    assert!(matches!(LteProblem::new(one, OperatorSpec::laplacian()), Err(LteError::TooFewPoints { needed: 2, n: 1, .. })));
}

#[test]
fn constraint_errors() {
    let t = smooth_curve(20, 2, 0);
    let mut pb = LteProblem::new(t, OperatorSpec::laplacian()).unwrap();
    let e = pb.pin(20, &[0.0, 0.0]).unwrap_err();
    assert_eq!(e, LteError::IndexOutOfRange { what: "positional constraint point", index: 20, len: 20 });
    assert!(e.to_string().contains("20") && e.to_string().contains("< 20"), "{e}");
    assert!(matches!(pb.pin(3, &[0.0]), Err(LteError::ShapeMismatch { expected: 2, got: 1, .. })));
    assert!(matches!(pb.pin(3, &[0.0, f64::INFINITY]), Err(LteError::NonFinite { what: "constraint target", .. })));
    assert!(matches!(pb.add(Constraint::Velocity { index: 0, target: vec![0.0, 0.0] }), Err(LteError::IndexOutOfRange { index: 0, .. })));
    assert!(matches!(
        pb.add(Constraint::Acceleration { index: 19, target: vec![0.0, 0.0] }),
        Err(LteError::IndexOutOfRange { index: 19, .. })
    ));
    assert!(matches!(pb.add(Constraint::Linear { entries: vec![], target: vec![0.0, 0.0] }), Err(LteError::MalformedConstraint { .. })));
    assert!(matches!(
        pb.add(Constraint::Linear { entries: vec![(3, 1.0), (2, 1.0)], target: vec![0.0, 0.0] }),
        Err(LteError::MalformedConstraint { .. })
    ));
    pb.pin(3, &[1.0, 2.0]).unwrap();
    assert_eq!(pb.pin(3, &[1.0, 2.0]).unwrap_err(), LteError::DuplicateConstraint { kind: "positional", index: 3 });
    let e = pb.pin(3, &[1.0, 2.5]).unwrap_err();
    assert_eq!(e, LteError::ContradictoryConstraints { kind: "positional", index: 3, dim: 1, first: 2.0, second: 2.5 });
    assert!(e.to_string().contains("2 vs 2.5"), "{e}");
    // Hard constraint that repeats a pin relation: dependent in eliminated form.
    pb.pin(10, &[0.0, 0.0]).unwrap();
    pb.add(Constraint::Linear { entries: vec![(3, 1.0), (10, -1.0)], target: vec![1.0, 2.0] }).unwrap();
    assert!(matches!(pb.eliminated(), Err(LteError::DependentConstraints { id: 2 })));
    // The weighted form still solves it (least squares).
    assert!(pb.weighted(1e3).unwrap().solve().is_ok());
}

#[test]
fn weight_errors() {
    let t = smooth_curve(20, 2, 0);
    for w in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = LteProblem::new(
            t.clone(),
            OperatorSpec::single(Operator::FiniteDifference { order: 1 }).with(Operator::FiniteDifference { order: 0 }, w),
        )
        .unwrap_err();
        assert!(matches!(e, LteError::InvalidWeight { what: "operator weight", .. }), "{e}");
        let pb = LteProblem::new(t.clone(), OperatorSpec::laplacian()).unwrap();
        let e = pb.weighted(w).unwrap_err();
        assert!(matches!(e, LteError::InvalidWeight { what: "omega", .. }) && e.to_string().contains("> 0"), "{e}");
    }
}

#[test]
fn solver_buffer_and_handle_errors() {
    let t = smooth_curve(20, 2, 0);
    let mut pb = LteProblem::new(t, OperatorSpec::laplacian()).unwrap();
    let id = pb.pin(0, &[0.0, 0.0]).unwrap();
    let mut s = pb.eliminated().unwrap();
    assert!(matches!(s.solve_into(&mut [0.0; 3]), Err(LteError::ShapeMismatch { expected: 40, got: 3, .. })));
    assert!(matches!(s.set_target(id, &[f64::NAN, 0.0]), Err(LteError::NonFinite { .. })));
    assert!(matches!(s.set_target(mimic_lte::ConstraintId(5), &[0.0, 0.0]), Err(LteError::UnknownConstraint { id: 5, count: 1 })));
    assert!(matches!(arap(&mut s, ArapOptions { max_iterations: 0, tolerance: 0.0 }), Err(LteError::InvalidParameter { .. })));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]
    /// Arbitrary (also non-finite) input through the whole pipeline: errors, never panics.
    #[test]
    fn arbitrary_input_never_panics(n in 0usize..12, m in 0usize..4,
        vals in proptest::collection::vec(prop_oneof![1 => Just(f64::NAN), 1 => Just(f64::INFINITY), 60 => -5.0f64..5.0], 48),
        idx in proptest::collection::vec(0usize..15, 4), order in 0usize..5, w in -1.0f64..2.0, omega in -1.0f64..1e7) {
        let pts: Vec<f64> = vals.iter().copied().cycle().take(n * m).collect();
        let Ok(t) = Trajectory::equitemporal(pts, m, 0.1) else { return Ok(()); };
        let spec = OperatorSpec::single(Operator::FiniteDifference { order }).with(Operator::GraphLaplacian(mimic_lte::Umbrella::ScaleDependent), w);
        let Ok(mut pb) = LteProblem::new(t.clone(), spec) else { return Ok(()); };
        for (k, &i) in idx.iter().enumerate() {
            let target: Vec<f64> = vals[k..k + m].to_vec();
            let _ = match k % 3 { 0 => pb.pin(i, &target), 1 => pb.add(Constraint::Velocity { index: i, target }), _ => pb.add(Constraint::Acceleration { index: i, target }) };
        }
        if let Ok(mut s) = pb.weighted(omega) { let _ = s.solve(); let _ = arap(&mut s, ArapOptions { max_iterations: 3, tolerance: 0.0 }); }
        if let Ok(mut s) = pb.weighted_with(omega, mimic_lte::QrBackend::Sparse) {
            let _ = s.solve();
        }
        if let Ok(mut s) = pb.eliminated() { let _ = s.solve(); }
        let pins: Vec<(usize, Vec<f64>)> = idx.iter().map(|&i| (i, vals[i..i + m].to_vec())).collect();
        let _ = SplineLte::new(&t, SplineKind::MinAcceleration, &pins);
    }
}

#[test]
fn repin_rejects_bad_pins_and_leaves_the_problem_unchanged() {
    let traj = common::helix(50);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    let (a, b) = (traj.point(0).to_vec(), [0.5, 0.5, 0.5]);
    pb.repin(&[(0, &a[..]), (49, &b[..])]).unwrap();
    let before = pb.weighted(1e6).unwrap().solve().unwrap();
    let nan = [0.0, f64::NAN, 0.0];
    type Pins<'a> = &'a [(usize, &'a [f64])];
    let cases: [(Pins, &str); 5] = [
        (&[(0, &a[..]), (49, &nan[..])], "non-finite value NaN at row 1, column 1"),
        (&[(0, &a[..2])], "constraint target"),
        (&[(50, &b[..])], "out of range"),
        (&[(7, &b[..]), (7, &b[..])], "duplicate positional"),
        (&[(7, &b[..]), (7, &a[..])], "contradictory positional"),
    ];
    for (pins, words) in cases {
        let err = pb.repin(pins).unwrap_err().to_string();
        assert!(err.contains(words), "{pins:?}: {err}");
        let after = pb.weighted(1e6).unwrap().solve().unwrap();
        assert_eq!(after.points(), before.points(), "{pins:?} changed the problem");
    }
    // A valid repin replaces the whole set (handles 0.., in order).
    pb.repin(&[(0, &a[..]), (20, &b[..]), (49, &b[..])]).unwrap();
    let s = pb.eliminated().unwrap().solve().unwrap();
    assert_eq!(s.point(20), &b[..]);
    assert_eq!(s.point(49), &b[..]);
}
