//! Weights, the cost `c_cf` and the complexity reductions of thesis Sec. 3.6: values by
//! hand, the gradient against finite differences, the spring ranking against a brute-force
//! re-evaluation of `c_r`.

use approx::assert_relative_eq;
use mimic_mesh::MeshError;
use mimic_mesh::cost::{
    Keep, cost_cf, relative_deviation, restrict_weights, select_largest, select_springs, spring_cost, weighted_residual,
    weights_from_variance,
};
use nalgebra::Vector3;

#[test]
fn weights_are_the_normalised_inverse_variance_with_a_floor() {
    let var = [0.01, 0.04, 0.02, 1.0];
    let mut w = [0.0; 4];
    weights_from_variance(&var, 0.0, &mut w).unwrap();
    let expected = [1.0, 0.25, 0.5, 0.01];
    for i in 0..4 {
        assert_relative_eq!(w[i], expected[i], max_relative = 1e-15);
    }
    weights_from_variance(&var, 0.1, &mut w).unwrap();
    assert_eq!(w[3], 0.1);
    assert_relative_eq!(w[1], 0.25);
    assert!(matches!(weights_from_variance(&[0.1, 0.0], 0.0, &mut [0.0; 2]), Err(MeshError::BadValue { .. })));
    assert!(weights_from_variance(&var, 1.5, &mut w).is_err());
    assert!(matches!(weights_from_variance(&var, 0.0, &mut [0.0; 3]), Err(MeshError::WrongSize { .. })));
}

#[test]
fn cost_by_hand() {
    let d_hat = [0.5, 2.0, 0.1];
    let d_tilde = [0.6, 1.8, 0.1];
    let w = [1.0, 0.5, 0.3];
    let mut rel = [0.0; 3];
    relative_deviation(&d_tilde, &d_hat, &mut rel).unwrap();
    assert_relative_eq!(rel[0], 0.2, max_relative = 1e-12);
    assert_relative_eq!(rel[1], -0.1, max_relative = 1e-12);
    assert_eq!(rel[2], 0.0);
    let c = cost_cf(&d_tilde, &d_hat, &w, None).unwrap();
    assert_relative_eq!(c, 1.0 * 0.04 + 0.5 * 0.01, max_relative = 1e-12);
    // The same absolute deviation costs more on a small element (close contact).
    let c_small = cost_cf(&[0.11], &[0.1], &[1.0], None).unwrap();
    let c_large = cost_cf(&[2.01], &[2.0], &[1.0], None).unwrap();
    assert!(c_small > 100.0 * c_large);
}

#[test]
fn cost_gradient_matches_finite_differences() {
    let m = 20;
    let d_hat: Vec<f64> = (0..m).map(|i| 0.05 + 0.1 * i as f64).collect();
    let mut d_tilde: Vec<f64> = (0..m).map(|i| d_hat[i] * (1.0 + 0.3 * ((i as f64) * 1.7).sin())).collect();
    let mut w: Vec<f64> = (0..m).map(|i| 0.1 + ((i * 7) % 5) as f64 * 0.2).collect();
    // An element of weight 0 with d̂ = 0 takes no part.
    let mut d_hat = d_hat;
    d_hat[3] = 0.0;
    w[3] = 0.0;
    let mut grad = vec![0.0; m];
    let c = cost_cf(&d_tilde, &d_hat, &w, Some(&mut grad)).unwrap();
    assert_relative_eq!(c, cost_cf(&d_tilde, &d_hat, &w, None).unwrap());
    assert_eq!(grad[3], 0.0);
    for i in 0..m {
        let h = 1e-6 * d_hat[i].max(1e-3);
        let x = d_tilde[i];
        d_tilde[i] = x + h;
        let cp = cost_cf(&d_tilde, &d_hat, &w, None).unwrap();
        d_tilde[i] = x - h;
        let cm = cost_cf(&d_tilde, &d_hat, &w, None).unwrap();
        d_tilde[i] = x;
        let fd = (cp - cm) / (2.0 * h);
        assert_relative_eq!(grad[i], fd, max_relative = 1e-7, epsilon = 1e-9);
    }
}

#[test]
fn residual_form_reproduces_cost_and_is_exactly_linear() {
    let d_hat = [0.3, 1.2, 0.7, 0.0];
    let w = [0.9, 0.2, 1.0, 0.0];
    let d_tilde = [0.35, 1.0, 0.72, 0.5];
    let (mut r, mut s) = ([0.0; 4], [0.0; 4]);
    weighted_residual(&d_tilde, &d_hat, &w, &mut r, &mut s).unwrap();
    let rr: f64 = r.iter().map(|x| x * x).sum();
    assert_relative_eq!(rr, cost_cf(&d_tilde, &d_hat, &w, None).unwrap(), max_relative = 1e-12);
    let delta = [0.01, -0.02, 0.005, 0.3];
    let moved: Vec<f64> = d_tilde.iter().zip(&delta).map(|(a, b)| a + b).collect();
    let (mut r2, mut s2) = ([0.0; 4], [0.0; 4]);
    weighted_residual(&moved, &d_hat, &w, &mut r2, &mut s2).unwrap();
    for i in 0..4 {
        assert_relative_eq!(r2[i] - r[i], s[i] * delta[i], epsilon = 1e-14);
    }
    assert!(matches!(cost_cf(&d_tilde, &[0.3, 1.2, 0.7, 0.0], &[1.0; 4], None), Err(MeshError::BadValue { .. })));
}

#[test]
fn keep_counts_and_largest_weights() {
    assert_eq!(Keep::Fraction(0.3).count(10).unwrap(), 3);
    assert_eq!(Keep::Fraction(1.0).count(496).unwrap(), 496);
    assert_eq!(Keep::Fraction(0.1).count(496).unwrap(), 50);
    assert_eq!(Keep::Count(7).count(10).unwrap(), 7);
    assert!(Keep::Count(11).count(10).is_err());
    assert!(Keep::Fraction(-0.1).count(10).is_err());
    let w = [0.1, 0.9, 0.5, 0.9, 0.05, 0.7];
    assert_eq!(select_largest(&w, Keep::Count(3)).unwrap(), vec![1, 3, 5]);
    // A tie at the cut goes to the lower index.
    assert_eq!(select_largest(&w, Keep::Count(1)).unwrap(), vec![1]);
    assert_eq!(select_largest(&w, Keep::Fraction(0.5)).unwrap(), vec![1, 3, 5]);
    assert_eq!(select_largest(&w, Keep::Count(0)).unwrap(), Vec::<usize>::new());
    let mut out = [1.0; 6];
    restrict_weights(&w, &[1, 5], &mut out).unwrap();
    assert_eq!(out, [0.0, 0.9, 0.0, 0.0, 0.0, 0.7]);
    assert!(matches!(restrict_weights(&w, &[6], &mut out), Err(MeshError::OutOfRange { .. })));
}

fn all_pairs(n: u32) -> Vec<(u32, u32)> {
    (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).collect()
}

#[test]
fn spring_volume_by_hand() {
    // Point 0 at the origin, springs along x (length 1), y (2), z (0.5) and the diagonal
    // (1,1,0) (length √2).
    let points = [
        Vector3::zeros(),
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 2.0, 0.0),
        Vector3::new(0.0, 0.0, 0.5),
        Vector3::new(1.0, 1.0, 0.0),
    ];
    let pairs = [(0, 1), (0, 2), (0, 3), (0, 4)];
    let w = [2.0, 3.0, 0.5, 1.0];
    // D_j = W_j / |d̂_j|².
    let (a, b, c, e): (f64, f64, f64, f64) = (2.0 / 1.0, 3.0 / 4.0, 0.5 / 0.25, 1.0 / 2.0);
    let three = spring_cost(&points, &pairs, &w, &[0, 1, 2]).unwrap();
    assert_relative_eq!(three.finite_sum, 1.0 / (a * b * c).sqrt(), max_relative = 1e-12);
    // Points 1..4 hang on one spring (or none): unbounded ellipsoids.
    assert_eq!(three.singular_points, 4);
    assert_eq!(three.c_r, f64::INFINITY);
    // K = diag(a, b, c) + e u uᵀ, u = (1,1,0)/√2: det = c (a b + (a + b) e / 2).
    let four = spring_cost(&points, &pairs, &w, &[0, 1, 2, 3]).unwrap();
    let det = c * (a * b + (a + b) * e / 2.0);
    assert_relative_eq!(four.finite_sum, 1.0 / det.sqrt(), max_relative = 1e-12);
    assert_eq!(four.singular_points, 4);
    // Two coplanar springs do not hold a point.
    let two = spring_cost(&points, &pairs, &w, &[0, 1, 3]).unwrap();
    assert_eq!(two.singular_points, 5);
    assert_eq!(two.finite_sum, 0.0);
}

fn scattered_points(n: usize) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|i| {
            let f = i as f64;
            Vector3::new((1.3 * f).sin(), (2.1 * f + 0.4).cos(), 0.3 * f - 0.8 * (0.7 * f).sin())
        })
        .collect()
}

#[test]
fn greedy_removal_matches_brute_force_recomputation() {
    let n = 7;
    let points = scattered_points(n);
    let pairs = all_pairs(n as u32);
    let m = pairs.len();
    let w: Vec<f64> = (0..m).map(|j| 0.2 + ((j * 5) % 7) as f64 * 0.15).collect();
    let sel = select_springs(&points, &pairs, &w, Keep::Count(9)).unwrap();
    assert_eq!(sel.kept.len(), 9);
    assert_eq!(sel.removal_order.len(), m - 9);
    // Replay: each removal must be the brute-force best by (singular points, Σ v_i).
    let mut active: Vec<usize> = (0..m).collect();
    for &removed in &sel.removal_order {
        let score = |j: usize| {
            let rest: Vec<usize> = active.iter().copied().filter(|&s| s != j).collect();
            let c = spring_cost(&points, &pairs, &w, &rest).unwrap();
            (c.singular_points, c.finite_sum)
        };
        let best = active.iter().copied().min_by(|&a, &b| score(a).partial_cmp(&score(b)).unwrap()).unwrap();
        let (sb, vb) = score(best);
        let (sr, vr) = score(removed);
        assert_eq!(sr, sb, "removed {removed}, brute force {best}");
        assert_relative_eq!(vr, vb, max_relative = 1e-9);
        active.retain(|&s| s != removed);
    }
    assert_eq!(active, sel.kept);
    let c = spring_cost(&points, &pairs, &w, &sel.kept).unwrap();
    assert_eq!(c, sel.cost);
}

#[test]
fn spring_ranking_keeps_what_the_largest_weights_drop() {
    // Octahedron ±x, ±y, ±z: the five springs of point +x (index 0) are weighted low, all
    // others high. Keeping 11 of 15, the largest weights leave +x on one spring (free to
    // move); the spring ranking holds every point in all three directions.
    let points = [
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(-1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(0.0, -1.0, 0.0),
        Vector3::new(0.0, 0.0, 1.0),
        Vector3::new(0.0, 0.0, -1.0),
    ];
    let pairs = all_pairs(6);
    let w: Vec<f64> = pairs.iter().map(|&(a, _)| if a == 0 { 0.1 } else { 1.0 }).collect();
    let largest = select_largest(&w, Keep::Count(11)).unwrap();
    let c_largest = spring_cost(&points, &pairs, &w, &largest).unwrap();
    assert!(c_largest.singular_points >= 1);
    let sel = select_springs(&points, &pairs, &w, Keep::Count(11)).unwrap();
    assert_eq!(sel.cost.singular_points, 0, "{sel:?}");
    assert!(sel.cost.c_r.is_finite());
    let at_x = sel.kept.iter().filter(|&&j| pairs[j].0 == 0).count();
    assert!(at_x >= 3, "{sel:?}");
    // With all springs, no point is free either, and removing springs never lowers c_r.
    let all: Vec<usize> = (0..pairs.len()).collect();
    let full = spring_cost(&points, &pairs, &w, &all).unwrap();
    assert_eq!(full.singular_points, 0);
    assert!(full.c_r < sel.cost.c_r);
}

#[test]
fn spring_ranking_is_invariant_to_scale_and_translation() {
    let points = scattered_points(6);
    let pairs = all_pairs(6);
    let w: Vec<f64> = (0..pairs.len()).map(|j| 0.3 + (j % 4) as f64 * 0.2).collect();
    let a = select_springs(&points, &pairs, &w, Keep::Fraction(0.4)).unwrap();
    let w7: Vec<f64> = w.iter().map(|x| 7.0 * x).collect();
    let shifted: Vec<Vector3<f64>> = points.iter().map(|p| p + Vector3::new(3.0, -1.0, 2.0)).collect();
    let b = select_springs(&shifted, &pairs, &w7, Keep::Fraction(0.4)).unwrap();
    assert_eq!(a.removal_order, b.removal_order);
    assert_eq!(a.kept.len(), 6);
    // Springs of weight 0 go first; they change nothing.
    let mut w0 = w.clone();
    w0[4] = 0.0;
    w0[9] = 0.0;
    let c = select_springs(&points, &pairs, &w0, Keep::Count(13)).unwrap();
    let mut first = c.removal_order.clone();
    first.sort_unstable();
    assert_eq!(first, vec![4, 9]);
}

#[test]
fn spring_inputs_are_checked() {
    let points = scattered_points(3);
    assert!(matches!(spring_cost(&points, &[(0, 3)], &[1.0], &[0]), Err(MeshError::OutOfRange { .. })));
    assert!(matches!(spring_cost(&points, &[(0, 1)], &[1.0, 2.0], &[0]), Err(MeshError::WrongSize { .. })));
    assert!(spring_cost(&points, &[(1, 1)], &[1.0], &[0]).is_err());
    let same = [Vector3::zeros(), Vector3::zeros()];
    assert!(spring_cost(&same, &[(0, 1)], &[1.0], &[0]).is_err());
    assert!(spring_cost(&same, &[(0, 1)], &[0.0], &[0]).is_ok());
    assert!(select_springs(&points, &all_pairs(3), &[1.0; 3], Keep::Count(4)).is_err());
}
