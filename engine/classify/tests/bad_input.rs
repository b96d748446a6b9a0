//! Bad input: every case gives a typed error whose message names the culprit, or a
//! documented rule with finite values in [0, 1]; never a panic, never NaN.

use mimic_classify::baselines::{Scratch, center_and_scale, discrete_frechet, dtw, lcss_distance};
use mimic_classify::{BasisMethod, ClassifyError, CurvatureTree, PathView, TreeConfig, similarity};

const PARENT5: TreeConfig = TreeConfig { max_depth: 5, method: BasisMethod::Parent };

fn build(data: &[f64], d: usize, config: TreeConfig) -> mimic_classify::Result<CurvatureTree> {
    CurvatureTree::build(PathView::new(data, d)?, config)
}

fn assert_sane(tree: &CurvatureTree) {
    for i in 0..tree.n_nodes() {
        for &v in tree.node_features(i) {
            assert!(v.is_finite() && (0.0..=1.0).contains(&v), "node {i} value {v}");
        }
    }
}

fn helix(n: usize) -> Vec<f64> {
    (0..n)
        .flat_map(|k| {
            let t = k as f64 * 0.2;
            [t.cos(), t.sin(), 0.1 * t]
        })
        .collect()
}

#[test]
fn fewer_than_three_points_is_a_typed_error() {
    for n in 0..3 {
        let data = helix(n);
        let err = build(&data, 3, PARENT5).unwrap_err();
        assert_eq!(err, ClassifyError::TooFewPoints { n_points: n, needed: 3 });
        assert!(err.to_string().contains(&format!("{n} points")) && err.to_string().contains("at least 3"));
    }
}

#[test]
fn nan_and_infinity_name_the_point_and_coordinate() {
    let mut data = helix(10);
    data[3 * 4 + 1] = f64::NAN;
    let err = PathView::new(&data, 3).unwrap_err();
    assert!(matches!(err, ClassifyError::NonFinite { point: 4, coord: 1, .. }), "{err:?}");
    assert!(err.to_string().contains("coordinate 1 of point 4"));
    data[3 * 4 + 1] = f64::NEG_INFINITY;
    assert!(matches!(PathView::new(&data, 3), Err(ClassifyError::NonFinite { point: 4, coord: 1, .. })));
}

#[test]
fn ragged_buffer_and_zero_dimension_are_rejected() {
    let data = [0.0; 7];
    let err = PathView::new(&data, 3).unwrap_err();
    assert_eq!(err, ClassifyError::ShapeMismatch { len: 7, dim: 3 });
    assert!(err.to_string().contains("multiple of 3"));
    assert!(matches!(PathView::new(&data, 0), Err(ClassifyError::DimensionTooSmall { dim: 0, .. })));
}

#[test]
fn one_dimensional_paths_have_no_subspace() {
    let data: Vec<f64> = (0..10).map(|k| k as f64).collect();
    assert_eq!(build(&data, 1, PARENT5).unwrap_err(), ClassifyError::DimensionTooSmall { dim: 1, min: 2 });
}

#[test]
fn all_points_coinciding_is_zero_extent() {
    let data = [1.5, -2.0, 3.0].repeat(20);
    assert_eq!(build(&data, 3, PARENT5).unwrap_err(), ClassifyError::ZeroExtent { n_points: 20 });
    assert!(matches!(center_and_scale(PathView::new(&data, 3).unwrap()), Err(ClassifyError::ZeroExtent { .. })));
}

#[test]
fn depth_out_of_range_is_rejected() {
    let data = helix(50);
    for depth in [0, 21] {
        let err = build(&data, 3, TreeConfig::new(depth, BasisMethod::Parent)).unwrap_err();
        assert_eq!(err, ClassifyError::InvalidDepth { depth, max: 20 });
    }
    let err = mimic_classify::ShapeTree::build(PathView::new(&data, 3).unwrap(), 0).unwrap_err();
    assert!(err.to_string().contains("max_depth") && err.to_string().contains("at least 1"));
    let t = build(&data, 3, TreeConfig::new(3, BasisMethod::Parent)).unwrap();
    assert_eq!(similarity(&t, &t, 4).unwrap_err(), ClassifyError::InvalidDepth { depth: 4, max: 3 });
    assert_eq!(similarity(&t, &t, 0).unwrap_err(), ClassifyError::InvalidDepth { depth: 0, max: 3 });
}

#[test]
fn mismatched_trees_are_rejected() {
    let a = build(&helix(40), 3, PARENT5).unwrap();
    let flat: Vec<f64> = helix(40).chunks(3).flat_map(|p| [p[0], p[1]]).collect();
    let b = build(&flat, 2, PARENT5).unwrap();
    assert_eq!(similarity(&a, &b, 2).unwrap_err(), ClassifyError::DimensionMismatch { left: 3, right: 2 });
    let c = build(&helix(40), 3, TreeConfig::new(5, BasisMethod::Neighbor)).unwrap();
    let err = similarity(&a, &c, 2).unwrap_err();
    assert!(err.to_string().contains("Parent") && err.to_string().contains("Neighbor"));
}

#[test]
fn repeated_points_and_pauses_are_allowed() {
    // zero-length segments at the start, in the middle (a pause) and at the end
    let mut data = [0.0, 0.0, 0.0].repeat(5);
    data.extend(helix(30));
    let pause = data[data.len() - 3..].to_vec();
    data.extend(pause.repeat(20));
    data.extend(helix(60).iter().map(|x| x + 0.5));
    let last = data[data.len() - 3..].to_vec();
    data.extend(last.repeat(7));
    for method in BasisMethod::ALL {
        let t = build(&data, 3, TreeConfig::new(5, method)).unwrap();
        assert_eq!(t.levels(), 5);
        assert_sane(&t);
        let reference = build(&helix(120), 3, TreeConfig::new(5, method)).unwrap();
        let l = similarity(&t, &reference, 5).unwrap();
        assert!(l.is_finite() && l > 0.0);
    }
}

#[test]
fn closed_loop_root_offset_is_maximal() {
    // p_1 = p_n: the chord is a point, S_2 = {0} and l'_2 = 2 |p_s - p_1| / l_s = 1.
    let data: Vec<f64> = (0..=64)
        .flat_map(|k| {
            let t = k as f64 / 64.0 * std::f64::consts::TAU;
            [t.cos() - 1.0, t.sin(), 0.0]
        })
        .collect::<Vec<f64>>();
    let mut data = data;
    let n = data.len();
    data.copy_within(0..3, n - 3); // close the loop exactly
    let t = build(&data, 3, PARENT5).unwrap();
    assert_sane(&t);
    let root = t.node_features(0);
    assert!((root[0] - 1.0).abs() < 1e-12, "l'_2 = {}", root[0]);
    assert_eq!(root[2], 0.0, "zero chord: kappa'_2 = 0 by rule");
}

#[test]
fn collinear_path_has_zero_offsets_and_singular_plane_basis() {
    let data: Vec<f64> = (0..40)
        .flat_map(|k| {
            let s = (k as f64 / 39.0).powi(2);
            [1.0 + 2.0 * s, -s, 0.5 * s]
        })
        .collect();
    for method in BasisMethod::ALL {
        let t = build(&data, 3, TreeConfig::new(4, method)).unwrap();
        assert_sane(&t);
        for i in 0..t.n_nodes() {
            let f = t.node_features(i); // [l'_2, l'_3, k'_2, k'_3, lam'_1, lam'_2, lam'_3]
            assert!(f[0] < 1e-7 && f[1] < 1e-7, "node {i}: offsets {f:?}");
            assert!(f[3] < 1e-7, "node {i}: collinear basis must be singular, kappa'_3 = {}", f[3]);
            assert!((f[4] - 1.0).abs() < 1e-12 && f[5] < 1e-9 && f[6] < 1e-9, "node {i}: PCA {f:?}");
        }
    }
}

#[test]
fn planar_path_has_no_offset_from_the_plane() {
    let data: Vec<f64> = (0..100)
        .flat_map(|k| {
            let t = k as f64 * 0.1;
            let (u, v) = (t.cos() * (1.0 + 0.3 * t), (2.0 * t).sin());
            // the plane spanned by (1, 2, 0) and (0, 1, 3), shifted
            [u + 4.0, 2.0 * u + v, 3.0 * v - 1.0]
        })
        .collect();
    for method in BasisMethod::ALL {
        let t = build(&data, 3, TreeConfig::new(5, method)).unwrap();
        assert_sane(&t);
        for i in 0..t.n_nodes() {
            let f = t.node_features(i);
            assert!(f[1] < 1e-9, "node {i}: l'_3 = {} off the plane", f[1]);
            assert!(f[6] < 1e-12, "node {i}: lambda'_3 = {}", f[6]);
        }
    }
}

#[test]
fn short_path_stores_fewer_levels_and_missing_levels_cost_the_maximum() {
    let short = helix(6); // 6 points: root [0,5], children of 3 points at most, no depth 4
    let long = helix(200);
    let ts = build(&short, 3, PARENT5).unwrap();
    let tl = build(&long, 3, PARENT5).unwrap();
    assert!(ts.levels() < 5 && ts.levels() >= 2, "levels {}", ts.levels());
    assert_sane(&ts);
    let stride = ts.stride() as f64;
    let have = similarity(&tl, &ts, ts.levels()).unwrap();
    let penalty: f64 = (ts.levels() + 1..=5).map(|d| tl.level_range(d).len() as f64 * stride / 2f64.powi(d as i32)).sum();
    let full = similarity(&tl, &ts, 5).unwrap();
    assert!((full - have - penalty).abs() < 1e-12, "{full} != {have} + {penalty}");
    // the short tree against the long one only sums its own nodes
    assert_eq!(similarity(&ts, &tl, 5).unwrap(), similarity(&ts, &tl, ts.levels()).unwrap());
}

#[test]
fn baselines_reject_bad_pairs_and_parameters() {
    let a = helix(10);
    let flat: Vec<f64> = a.chunks(3).flat_map(|p| [p[0], p[1]]).collect();
    let (pa, pf) = (PathView::new(&a, 3).unwrap(), PathView::new(&flat, 2).unwrap());
    let empty = PathView::new(&[], 3).unwrap();
    let mut s = Scratch::default();
    assert!(matches!(dtw(pa, pf, 0.1, &mut s), Err(ClassifyError::DimensionMismatch { left: 3, right: 2 })));
    assert!(matches!(discrete_frechet(pa, empty, &mut s), Err(ClassifyError::TooFewPoints { n_points: 0, .. })));
    let err = dtw(pa, pa, 1.5, &mut s).unwrap_err();
    assert!(err.to_string().contains("window") && err.to_string().contains("[0, 1]"));
    assert!(matches!(lcss_distance(pa, pa, 0.0, 0.1, &mut s), Err(ClassifyError::InvalidParameter { name: "epsilon", .. })));
    assert!(matches!(lcss_distance(pa, pa, f64::NAN, 0.1, &mut s), Err(ClassifyError::InvalidParameter { name: "epsilon", .. })));
    assert!(matches!(lcss_distance(pa, pa, 0.1, -0.1, &mut s), Err(ClassifyError::InvalidParameter { name: "time_window", .. })));
}
