//! Planner cost per decision on the straight-line test double (the study's budget driver):
//! `cargo bench -p mimic-strategy --bench planner`.

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_pool::TableState;
use mimic_strategy::rules::Game;
use mimic_strategy::testing::StraightLineTable;
use mimic_strategy::{ConstraintMode, OpponentModel, Planner, SearchConfig};

fn opened_table(sim: &StraightLineTable) -> Game {
    // Spread the rack: a break of the test double.
    let g = sim.geometry;
    let mut t = TableState::rack(&g);
    for (i, b) in t.balls.iter_mut().enumerate().skip(1) {
        let k = i as f64;
        b.pos = [0.3 + 0.13 * k, 0.2 + 0.85 * ((k * 0.618).fract())];
    }
    t.balls[0].pos = [0.4, 0.6];
    Game::in_progress(t, 0)
}

fn bench(c: &mut Criterion) {
    let sim = StraightLineTable::default();
    let game = opened_table(&sim);
    for depth in [0u8, 1] {
        let cfg = SearchConfig { parallel: false, ..SearchConfig::robot(depth, OpponentModel::Human, ConstraintMode::None) };
        let p = Planner::new(&sim, cfg, None).unwrap();
        c.bench_function(&format!("plan_depth{depth}_serial"), |b| b.iter(|| p.plan(&game).unwrap()));
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
