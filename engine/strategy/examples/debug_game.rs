//! Prints one game on the straight-line test double, shot by shot:
//! `cargo run --release -p mimic-strategy --example debug_game -- SEED [double]` (default:
//! the thesis physics).

use mimic_pool::{ShotSimulator, ThesisPhysics};
use mimic_strategy::testing::StraightLineTable;
use mimic_strategy::{ConstraintMode, HumanPlayer, Match, OpponentModel, PlayerSpec, ReachMap, RobotModel, SearchConfig};

fn main() {
    let seed: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(42);
    let double = std::env::args().nth(2).as_deref() == Some("double");
    let sim: Box<dyn ShotSimulator> = if double { Box::new(StraightLineTable::default()) } else { Box::new(ThesisPhysics::default()) };
    let sim = sim.as_ref();
    let map = ReachMap::new(RobotModel::default(), sim.geometry(), 0.02);
    let t0 = std::time::Instant::now();
    let robot = SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::WithRepositioning);
    let m = Match::new(sim, [PlayerSpec::Robot(robot), PlayerSpec::Human(HumanPlayer::default())], Some(&map));
    let rec = m.play(0, seed).expect("game");
    for s in &rec.shots {
        println!(
            "p{} {:?} placed={} repos={} foul={:?} own={} opp={} cont={} win={:?}",
            s.player,
            s.kind,
            s.placed,
            s.repositioned,
            s.verdict.foul,
            s.verdict.own_pocketed,
            s.verdict.opp_pocketed,
            s.verdict.continues,
            s.verdict.winner
        );
    }
    println!(
        "winner {:?} after {} shots, {} planning simulations, {:.2} s, aborted {:?}",
        rec.winner,
        rec.shots.len(),
        rec.planning_shots,
        t0.elapsed().as_secs_f64(),
        rec.aborted
    );
}
