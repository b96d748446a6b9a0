//! The comparison hot path allocates nothing: `similarity` on stored trees, and the
//! baselines once their scratch has grown to the longest path.

use mimic_alloc_count::allocations;
use mimic_classify::baselines::{Scratch, discrete_frechet, dtw, lcss_distance};
use mimic_classify::{BasisMethod, CurvatureTree, PathView, TreeConfig, similarity};

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

#[test]
fn comparisons_do_not_allocate() {
    let a: Vec<f64> = (0..300).flat_map(|k| [(k as f64 * 0.03).sin(), (k as f64 * 0.05).cos(), k as f64 * 0.01]).collect();
    let b: Vec<f64> = (0..200).flat_map(|k| [(k as f64 * 0.04).cos(), (k as f64 * 0.02).sin(), k as f64 * 0.02]).collect();
    let (pa, pb) = (PathView::new(&a, 3).unwrap(), PathView::new(&b, 3).unwrap());
    let config = TreeConfig::new(5, BasisMethod::Parent);
    let (ta, tb) = (CurvatureTree::build(pa, config).unwrap(), CurvatureTree::build(pb, config).unwrap());
    let mut scratch = Scratch::with_capacity(300);
    // grow the scratch once
    dtw(pa, pb, 0.1, &mut scratch).unwrap();
    lcss_distance(pa, pb, 0.1, 0.1, &mut scratch).unwrap();

    let before = allocations();
    let mut sink = 0.0;
    for depth in 1..=5 {
        sink += similarity(&ta, &tb, depth).unwrap();
    }
    sink += dtw(pa, pb, 0.1, &mut scratch).unwrap();
    sink += dtw(pb, pa, 1.0, &mut scratch).unwrap();
    sink += lcss_distance(pa, pb, 0.1, 0.1, &mut scratch).unwrap();
    sink += discrete_frechet(pa, pb, &mut scratch).unwrap();
    let after = allocations();
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "the hot path allocated {} times", after - before);
}
