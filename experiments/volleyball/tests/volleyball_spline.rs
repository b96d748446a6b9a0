//! The spline form of the deformation: exact at its constraints, C2 at the free knots, a cubic
//! reproduced exactly, the Bezier hull containing the curve, and the discrete LTE solution of
//! mimic-lte (L2, high weights, the same position and velocity constraints) converging to it
//! (Theorem 1).
#![allow(clippy::needless_range_loop)]

use mimic_lte::{Constraint, LteProblem, LteSolver, Operator, OperatorSpec, Trajectory};
use mimic_volleyball::spline::{DIM, Deformation};

fn eval(d: &Deformation, t: f64) -> ([f64; DIM], [f64; DIM], [f64; DIM]) {
    let (mut p, mut v, mut a) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
    d.eval(t, &mut p, &mut v, &mut a);
    (p, v, a)
}

fn example() -> Deformation {
    let mut d = Deformation::default();
    assert!(d.push(0.0, [0.0, 0.1, -0.2], Some([0.0, 0.5, 0.0])));
    assert!(d.push(0.1, [0.05, 0.0, 0.0], None));
    assert!(d.push(0.2, [0.02, -0.04, 0.1], None));
    assert!(d.push(0.35, [-0.1, 0.2, 0.3], Some([1.0, -0.5, 0.2])));
    assert!(d.push(0.5, [0.0, 0.1, 0.0], None));
    assert!(d.push(0.8, [0.0; 3], Some([0.0; 3])));
    assert!(!d.push(0.8, [0.0; 3], None), "times must increase");
    d.solve();
    d
}

#[test]
fn knots_slopes_and_second_derivative_continuity() {
    let d = example();
    let slopes = [(0.0, [0.0, 0.5, 0.0]), (0.35, [1.0, -0.5, 0.2]), (0.8, [0.0; 3])];
    for (t, s) in slopes {
        let (_, v, _) = eval(&d, t);
        for k in 0..DIM {
            assert!((v[k] - s[k]).abs() < 1e-9, "slope at {t}: {v:?}");
        }
    }
    for k in 0..d.len() {
        let (p, _, _) = eval(&d, d.knot_time(k));
        for j in 0..DIM {
            assert!((p[j] - d.knot_value(k)[j]).abs() < 1e-12);
        }
    }
    // C2 at the free knots 0.1, 0.2, 0.5 (not at the clamped hit knot)
    for t in [0.1, 0.2, 0.5] {
        let (_, _, al) = eval(&d, t - 1e-9);
        let (_, _, ar) = eval(&d, t + 1e-9);
        for j in 0..DIM {
            assert!((al[j] - ar[j]).abs() < 1e-4 * (1.0 + al[j].abs()), "d'' jumps at {t}: {al:?} {ar:?}");
        }
    }
}

#[test]
fn pins_on_a_cubic_reproduce_the_cubic() {
    let c = |t: f64| [1.0 - 2.0 * t + 3.0 * t * t - t * t * t, 0.5 * t * t, t];
    let dc = |t: f64| [-2.0 + 6.0 * t - 3.0 * t * t, t, 1.0];
    let mut d = Deformation::default();
    d.push(0.0, c(0.0), Some(dc(0.0)));
    for t in [0.13, 0.4, 0.55, 0.9] {
        d.push(t, c(t), None);
    }
    d.push(1.2, c(1.2), Some(dc(1.2)));
    d.solve();
    for i in 0..=120 {
        let t = i as f64 * 0.01;
        let (p, _, _) = eval(&d, t);
        for j in 0..DIM {
            assert!((p[j] - c(t)[j]).abs() < 1e-12, "t {t}: {p:?} vs {:?}", c(t));
        }
    }
}

#[test]
fn bezier_hull_contains_each_piece() {
    let d = example();
    for k in 0..d.len() - 1 {
        let b = d.bezier(k);
        let (t0, t1) = (d.knot_time(k), d.knot_time(k + 1));
        for i in 0..=50 {
            let (p, _, _) = eval(&d, t0 + (t1 - t0) * i as f64 / 50.0);
            for j in 0..DIM {
                let (lo, hi) = b.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), q| (l.min(q[j]), h.max(q[j])));
                assert!(p[j] >= lo - 1e-12 && p[j] <= hi + 1e-12);
            }
        }
    }
}

/// Theorem 1 with velocity constraints: discrete LTE with `L2`, `Delta = 0` (the deformation
/// of a zero reference) and the constraints at 0, t_h and T tends to the clamped spline as the
/// grid refines.
#[test]
fn discrete_lte_converges_to_the_spline() {
    let (th, tend) = (0.35, 0.8);
    let (d0, dh, vh) = ([0.01, -0.02, 0.0], [-0.1, 0.2, 0.3], [1.0, -0.5, 0.2]);
    let mut s = Deformation::default();
    s.push(0.0, d0, Some([0.0; 3]));
    s.push(th, dh, Some(vh));
    s.push(tend, [0.0; 3], Some([0.0; 3]));
    s.solve();
    let mut gaps = Vec::new();
    for n in [161usize, 641, 2561] {
        let dt = tend / (n - 1) as f64;
        let h = (th / dt).round() as usize;
        let reference = Trajectory::equitemporal(vec![0.0; n * DIM], DIM, dt).unwrap();
        let mut prob = LteProblem::new(reference, OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
        prob.pin(0, &d0).unwrap();
        prob.add(Constraint::Velocity { index: 1, target: vec![0.0; 3] }).unwrap();
        prob.pin(h, &dh).unwrap();
        // central velocity at the hit as the mean of the backward differences at h and h + 1
        prob.add(Constraint::Linear { entries: vec![(h - 1, -0.5 / dt), (h + 1, 0.5 / dt)], target: vh.to_vec() }).unwrap();
        prob.pin(n - 1, &[0.0; 3]).unwrap();
        prob.add(Constraint::Velocity { index: n - 1, target: vec![0.0; 3] }).unwrap();
        let sol = prob.eliminated().unwrap().solve().unwrap();
        let mut gap = 0.0f64;
        for i in 0..n {
            let (p, _, _) = eval(&s, i as f64 * dt);
            for j in 0..DIM {
                gap = gap.max((sol.point(i)[j] - p[j]).abs());
            }
        }
        gaps.push(gap);
    }
    println!("discrete LTE vs spline, max gap for n = 161, 641, 2561: {gaps:?}");
    assert!(gaps[2] < 2e-3, "{gaps:?}");
    assert!(gaps[1] < 0.6 * gaps[0] && gaps[2] < 0.6 * gaps[1], "converges: {gaps:?}");
}
