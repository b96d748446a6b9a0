//! The volleyball replan step (thesis Sec. 2.10.1: "replan a new trajectory within one sampling
//! step" of 1 ms): a fresh plan for a new throw (impact model, time map, spline LTE, hull
//! avoidance, IK check along the motion), a refinement of a running motion, and a plan whose
//! hulls need an avoidance round.
//!
//! `CARGO_TARGET_DIR=/work/target-volley cargo bench -p mimic-volleyball --bench volleyball`

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_volleyball::impact::{ImpactModel, Parabola};
use mimic_volleyball::{HitPlanner, PlannerConfig};
use std::hint::black_box;

#[path = "../tests/common/volleyball_scene.rs"]
mod scene;

fn config() -> PlannerConfig {
    scene::config(ImpactModel { restitution: 0.1, stick: 0.5 })
}

/// A throw from the far end of the table onto the circle at `angle` deg after `t`.
fn throw(angle: f64, t: f64) -> Parabola {
    scene::throw(-0.85, 0.15, angle, t)
}

fn bench(c: &mut Criterion) {
    let reference = scene::reference();
    let start = reference.start();
    let f = throw(95.0, 0.7);
    let mut p = HitPlanner::new(config(), reference.clone());
    c.bench_function("volleyball/plan (new throw)", |b| b.iter(|| black_box(p.plan(black_box(&f), 0.08, start).unwrap())));
    p.plan(&f, 0.08, start).unwrap();
    let g = Parabola { v0: [f.v0[0] + 0.02, f.v0[1]], ..f };
    c.bench_function("volleyball/refine (running motion)", |b| b.iter(|| black_box(p.refine(black_box(&g), 0.2).unwrap())));
    // a hit far right (70 deg): the unshifted hulls cross x = 0.33, one shift round clears them
    let mut tight = HitPlanner::new(config(), reference);
    let h = throw(70.0, 0.8);
    let rounds = tight.plan(&h, 0.08, start).unwrap().avoidance.iterations;
    c.bench_function(&format!("volleyball/plan with hull avoidance ({rounds} rounds)"), |b| {
        b.iter(|| black_box(tight.plan(black_box(&h), 0.08, start).unwrap()))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
