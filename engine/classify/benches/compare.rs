//! 1:1 comparison with precomputed trees at depth 3 and 5 (thesis, Matlab: 169 us and
//! 648 us), tree construction against the number of points, and the baselines.
//!
//! ```text
//! CARGO_TARGET_DIR=/work/target-classify cargo bench -p mimic-classify --bench compare
//! ```

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use mimic_classify::baselines::{Scratch, center_and_scale, discrete_frechet, dtw, lcss_distance};
use mimic_classify::dataset::{Dataset, DatasetConfig, base_shape};
use mimic_classify::{BasisMethod, CurvatureTree, Path, PathView, TreeConfig, similarity};
use std::hint::black_box;

fn shape_path(class: usize, n: usize) -> Path {
    let data = (0..n).flat_map(|k| base_shape(class, k as f64 / (n - 1) as f64)).collect();
    Path::new(data, 3).unwrap()
}

fn comparison(c: &mut Criterion) {
    let set = Dataset::base_3d(DatasetConfig::default()).unwrap();
    let (a, b) = (&set.paths[0], &set.paths[57]);
    let mut group = c.benchmark_group("compare_1to1");
    for method in BasisMethod::ALL {
        let config = TreeConfig::new(5, method);
        let ta = CurvatureTree::build(a.view(), config).unwrap();
        let tb = CurvatureTree::build(b.view(), config).unwrap();
        for depth in [3, 5] {
            group.bench_function(BenchmarkId::new(format!("curvature_tree_{method:?}"), depth), |bench| {
                bench.iter(|| similarity(black_box(&ta), black_box(&tb), depth).unwrap())
            });
        }
    }
    let (na, nb) = (center_and_scale(a.view()).unwrap(), center_and_scale(b.view()).unwrap());
    let mut scratch = Scratch::with_capacity(600);
    let label = format!("{}x{}", a.n_points(), b.n_points());
    group.bench_function(BenchmarkId::new("dtw_window_0.1", &label), |bench| {
        bench.iter(|| dtw(black_box(na.view()), black_box(nb.view()), 0.1, &mut scratch).unwrap())
    });
    group.bench_function(BenchmarkId::new("lcss", &label), |bench| {
        bench.iter(|| lcss_distance(black_box(na.view()), black_box(nb.view()), 0.25, 0.1, &mut scratch).unwrap())
    });
    group.bench_function(BenchmarkId::new("frechet", &label), |bench| {
        bench.iter(|| discrete_frechet(black_box(na.view()), black_box(nb.view()), &mut scratch).unwrap())
    });
    group.finish();
}

fn construction(c: &mut Criterion) {
    let mut group = c.benchmark_group("build_tree_depth5");
    group.sample_size(20);
    for n in [62, 125, 250, 564, 1000, 2000] {
        let p = shape_path(6, n);
        let view: PathView<'_> = p.view();
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |bench, _| {
            bench.iter(|| CurvatureTree::build(black_box(view), TreeConfig::new(5, BasisMethod::Parent)).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, comparison, construction);
criterion_main!(benches);
