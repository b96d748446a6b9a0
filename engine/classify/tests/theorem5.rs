//! Theorem 5: `l_f` is invariant to rigid transformations and uniform scaling.
//!
//! Random walks in 2, 3 and 6 dimensions, random proper rotations, translations and
//! scales over six orders of magnitude; both basis methods, all depths 1..=5.

mod common;

use common::{rotation_from, transform, walk};
use mimic_classify::{BasisMethod, CurvatureTree, PathView, TreeConfig, similarity};
use proptest::prelude::*;

fn tree(data: &[f64], d: usize, method: BasisMethod) -> CurvatureTree {
    CurvatureTree::build(PathView::new(data, d).unwrap(), TreeConfig::new(5, method)).unwrap()
}

fn case() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>, f64)> {
    prop_oneof![Just(2usize), Just(3usize), Just(6usize)].prop_flat_map(|d| {
        (
            Just(d),
            (20usize..150).prop_flat_map(move |n| prop::collection::vec(-1.0f64..1.0, n * d)),
            (15usize..150).prop_flat_map(move |n| prop::collection::vec(-1.0f64..1.0, n * d)),
            prop::collection::vec(-1.0f64..1.0, d * d),
            prop::collection::vec(-100.0f64..100.0, d),
            -3.0f64..3.0,
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn l_f_is_invariant_to_rigid_motion_and_scale((d, steps_a, steps_b, raw, shift, log_gamma) in case()) {
        let a = walk(&steps_a, d);
        let b = walk(&steps_b, d);
        let rot = rotation_from(&raw, d);
        let gamma = 10f64.powf(log_gamma);
        let a_moved = transform(&a, d, &rot, &shift, gamma);
        let b_moved = transform(&b, d, &rot.transpose(), &shift.iter().map(|s| -0.5 * s).collect::<Vec<_>>(), 1.0 / gamma);
        for method in BasisMethod::ALL {
            let (ta, tb) = (tree(&a, d, method), tree(&b, d, method));
            let (ta2, tb2) = (tree(&a_moved, d, method), tree(&b_moved, d, method));
            for depth in 1..=5 {
                let self_distance = similarity(&ta, &ta2, depth).unwrap();
                prop_assert!(self_distance.abs() < 1e-9, "l_f(a, T a) = {self_distance} at depth {depth}, {method:?}");
                let before = similarity(&ta, &tb, depth).unwrap();
                let after = similarity(&ta2, &tb2, depth).unwrap();
                prop_assert!((before - after).abs() < 1e-9, "l_f changed {before} -> {after} at depth {depth}, {method:?}");
                prop_assert!(before.is_finite() && before >= 0.0);
            }
        }
    }
}

/// Regression: a uniformly sampled helix arc is symmetric under a half-turn that reverses
/// it, so its split candidates `i` and `n - 1 - i` tie exactly; before `TIE_TOL`, rounding
/// picked one or the other depending on the pose and `l_f(a, T a)` was not zero.
#[test]
fn symmetric_arc_ties_resolve_the_same_way_in_every_pose() {
    let a: Vec<f64> = (0..40)
        .flat_map(|k| {
            let t = k as f64 / 39.0 * std::f64::consts::FRAC_PI_2;
            [t.cos(), t.sin(), 0.1 * t]
        })
        .collect();
    let b: Vec<f64> = a.chunks(3).flat_map(|p| [3.0 * p[1] + 1.0, -3.0 * p[0], 3.0 * p[2] - 2.0]).collect();
    for method in BasisMethod::ALL {
        let (ta, tb) = (tree(&a, 3, method), tree(&b, 3, method));
        for depth in 1..=5 {
            let l = similarity(&ta, &tb, depth).unwrap();
            assert!(l < 1e-9, "{method:?} depth {depth}: l_f = {l}");
        }
    }
}
