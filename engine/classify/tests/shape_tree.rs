//! The splitting process (3.37)-(3.38) against a direct evaluation of the energy, and the
//! tree structure of Alg. 7.

mod common;

use common::walk;
use mimic_classify::{PathView, ShapeTree};
use proptest::prelude::*;

/// (3.37)-(3.38) evaluated literally: project every point on the chord, no prefix sums.
fn energy(p: &[Vec<f64>], a: usize, i: usize, b: usize) -> f64 {
    let part = |lo: usize, hi: usize| -> f64 {
        let chord: Vec<f64> = (0..p[0].len()).map(|r| p[hi][r] - p[lo][r]).collect();
        let c2: f64 = chord.iter().map(|x| x * x).sum();
        let mut arc = 0.0;
        let mut s = 0.0;
        for k in lo..=hi {
            if k > lo {
                arc += p[k].iter().zip(&p[k - 1]).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt();
            }
            let rel: Vec<f64> = p[k].iter().zip(&p[lo]).map(|(x, y)| x - y).collect();
            let t = if c2 > 0.0 { rel.iter().zip(&chord).map(|(x, y)| x * y).sum::<f64>() / c2 } else { 0.0 };
            s += rel.iter().zip(&chord).map(|(x, y)| (x - t * y).powi(2)).sum::<f64>();
        }
        (hi - lo + 1) as f64 * arc * arc + s
    };
    part(a, i) + part(i, b)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    #[test]
    fn every_split_minimizes_the_energy(d in 1usize..5, steps in prop::collection::vec(-1.0f64..1.0, 12..400)) {
        let n = steps.len() / d;
        prop_assume!(n >= 3);
        let data = walk(&steps[..n * d], d);
        let p: Vec<Vec<f64>> = data.chunks(d).map(<[f64]>::to_vec).collect();
        let tree = ShapeTree::build(PathView::new(&data, d).unwrap(), 6).unwrap();
        for node in tree.nodes() {
            let best = (node.start + 1..node.end).map(|i| energy(&p, node.start, i, node.end)).fold(f64::INFINITY, f64::min);
            let chosen = energy(&p, node.start, node.split, node.end);
            prop_assert!(chosen <= best + 1e-9 * best.max(1.0), "split {} energy {chosen} > {best}", node.split);
        }
    }
}

#[test]
fn equidistant_line_splits_in_the_middle() {
    // S = 0 on a straight line, so (3.38) minimizes m1 A1^2 + m2 A2^2: the middle index.
    let data: Vec<f64> = (0..33).flat_map(|k| [0.5 * k as f64, 1.0, -0.25 * k as f64]).collect();
    let tree = ShapeTree::build(PathView::new(&data, 3).unwrap(), 3).unwrap();
    let splits: Vec<usize> = tree.nodes().iter().map(|n| n.split).collect();
    assert_eq!(splits, vec![16, 8, 24, 4, 12, 20, 28]);
}

#[test]
fn symmetric_corner_is_the_split_and_its_children_are_straight() {
    // a V with 15 points per leg: both energies pick the corner, index 14
    let mut data = Vec::new();
    for k in 0..15 {
        data.extend([k as f64, -(k as f64)]);
    }
    for k in 1..15 {
        data.extend([14.0 + k as f64, -14.0 + k as f64]);
    }
    let tree = ShapeTree::build(PathView::new(&data, 2).unwrap(), 2).unwrap();
    assert_eq!(tree.nodes()[0].split, 14);
    let children: Vec<usize> = tree.nodes()[1..].iter().map(|n| n.split).collect();
    assert_eq!(children, vec![7, 21]);
}

#[test]
fn node_positions_follow_algorithm_7() {
    let data: Vec<f64> = (0..200)
        .flat_map(|k| {
            let t = k as f64 * 0.05;
            [t.cos(), (2.0 * t).sin(), 0.1 * t]
        })
        .collect();
    let tree = ShapeTree::build(PathView::new(&data, 3).unwrap(), 5).unwrap();
    assert_eq!(tree.levels(), 5);
    for depth in 1..=5 {
        let level = &tree.nodes()[tree.level_range(depth)];
        assert_eq!(level.len(), 1 << (depth - 1));
        for (k, node) in level.iter().enumerate() {
            // full tree: r_m of the k-th node of depth d is (2k + 1) / 2^d
            let expected = (2 * k + 1) as f64 / f64::from(1u32 << depth);
            assert_eq!(node.r[1], expected);
            assert_eq!(node.depth, depth);
            if let Some(p) = node.parent {
                let parent = tree.nodes()[p];
                assert!(node.start == parent.start || node.start == parent.split);
                assert!(node.end == parent.split || node.end == parent.end);
            }
        }
        // chronological order: segments tile the path left to right
        for w in level.windows(2) {
            assert_eq!(w[0].end, w[1].start);
        }
    }
}

#[test]
fn single_child_inherits_the_parent_position() {
    // 4 points: root [0, 3] splits at 1 or 2, leaving one 3-point child
    let data = [0.0, 0.0, 1.0, 0.2, 2.0, 0.0, 3.0, 0.3];
    let tree = ShapeTree::build(PathView::new(&data, 2).unwrap(), 4).unwrap();
    assert_eq!(tree.levels(), 2);
    let child = tree.nodes()[1];
    assert_eq!(child.r, tree.nodes()[0].r);
    assert_eq!(tree.nodes()[0].children.iter().flatten().count(), 1);
}
