//! Time per shot of `ThesisPhysics`: an 8-ball break and a cut shot into a corner pocket.
//!
//! `CARGO_TARGET_DIR=/work/target-pool cargo bench -p mimic-pool --bench shots`

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_pool::{Ball, ShotSimulator, Stroke, TableState, ThesisPhysics};

fn cut_shot(sim: &ThesisPhysics) -> (TableState, Stroke) {
    let g = *sim.geometry();
    let r = g.ball_radius;
    let target = [g.length - 0.3, g.width - 0.3];
    let dir = [g.length - target[0], g.width - target[1]];
    let n = dir[0].hypot(dir[1]);
    let ghost = [target[0] - 2.0 * r * dir[0] / n, target[1] - 2.0 * r * dir[1] / n];
    let cue = [1.4, 0.9];
    let mut s = TableState::cue_only(cue);
    s.balls[1] = Ball::at_rest(target);
    (s, Stroke::centre(0.4, (ghost[1] - cue[1]).atan2(ghost[0] - cue[0])))
}

fn bench(c: &mut Criterion) {
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let rack = TableState::rack(&g);
    let brk = Stroke::centre(1.6, 0.002);
    c.bench_function("break_8ball", |b| b.iter(|| sim.simulate(black_box(&rack), black_box(&brk)).unwrap()));
    let (s, k) = cut_shot(&sim);
    c.bench_function("cut_shot_corner", |b| b.iter(|| sim.simulate(black_box(&s), black_box(&k)).unwrap()));
    let single = TableState::cue_only([0.5, 0.4]);
    let k = Stroke::centre(0.5, 0.7);
    c.bench_function("single_ball_cushions", |b| b.iter(|| sim.simulate(black_box(&single), black_box(&k)).unwrap()));
}

criterion_group!(benches, bench);
criterion_main!(benches);
