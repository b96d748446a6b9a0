//! The closed form against the banded QR solvers (an independent algorithm: Givens rotations
//! of the stacked rows, never the normal equations) on every supported operator, pin layout
//! and dimension; and the cases it must leave to them.

use super::{Limit, solve_into};
use crate::{LteError, LteProblem, LteSolver, Operator, OperatorSpec, Trajectory, Umbrella};

/// A wiggly reference in `m` dimensions (not a polynomial, so the operator rows matter).
fn reference(n: usize, m: usize) -> Trajectory {
    let pts = (0..n)
        .flat_map(|i| {
            let t = i as f64 / (n - 1) as f64;
            (0..m).map(move |d| (3.0 * t + d as f64).sin() + 0.3 * (17.0 * t * (d + 1) as f64).cos())
        })
        .collect();
    Trajectory::equitemporal(pts, m, 0.01).unwrap()
}

fn problem(n: usize, m: usize, spec: OperatorSpec, pins: &[usize]) -> LteProblem {
    let mut pb = LteProblem::new(reference(n, m), spec).unwrap();
    for (q, &p) in pins.iter().enumerate() {
        let target: Vec<f64> = (0..m).map(|d| 0.5 + 0.25 * q as f64 - 0.1 * d as f64).collect();
        pb.pin(p, &target).unwrap();
    }
    pb
}

fn max_rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(1.0f64, |s, v| s.max(v.abs()));
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

fn specs() -> Vec<(&'static str, OperatorSpec)> {
    vec![
        ("laplacian", OperatorSpec::laplacian()),
        ("L1", OperatorSpec::single(Operator::FiniteDifference { order: 1 })),
        ("L2", OperatorSpec::single(Operator::FiniteDifference { order: 2 })),
        ("L3", OperatorSpec::single(Operator::FiniteDifference { order: 3 })),
        ("laplacian + 0.5 L2", OperatorSpec::laplacian().with(Operator::FiniteDifference { order: 2 }, 0.5)),
    ]
}

fn layouts(n: usize) -> Vec<Vec<usize>> {
    vec![
        vec![0, n / 3, 2 * n / 3, n - 1],
        vec![0, n - 1],
        vec![1, 2, n / 2, n / 2 + 1, n - 3, n - 2],
        vec![3, n / 4, n / 4 + 2, n - 4],
        vec![0, 1, 2, 3, 4, n - 5, n - 3, n - 1],
    ]
}

#[test]
fn agrees_with_the_banded_qr_solvers_for_every_operator_layout_and_dimension() {
    for n in [24usize, 257, 5000] {
        for (name, spec) in specs() {
            // The QR reference is as accurate as cond(L) ~ n^k allows: 1e-9 for the
            // thesis' operators (k <= 2) at these sizes; L3 (cond ~ n^3) is checked to that.
            let tol = if name == "L3" { 1e-9f64.max(1e-14 * (n as f64).powi(3)) } else { 1e-9 };
            if name == "L3" && n > 300 {
                // cond(L3) ~ n^3: at n = 5000 the small system's pivots (scaled by S^-5) fall
                // below the singularity guard and the general solver takes over (also tested).
                continue;
            }
            for pins in layouts(n) {
                for m in [1usize, 2, 3, 5] {
                    let pb = problem(n, m, spec.clone(), &pins);
                    let mut fast = vec![0.0; n * m];
                    let accepted = solve_into(&pb, Limit::Exact, &mut fast).unwrap();
                    let Ok(exact) = pb.eliminated().and_then(|mut s| s.solve()) else {
                        // Too few pins for the operator's null space (L3 with two pins): the
                        // closed form must leave it to the general solver, which reports it.
                        assert!(!accepted, "{name} {pins:?}: closed form accepted an underdetermined problem");
                        continue;
                    };
                    assert!(accepted, "{name} {pins:?} m={m}: closed form refused");
                    let e = max_rel(&fast, exact.points());
                    assert!(e < tol, "{name} n={n} m={m} pins {pins:?}: exact limit {e:e} from the eliminated QR");
                    for p in &pins {
                        assert_eq!(&fast[p * m..(p + 1) * m], exact.point(*p), "pinned point {p} not exact");
                    }
                    for omega in [1e2, 1e6] {
                        assert!(solve_into(&pb, Limit::Weighted(omega), &mut fast).unwrap());
                        let qr = pb.weighted(omega).unwrap().solve().unwrap();
                        let e = max_rel(&fast, qr.points());
                        assert!(e < tol, "{name} n={n} m={m} pins {pins:?} omega={omega}: {e:e} from the weighted QR");
                    }
                }
            }
        }
    }
}

#[test]
fn the_weighted_form_moves_towards_the_exact_limit_as_omega_grows() {
    // A soft pin leaves a residual that shrinks like 1/Omega^2: the weight really enters.
    let n = 400;
    let pb = problem(n, 2, OperatorSpec::laplacian(), &[0, 150, n - 1]);
    let exact = pb.solve_exact().unwrap();
    let mut prev = f64::INFINITY;
    for omega in [0.01, 0.1, 1.0] {
        let soft = pb.solve_weighted(omega).unwrap();
        let gap = max_rel(soft.points(), exact.points());
        assert!(gap > 0.0 && gap < prev, "omega {omega}: gap {gap:e} does not shrink (previous {prev:e})");
        prev = gap;
    }
}

#[test]
fn leaves_unsupported_problems_to_the_general_solvers() {
    let n = 200;
    let refuse = |pb: &LteProblem, why: &str| {
        let mut out = vec![0.0; n * pb.reference().dim()];
        assert!(!solve_into(pb, Limit::Exact, &mut out).unwrap(), "{why}: closed form accepted");
        assert!(out.iter().all(|&v| v == 0.0), "{why}: output touched");
    };
    refuse(&problem(n, 2, OperatorSpec::single(Operator::GraphLaplacian(Umbrella::ScaleDependent)), &[0, n - 1]), "scale-dependent");
    refuse(
        &problem(
            n,
            2,
            OperatorSpec::single(Operator::FiniteDifference { order: 1 }).with(Operator::FiniteDifference { order: 2 }, 1.0),
            &[0, n - 1],
        ),
        "mixed orders",
    );
    refuse(&problem(n, 2, OperatorSpec::single(Operator::FiniteDifference { order: 0 }), &[0]), "identity term");
    let mut vel = problem(n, 2, OperatorSpec::laplacian(), &[0, n - 1]);
    vel.add(crate::Constraint::Velocity { index: 5, target: vec![0.0, 1.0] }).unwrap();
    refuse(&vel, "velocity constraint");
    // L2 with one pin: a linear null space; the general solver names the undetermined unknown.
    let under = problem(n, 1, OperatorSpec::single(Operator::FiniteDifference { order: 2 }), &[50]);
    refuse(&under, "underdetermined");
    assert!(matches!(under.solve_weighted(1e6), Err(LteError::Underdetermined { .. })));
}

#[test]
fn keeps_the_fourth_difference_of_the_correction_zero_between_pins() {
    // The thesis' invariant for the graph Laplacian: off the pins the normal equations hold,
    // i.e. the centred fourth difference of D = P - P_ref vanishes (to rounding).
    let n = 3000;
    let pins = [0, 700, 701, 2000, n - 1];
    let pb = problem(n, 3, OperatorSpec::laplacian(), &pins);
    let out = pb.solve_exact().unwrap();
    let d: Vec<f64> = out.points().iter().zip(pb.reference().points()).map(|(a, b)| a - b).collect();
    let scale = d.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    for j in 2..n - 2 {
        if pins.contains(&j) {
            continue;
        }
        for c in 0..3 {
            let v = |i: usize| d[i * 3 + c];
            let f4 = v(j - 2) - 4.0 * v(j - 1) + 6.0 * v(j) - 4.0 * v(j + 1) + v(j + 2);
            assert!(f4.abs() < 1e-10 * scale, "row {j} dim {c}: fourth difference {f4:e}");
        }
    }
}
