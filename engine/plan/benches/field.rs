//! The reactive avoider's work per control step: force-field LTE (2.32)-(2.34) on n = 500
//! points with 10 spheres (issue 7 target: under 100 us). `avoid` with 1 and with 201
//! iterations; the per-iteration cost is `(t_201 - t_1) / 200` (setup and factorization
//! cancel).
//!
//! `avoider_step`: one `ForceField::iterate` (the `reactive_avoider` unit's step) on n = 500
//! points against 10 obstacles lying on the path, spheres only and mixed (3 spheres, 4
//! boxes, 3 capsules), with segment distances (the unit's default); the path settles at the
//! field's equilibrium during the warm-up, the steady state of a running avoider.
//!
//! `CARGO_TARGET_DIR=/work/target-plan cargo bench -p mimic-plan --bench field`

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_lte::Trajectory;
use mimic_plan::Obstacle;
use mimic_plan::field::{FieldParams, ForceField, avoid};

fn bench(c: &mut Criterion) {
    let n = 500;
    let pts: Vec<f64> = (0..n).flat_map(|i| [-1.0 + 2.0 * i as f64 / (n - 1) as f64, 0.0]).collect();
    let r = Trajectory::equitemporal(pts, 2, 0.01).unwrap();
    let obs: Vec<Obstacle> = (0..10).map(|k| Obstacle::sphere(&[-0.9 + 0.2 * k as f64, 0.3], 0.05).unwrap()).collect();
    let mut g = c.benchmark_group("avoider_n500_10_spheres");
    for seg in [false, true] {
        for iterations in [1, 201] {
            let p = FieldParams {
                alpha: 0.002,
                beta: 1.0,
                gamma: 2.0,
                phi: 0.05,
                margin: 0.05,
                influence: 0.1,
                max_step: 0.02,
                iterations,
                tolerance: 0.0,
                segment_distance: seg,
                ..FieldParams::default()
            };
            let name = format!("{}_{iterations}_iterations", if seg { "segment" } else { "point" });
            g.bench_function(name, |b| b.iter(|| avoid(&r, &obs, &p).unwrap()));
        }
    }
    g.finish();

    let mut g = c.benchmark_group("avoider_step_n500_10_obstacles");
    let x = |k: usize| -0.9 + 0.2 * k as f64;
    let spheres: Vec<Obstacle> = (0..10).map(|k| Obstacle::sphere(&[x(k), 0.03], 0.04).unwrap()).collect();
    let mixed: Vec<Obstacle> = (0..10)
        .map(|k| match k % 3 {
            0 => Obstacle::sphere(&[x(k), 0.03], 0.04).unwrap(),
            1 => Obstacle::cuboid(&[x(k), 0.03], &[0.03, 0.04]).unwrap(),
            _ => Obstacle::capsule(&[x(k) - 0.03, 0.03], &[x(k) + 0.03, 0.05], 0.03).unwrap(),
        })
        .collect();
    let p = FieldParams {
        alpha: 0.002,
        beta: 1.0,
        gamma: 2.0,
        phi: 0.05,
        margin: 0.05,
        influence: 0.1,
        max_step: 0.02,
        segment_distance: true,
        ..FieldParams::default()
    };
    for (name, obs) in [("spheres", &spheres), ("mixed", &mixed)] {
        let mut field = ForceField::new(&r, &p).unwrap();
        for _ in 0..3000 {
            field.iterate(obs).unwrap();
        }
        g.bench_function(name, |b| b.iter(|| field.iterate(obs).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
