//! 10,000 Laplacian-RRT* iterations (biased, Table 2.2 parameters) in 2D (Fig. 2.14 scene)
//! and 3D (lift-the-cup scene), and RRT* on the straight-reference scene.
//!
//! `CARGO_TARGET_DIR=/work/target-plan cargo bench -p mimic-plan --bench rrt`

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_plan::rrt::{AlwaysValid, LaplacianParams, RrtStarParams, laplacian_rrt_star, rrt_star};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("laplacian_rrt_star_10k");
    g.sample_size(10);
    let (reference, scene) = common::sinusoid_scene();
    g.bench_function("2d", |b| {
        b.iter(|| laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, 0), &mut AlwaysValid).unwrap())
    });
    let (cup, cscene) = common::cup_scene();
    g.bench_function("3d", |b| {
        b.iter(|| {
            let mut p = LaplacianParams::biased(10_000, 0.02, 0);
            p.phi_r = 1e-4;
            p.kappa_r = 0.6;
            laplacian_rrt_star(&cup, &cscene, &p, &mut AlwaysValid).unwrap()
        })
    });
    g.finish();
    let mut g = c.benchmark_group("rrt_star_10k");
    g.sample_size(10);
    let (straight, sscene) = common::straight_scene();
    g.bench_function("2d_straight", |b| {
        b.iter(|| {
            rrt_star(
                straight.point(0),
                straight.point(49),
                &sscene,
                &RrtStarParams { iterations: 10_000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed: 0 },
                &mut AlwaysValid,
            )
            .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
