//! Curvature-tree values and `l_f` against independent computations.

mod common;

use approx::assert_abs_diff_eq;
use common::walk;
use mimic_classify::{BasisMethod, CurvatureTree, PathView, TreeConfig, similarity, similarity_symmetric};
use proptest::prelude::*;

fn build(data: &[f64], d: usize, depth: usize, method: BasisMethod) -> CurvatureTree {
    CurvatureTree::build(PathView::new(data, d).unwrap(), TreeConfig::new(depth, method)).unwrap()
}

/// `l_f` by brute force from the public accessors: for every node of `a`, scan all nodes
/// of `b` at that depth for the nearest `r_m`.
fn l_f_reference(a: &CurvatureTree, b: &CurvatureTree, depth: usize) -> f64 {
    let mut total = 0.0;
    for d in 1..=depth.min(a.levels()) {
        let weight = 0.5f64.powi(d as i32);
        for i in a.level_range(d) {
            let candidates: Vec<usize> = b.level_range(d).collect();
            let diff = match candidates
                .iter()
                .min_by(|&&x, &&y| (b.r_mid()[x] - a.r_mid()[i]).abs().total_cmp(&(b.r_mid()[y] - a.r_mid()[i]).abs()))
            {
                Some(&j) => a.node_features(i).iter().zip(b.node_features(j)).map(|(x, y)| (x - y).abs()).sum(),
                None => a.stride() as f64,
            };
            total += weight * diff;
        }
    }
    total
}

fn paths() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>)> {
    (2usize..5).prop_flat_map(|d| {
        (
            Just(d),
            (3usize..80).prop_flat_map(move |n| prop::collection::vec(-1.0f64..1.0, n * d)),
            (3usize..80).prop_flat_map(move |n| prop::collection::vec(-1.0f64..1.0, n * d)),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn l_f_matches_brute_force_and_values_are_normalized((d, sa, sb) in paths(), neighbor in any::<bool>()) {
        let method = if neighbor { BasisMethod::Neighbor } else { BasisMethod::Parent };
        let (a, b) = (walk(&sa, d), walk(&sb, d));
        let (ta, tb) = (build(&a, d, 6, method), build(&b, d, 6, method));
        for t in [&ta, &tb] {
            prop_assert_eq!(t.stride(), 3 * d - 2);
            for i in 0..t.n_nodes() {
                prop_assert!(t.node_features(i).iter().all(|v| (0.0..=1.0).contains(v)));
                prop_assert_eq!(t.node_features(i)[2 * (d - 1)], 1.0, "lambda'_1 is the largest eigenvalue");
            }
        }
        for depth in 1..=6 {
            let fast = similarity(&ta, &tb, depth).unwrap();
            let slow = l_f_reference(&ta, &tb, depth);
            prop_assert!((fast - slow).abs() < 1e-12, "depth {depth}: {fast} vs {slow}");
            prop_assert_eq!(similarity(&ta, &ta, depth).unwrap(), 0.0);
            let sym = similarity_symmetric(&ta, &tb, depth).unwrap();
            prop_assert!((sym - 0.5 * (fast + l_f_reference(&tb, &ta, depth))).abs() < 1e-12);
        }
    }
}

#[test]
fn right_angle_corner_values_by_hand() {
    // (0,0,0) -> (1,0,0) -> (1,1,0), 11 points per leg, corner at index 10 (the middle)
    let mut data = Vec::new();
    for k in 0..=10 {
        data.extend([k as f64 / 10.0, 0.0, 0.0]);
    }
    for k in 1..=10 {
        data.extend([1.0, k as f64 / 10.0, 0.0]);
    }
    let t = build(&data, 3, 2, BasisMethod::Parent);
    assert_eq!(t.segment(0), [0, 10, 20]);
    let f = t.node_features(0);
    // l_perp_2 = distance of (1,0,0) from the chord to (1,1,0) = 1/sqrt(2); l_s = 2
    assert_abs_diff_eq!(f[0], 0.5f64.sqrt(), epsilon = 1e-12);
    // the extra point (a child's split) lies in z = 0: no offset from the plane
    assert!(f[1] < 1e-12);
    // kappa'_2 of a single vector is 1
    assert_eq!(f[2], 1.0);
    // PCA: points on an L in the plane z = 0, so lambda'_3 = 0; by the symmetry about the
    // diagonal the covariance is [[a, -b, 0], [-b, a, 0], [0, 0, 0]], lambda = a +- b
    let pts: Vec<[f64; 2]> = data.chunks(3).map(|p| [p[0], p[1]]).collect();
    let n = pts.len() as f64;
    let mean = [pts.iter().map(|p| p[0]).sum::<f64>() / n, pts.iter().map(|p| p[1]).sum::<f64>() / n];
    let cxx = pts.iter().map(|p| (p[0] - mean[0]).powi(2)).sum::<f64>() / n;
    let cxy = pts.iter().map(|p| (p[0] - mean[0]) * (p[1] - mean[1])).sum::<f64>() / n;
    let expected = (cxx - cxy.abs()) / (cxx + cxy.abs());
    assert_abs_diff_eq!(f[5], expected, epsilon = 1e-12);
    assert!(f[6] < 1e-15);
}

#[test]
fn both_methods_agree_at_the_root_and_differ_below() {
    let data: Vec<f64> = (0..300)
        .flat_map(|k| {
            let t = k as f64 * 0.03;
            [t.cos() * (1.0 + 0.2 * t), (1.5 * t).sin(), 0.3 * (0.7 * t).cos()]
        })
        .collect();
    let tp = build(&data, 3, 4, BasisMethod::Parent);
    let tn = build(&data, 3, 4, BasisMethod::Neighbor);
    assert_eq!(tp.node_features(0), tn.node_features(0));
    assert_eq!(tp.r_mid(), tn.r_mid());
    let differ = (1..tp.n_nodes()).any(|i| tp.node_features(i) != tn.node_features(i));
    assert!(differ, "the extra basis points of the two methods should differ below the root");
}

#[test]
fn serde_round_trip_keeps_the_tree_and_its_distances() {
    let a: Vec<f64> = (0..120).flat_map(|k| [(k as f64 * 0.1).sin(), k as f64 * 0.01, (k as f64 * 0.05).cos()]).collect();
    let b: Vec<f64> = (0..90).flat_map(|k| [(k as f64 * 0.12).cos(), (k as f64 * 0.07).sin(), k as f64 * 0.02]).collect();
    let ta = build(&a, 3, 5, BasisMethod::Neighbor);
    let tb = build(&b, 3, 5, BasisMethod::Neighbor);
    let json = serde_json::to_string(&ta).unwrap();
    let back: CurvatureTree = serde_json::from_str(&json).unwrap();
    assert_eq!(back, ta);
    assert_eq!(similarity(&back, &tb, 5).unwrap(), similarity(&ta, &tb, 5).unwrap());
}

#[test]
fn deeper_comparison_adds_exactly_the_next_level() {
    let a: Vec<f64> = (0..200).flat_map(|k| [(k as f64 * 0.04).sin(), (k as f64 * 0.09).cos()]).collect();
    let b: Vec<f64> = (0..150).flat_map(|k| [(k as f64 * 0.05).cos(), (k as f64 * 0.02).sin()]).collect();
    let ta = build(&a, 2, 5, BasisMethod::Parent);
    let tb = build(&b, 2, 5, BasisMethod::Parent);
    let mut prev = 0.0;
    for depth in 1..=5 {
        let l = similarity(&ta, &tb, depth).unwrap();
        assert!(l >= prev, "l_f must not decrease with depth");
        // each level adds at most (#nodes x stride) / 2^d, i.e. at most stride / 2 per level
        assert!(l - prev <= ta.stride() as f64 * 0.5 + 1e-12);
        prev = l;
    }
}

#[test]
fn corrupt_serialized_trees_are_rejected_not_compared() {
    let a: Vec<f64> = (0..60).flat_map(|k| [(k as f64 * 0.1).sin(), (k as f64 * 0.2).cos(), k as f64 * 0.01]).collect();
    let t = build(&a, 3, 4, BasisMethod::Parent);
    let good: serde_json::Value = serde_json::to_value(&t).unwrap();
    let cases: [(&str, serde_json::Value); 5] = [
        ("level_offsets", serde_json::json!([0, 1, 3, 99])),
        ("features", serde_json::json!([0.5])),
        ("r_mid", serde_json::json!([0.5, 0.75, 0.25])),
        ("dim", serde_json::json!(1)),
        ("segments", serde_json::json!([[0, 0, 0]])),
    ];
    for (field, value) in cases {
        let mut bad = good.clone();
        bad[field] = value;
        let err = serde_json::from_value::<CurvatureTree>(bad).unwrap_err();
        assert!(err.to_string().contains("corrupt"), "{field}: {err}");
    }
    // a normalized value outside [0, 1]
    let mut bad = good.clone();
    bad["features"][0] = serde_json::json!(2.0);
    assert!(serde_json::from_value::<CurvatureTree>(bad).is_err());
    assert_eq!(serde_json::from_value::<CurvatureTree>(good).unwrap(), t);
}
