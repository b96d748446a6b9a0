//! Diagnostic: plays study games and writes to `out/pool_aborts.json` every (state, stroke,
//! reason) that the thesis physics refuses, and every accepted stroke whose rest state the
//! rules' tidying cannot make valid (with the untidied state in the reason).
//!
//! Usage: `pool_abort_dump [GAMES_PER_START (5)] [SETTING,SETTING,..]` (names as in
//! `docs/pool.md`, e.g. `with-repositioning/human/d1`; default: all nine).
use std::sync::Mutex;

use mimic_pool::{PoolError, ShotOutcome, ShotSimulator, Stroke, TableGeometry, TableState, ThesisPhysics};
use mimic_pool_study::study::{StudyConfig, run_setting, thesis_settings};
use mimic_strategy::{ConstraintMode, HumanPlayer, OpponentModel, ReachMap, RobotModel, SearchConfig};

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
        let refused = match &r {
            Err(e) => Some(e.to_string()),
            // a shot the physics accepts must leave a state it would accept in turn
            // once the rules have tidied it (a pocketed cue ball is the rules' business)
            Ok(out) => {
                let mut rest = out.final_state;
                mimic_pool::tidy_rest_state(self.geometry(), &mut rest);
                match mimic_pool::validate_state(self.geometry(), &rest) {
                    Err(PoolError::CueBallPocketed) | Ok(()) => None,
                    Err(e) => Some(format!(
                        "left a rest state the tidying cannot mend: {e}; untidied: {}",
                        serde_json::to_string(&out.final_state).unwrap()
                    )),
                }
            }
        };
        if let Some(why) = refused {
            self.failed.lock().unwrap().push((*state, *stroke, why));
        }
        r
    }
}

fn main() {
    let games: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    let rec = Recorder { sim: ThesisPhysics::default(), failed: Mutex::new(Vec::new()) };
    let reach = ReachMap::new(RobotModel::default(), rec.geometry(), 0.02);
    let cfg = StudyConfig {
        games_per_start: games,
        seed: 2014,
        robot: SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None),
        human: HumanPlayer::default(),
        max_shots: 150,
    };
    let settings = thesis_settings();
    // optional second argument: a comma-separated list of setting names to play
    let only: Option<Vec<String>> = std::env::args().nth(2).map(|s| s.split(',').map(str::to_owned).collect());
    for (i, s) in settings.iter().enumerate() {
        if let Some(names) = &only
            && !names.iter().any(|n| *n == s.name())
        {
            continue;
        }
        let r = run_setting(&rec, &reach, &cfg, *s, i, None).unwrap();
        eprintln!("{}: robot {} aborted {} ({:.1}s)", r.name, r.robot_wins, r.aborted, r.wall_s);
    }
    let f = rec.failed.lock().unwrap();
    eprintln!("{} refused shots", f.len());
    std::fs::create_dir_all("out").unwrap();
    std::fs::write("out/pool_aborts.json", serde_json::to_string(&*f).unwrap()).unwrap();
}
