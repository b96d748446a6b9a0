//! PL systems per segment (3.26)-(3.28), blending, continuity and bad input.
mod pl_common;
use mimic_control::pl_field::{PlError, PlField};
use nalgebra::{DMatrix, DVector};
use pl_common::{Rng, dist, mid, norm, random_field};

/// The orthogonal system solved directly from the equation system of (3.27):
/// `A p_m + b = 0`, `A (p_m + a_1) + b = 0`, `A (p_m + a_q) + b = -kappa a_q` (q >= 2),
/// with the basis `a_q` completed by Gram-Schmidt; unknowns `vec(A)` and `b`.
fn solve_orthogonal(f: &PlField, i: usize) -> (DMatrix<f64>, DVector<f64>) {
    let m = f.dim();
    let a1 = DVector::from_column_slice(f.direction(i));
    let mut basis = vec![a1.clone()];
    for e in 0..m {
        let mut v = DVector::zeros(m);
        v[e] = 1.0;
        for b in &basis {
            v -= b * b.dot(&v);
        }
        if v.norm() > 1e-6 && basis.len() < m {
            basis.push(v.normalize());
        }
    }
    let pm = DVector::from_column_slice(&mid(f, i));
    let k = f.kappa()[i];
    let unknowns = m * m + m;
    let mut lhs = DMatrix::zeros(unknowns, unknowns);
    let mut rhs = DVector::zeros(unknowns);
    let mut row = 0;
    let mut equation = |x: &DVector<f64>, xdot: &DVector<f64>| {
        for r in 0..m {
            for c in 0..m {
                lhs[(row, r * m + c)] = x[c];
            }
            lhs[(row, m * m + r)] = 1.0;
            rhs[row] = xdot[r];
            row += 1;
        }
    };
    equation(&pm, &DVector::zeros(m));
    equation(&(&pm + &basis[0]), &DVector::zeros(m));
    for q in &basis[1..] {
        equation(&(&pm + q), &(q * -k));
    }
    let sol = lhs.lu().solve(&rhs).expect("equation system of (3.27) is regular");
    (DMatrix::from_fn(m, m, |r, c| sol[r * m + c]), sol.rows(m * m, m).clone_owned())
}

#[test]
fn orthogonal_system_matches_the_equation_system_of_3_27() {
    let mut rng = Rng(7);
    for m in [2, 3, 4] {
        let f = random_field(&mut rng, m, 6, 0.8, (0.5, 5.0));
        for i in 0..f.segments() {
            let (a, b) = solve_orthogonal(&f, i);
            let s = f.orthogonal_system(i);
            assert!((&s.a - &a).amax() < 1e-10, "A_perp of segment {i}, m = {m}");
            assert!((&s.b - &b).amax() < 1e-10, "b_perp of segment {i}, m = {m}");
            // eigen structure (3.27): 0 along a_1, -kappa across
            let a1 = DVector::from_column_slice(f.direction(i));
            assert!((&s.a * &a1).amax() < 1e-12);
            let eig = s.a.clone().symmetric_eigen().eigenvalues;
            let k = f.kappa()[i];
            assert_eq!(eig.iter().filter(|e| e.abs() < 1e-10).count(), 1);
            assert_eq!(eig.iter().filter(|e| (*e + k).abs() < 1e-10).count(), m - 1);
            // parallel system (3.26): zero eigenvalues, velocity (p_{i+1} - p_i) / dt
            let p = f.parallel_system(i);
            let dt = f.times()[i + 1] - f.times()[i];
            let expect: Vec<f64> = (0..m).map(|d| (f.point(i + 1)[d] - f.point(i)[d]) / dt).collect();
            assert!(p.a.amax() == 0.0);
            assert!(dist(p.b.as_slice(), &expect) < 1e-12);
        }
    }
}

#[test]
fn orthogonal_speed_is_kappa_times_the_line_distance_3_28() {
    let mut rng = Rng(11);
    let f = random_field(&mut rng, 3, 5, 0.7, (0.5, 5.0));
    for i in 0..f.segments() {
        let s = f.orthogonal_system(i);
        for _ in 0..20 {
            let x = DVector::from_fn(3, |_, _| rng.range(-0.5, 0.5));
            let v = s.eval(&x);
            let d = f.line_distance(i, x.as_slice());
            assert!((v.norm() - f.kappa()[i] * d).abs() < 1e-12);
        }
    }
}

#[test]
fn field_on_the_mid_points_is_the_parallel_velocity_and_blends_continuously() {
    let mut rng = Rng(3);
    let f = random_field(&mut rng, 3, 8, 0.9, (0.5, 5.0));
    let mut v = [0.0; 3];
    for i in 0..f.segments() - 1 {
        let e = f.velocity(&mid(&f, i), &mut v).unwrap();
        // all weight on segment i (reported as (i, 1) or, on the plane's other side, (i - 1, 0))
        assert!((e.segment == i && (e.weight - 1.0).abs() < 1e-9) || (e.segment + 1 == i && e.weight < 1e-9), "{e:?}");
        let b = f.parallel_system(i).b;
        assert!(dist(&v, b.as_slice()) < 1e-12, "xdot(p_m,{i}) = b_par,{i}");
    }
    // Continuity: along a line crossing every mid plane off the trajectory, neighbouring
    // evaluations 1e-7 apart differ by O(1e-7) (no jump at the switching planes).
    for i in 1..f.segments() - 1 {
        let a = f.direction(i);
        let p = mid(&f, i);
        let off: Vec<f64> = (0..3).map(|_| rng.range(-0.02, 0.02)).collect();
        let x0: Vec<f64> = (0..3).map(|d| p[d] + off[d] - 1e-7 * a[d]).collect();
        let x1: Vec<f64> = (0..3).map(|d| p[d] + off[d] + 1e-7 * a[d]).collect();
        let (mut v0, mut v1) = ([0.0; 3], [0.0; 3]);
        f.velocity(&x0, &mut v0).unwrap();
        f.velocity(&x1, &mut v1).unwrap();
        assert!(dist(&v0, &v1) < 1e-4 * (1.0 + norm(&v0)), "jump {} at h_{i}", dist(&v0, &v1));
    }
}

#[test]
fn end_point_is_the_equilibrium() {
    let mut rng = Rng(5);
    let f = random_field(&mut rng, 2, 4, 0.5, (1.0, 3.0));
    let mut v = [0.0; 2];
    let e = f.velocity(f.end(), &mut v).unwrap();
    assert!(e.toward_end && e.weight < 1e-9 && norm(&v) < 1e-12, "{e:?}");
}

#[test]
fn bad_input_gives_typed_errors() {
    let p = [0.0, 0.0, 1.0, 0.0, 2.0, 0.5];
    let t = [0.0, 1.0, 2.0];
    let k = [1.0, 1.0];
    assert!(PlField::new(&p, &t, &k, 2).is_ok());
    assert_eq!(PlField::new(&p[..2], &t[..1], &k[..0], 2).unwrap_err(), PlError::TooFewPoints(1));
    assert_eq!(PlField::new(&p, &t, &k, 0).unwrap_err(), PlError::ZeroDimension);
    assert!(matches!(PlField::new(&p[..5], &t, &k, 2), Err(PlError::Length { what: "points", .. })));
    assert!(matches!(PlField::new(&p, &t[..2], &k, 2), Err(PlError::Length { what: "times", .. })));
    assert!(matches!(PlField::new(&p, &t, &k[..1], 2), Err(PlError::Length { what: "kappa", .. })));
    let mut nan = p;
    nan[3] = f64::NAN;
    assert_eq!(PlField::new(&nan, &t, &k, 2).unwrap_err(), PlError::NonFinite { what: "points", index: 3 });
    let zero = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0];
    assert_eq!(PlField::new(&zero, &t, &k, 2).unwrap_err(), PlError::DegenerateSegment { index: 1 });
    assert!(matches!(PlField::new(&p, &[0.0, 1.0, 1.0], &k, 2), Err(PlError::NonIncreasingTime { index: 2, .. })));
    assert!(matches!(PlField::new(&p, &t, &[1.0, 0.0], 2), Err(PlError::Strength { index: 1, .. })));
    assert!(matches!(PlField::new(&p, &t, &[f64::NAN, 1.0], 2), Err(PlError::Strength { index: 0, .. })));
    let hairpin = [0.0, 0.0, 1.0, 0.0, 0.5, 0.1];
    assert!(matches!(PlField::new(&hairpin, &t, &k, 2), Err(PlError::SharpTurn { index: 0, .. })));
    let f = PlField::new(&p, &t, &k, 2).unwrap();
    let mut v = [0.0; 2];
    assert!(matches!(f.velocity(&[0.0; 3], &mut v), Err(PlError::Length { what: "x", .. })));
    assert!(matches!(f.velocity(&[0.0, f64::INFINITY], &mut v), Err(PlError::NonFinite { what: "x", index: 1 })));
    assert!(matches!(f.velocity(&[0.0, 0.0], &mut [0.0; 1]), Err(PlError::Length { what: "out", .. })));
    assert!(matches!(f.integral_curve(&[0.0, 0.0], 0.0, 3), Err(PlError::Parameter { what: "dt", .. })));
    assert!(matches!(f.bounding_volume(-1.0), Err(PlError::Parameter { what: "offset", .. })));
    assert!(matches!(f.tube_radius(f64::NAN), Err(PlError::Parameter { what: "offset", .. })));
    // a failed update leaves the field as it was
    let mut g = f.clone();
    assert!(g.set_trajectory(&zero, &t).is_err());
    assert_eq!(g.points(), f.points());
}

#[test]
fn windowed_search_agrees_with_the_full_scan_along_integral_curves() {
    let mut rng = Rng(17);
    let (mut compared, mut v_full, mut v_near) = (0, [0.0; 3], [0.0; 3]);
    for _ in 0..20 {
        let f = random_field(&mut rng, 3, 30, 0.6, (0.5, 5.0));
        let x0 = pl_common::on_hyperplane(&mut rng, &f, 0, 0.05);
        let curve = f.integral_curve(&x0, 0.01, 1500).unwrap();
        let mut hint = 0;
        for x in curve.chunks(3) {
            let a = f.velocity(x, &mut v_full).unwrap();
            let b = f.velocity_near(x, hint, &mut v_near);
            assert_eq!(a, b);
            assert_eq!(v_full, v_near);
            hint = b.segment;
            compared += 1;
        }
    }
    assert_eq!(compared, 20 * 1501);
}
