//! Diagnostic: plays a few study games and writes every (state, stroke) that the thesis
//! physics refuses to `out/pool_aborts.json`.
use std::sync::Mutex;

use mimic_pool::{
    PoolError, ShotOutcome, ShotSimulator, Stroke, TableGeometry, TableState, ThesisPhysics,
};
use mimic_strategy::study::{StudyConfig, run_setting, thesis_settings};
use mimic_strategy::{
    ConstraintMode, HumanPlayer, OpponentModel, ReachMap, RobotModel, SearchConfig,
};

struct Recorder {
    sim: ThesisPhysics,
    failed: Mutex<Vec<(TableState, Stroke, String)>>,
}

impl ShotSimulator for Recorder {
    fn geometry(&self) -> &TableGeometry {
        self.sim.geometry()
    }
    fn simulate(&self, state: &TableState, stroke: &Stroke) -> Result<ShotOutcome, PoolError> {
        let r = self.sim.simulate(state, stroke);
        if let Err(e) = &r
            && matches!(e, PoolError::EventBudget(_)) {
                self.failed
                    .lock()
                    .unwrap()
                    .push((*state, *stroke, e.to_string()));
            }
        r
    }
}

fn main() {
    let games: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(5);
    let rec = Recorder {
        sim: ThesisPhysics::default(),
        failed: Mutex::new(Vec::new()),
    };
    let reach = ReachMap::new(RobotModel::default(), rec.geometry(), 0.02);
    let cfg = StudyConfig {
        games_per_start: games,
        seed: 2014,
        robot: SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None),
        human: HumanPlayer::default(),
        max_shots: 150,
    };
    let settings = thesis_settings();
    for (i, s) in settings.iter().enumerate() {
        let r = run_setting(&rec, &reach, &cfg, *s, i, None).unwrap();
        eprintln!(
            "{}: robot {} aborted {} ({:.1}s)",
            r.name, r.robot_wins, r.aborted, r.wall_s
        );
    }
    let f = rec.failed.lock().unwrap();
    eprintln!("{} refused shots", f.len());
    std::fs::create_dir_all("out").unwrap();
    std::fs::write("out/pool_aborts.json", serde_json::to_string(&*f).unwrap()).unwrap();
}
