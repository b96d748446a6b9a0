//! The volleyball replan step (thesis Sec. 2.10.1: "replan a new trajectory within one sampling
//! step" of 1 ms): a fresh plan for a new throw (impact model, time map, spline LTE, hull
//! avoidance, IK check along the motion), a refinement of a running motion, and a plan whose
//! hulls need an avoidance round.
//!
//! `CARGO_TARGET_DIR=/work/target-volley cargo bench -p mimic-units --bench volleyball`

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_units::volleyball::arm::Arm;
use mimic_units::volleyball::hull::Workspace;
use mimic_units::volleyball::impact::{ImpactModel, Parabola};
use mimic_units::volleyball::reference::Reference;
use mimic_units::volleyball::{HitPlanner, PlannerConfig};
use std::hint::black_box;
use std::path::PathBuf;

const G: f64 = 2.539;

fn config() -> PlannerConfig {
    PlannerConfig {
        arm: Arm::default(),
        impact: ImpactModel { restitution: 0.1, stick: 0.5 },
        g: G,
        base: [0.0, 0.0],
        rc: 0.5,
        arc_deg: [40.0, 150.0],
        waypoints: [[-0.40, 0.34], [-0.80, 0.0]],
        puck_radius: 0.032,
        min_reach: 0.2,
        max_reach: 0.45,
        freeze: 0.04,
        horizon: 1.5,
        max_plate_speed: 3.0,
        workspace: Workspace { x: [-0.33, 0.33], y: [0.0, 0.68] },
        eta: 1.5,
        max_iter: 20,
        joint_margin: 0.02,
        check_step: 0.005,
    }
}

fn throw(angle: f64, t: f64) -> Parabola {
    let (x0, y0) = (-0.85, 0.15);
    let (xt, yt) = (0.5 * angle.to_radians().cos(), 0.5 * angle.to_radians().sin());
    Parabola { t0: 0.0, p0: [x0, y0], v0: [(xt - x0) / t, (yt - y0 + 0.5 * G * t * t) / t], g: G }
}

fn bench(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/data/volleyball_reference.csv");
    let reference = Reference::read_csv(&path, 0.35, 0.05).unwrap();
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
    c.bench_function(&format!("volleyball/plan with hull avoidance ({rounds} rounds)"), |b| b.iter(|| black_box(tight.plan(black_box(&h), 0.08, start).unwrap())));
}

criterion_group!(benches, bench);
criterion_main!(benches);
