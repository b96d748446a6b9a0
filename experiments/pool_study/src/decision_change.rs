//! How often the robot's opponent model changes its decision (issue 19): the same table
//! states planned by the two arms of Fig. 4.7 (without and with the human model, everything
//! else equal), the share of states where they choose a different (object ball, pocket) or
//! a pot against a safety, and the difference of the two root values V(S0) of (4.8).
//!
//! States: Fig. 4.6's random mid-game tables ([`crate::depth_study::random_state`]) and a
//! sample of the states the robot meets in study games ([`study_states`]).

use mimic_pool::{ShotSimulator, TableState};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use mimic_strategy::Result;
use mimic_strategy::constraints::ReachMap;
use mimic_strategy::game::{GameRecord, Match, PlayerSpec};
use mimic_strategy::human::HumanPlayer;
use mimic_strategy::rules::{Game, Group};
use mimic_strategy::search::{PlanKind, Planner, SearchConfig};

/// The two arms' decisions on a set of states.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct DecisionChange {
    /// States planned.
    pub states: usize,
    /// States where the arms decide differently (another ball, pocket or kind of stroke).
    pub changed: usize,
    /// States where the arms aim the same pot with a different stroke (angle or impulse
    /// differing by more than 1e-9).
    pub stroke_changed: usize,
    /// States where at least one arm plans a pot.
    pub with_pot: usize,
    /// Mean of |V_a(S0) - V_b(S0)| over the states with finite values in both arms.
    pub mean_abs_value_diff: f64,
    /// Largest |V_a(S0) - V_b(S0)|.
    pub max_abs_value_diff: f64,
    /// Over the changed states, the mean of `E_b[b's choice] - E_b[a's choice]`: both
    /// decisions priced by arm b's model ([`Planner::evaluate`]), i.e. what arm b's
    /// opponent model gains over arm a's per changed decision *if b's model is the truth*
    /// (with b the human model: the study's opponent).
    pub mean_gain_when_changed: f64,
    /// Decisions per state (arm a, arm b).
    pub decisions: Vec<[PlanKind; 2]>,
}

impl DecisionChange {
    /// Share of the states where the arms decide differently.
    pub fn share(&self) -> f64 {
        if self.states == 0 { 0.0 } else { self.changed as f64 / self.states as f64 }
    }
}

/// Plans every state with arm `a` and arm `b` (sequential planners, parallel over states).
pub fn compare_arms<S: ShotSimulator + ?Sized>(
    sim: &S,
    reach: Option<&ReachMap>,
    a: &SearchConfig,
    b: &SearchConfig,
    states: &[Game],
) -> Result<DecisionChange> {
    let plans: Vec<Result<_>> = states
        .par_iter()
        .map(|game| {
            let pa = Planner::new(sim, SearchConfig { parallel: false, ..a.clone() }, reach)?.plan(game)?;
            let planner_b = Planner::new(sim, SearchConfig { parallel: false, ..b.clone() }, reach)?;
            let pb = planner_b.plan(game)?;
            let gain = if pa.kind != pb.kind { Some(planner_b.evaluate(game, &pb)? - planner_b.evaluate(game, &pa)?) } else { None };
            Ok((pa, pb, gain))
        })
        .collect();
    let mut out = DecisionChange::default();
    let (mut sum, mut n) = (0.0, 0usize);
    let (mut gsum, mut gn) = (0.0, 0usize);
    for r in plans {
        let (pa, pb, gain) = r?;
        if let Some(x) = gain
            && x.is_finite()
        {
            gsum += x;
            gn += 1;
        }
        out.states += 1;
        if pa.kind != pb.kind {
            out.changed += 1;
        } else if (pa.stroke.psi - pb.stroke.psi).abs() > 1e-9 || (pa.stroke.impulse - pb.stroke.impulse).abs() > 1e-9 {
            out.stroke_changed += 1;
        }
        if matches!(pa.kind, PlanKind::Pot { .. }) || matches!(pb.kind, PlanKind::Pot { .. }) {
            out.with_pot += 1;
        }
        if pa.value.is_finite() && pb.value.is_finite() {
            let d = (pa.value - pb.value).abs();
            sum += d;
            n += 1;
            out.max_abs_value_diff = out.max_abs_value_diff.max(d);
        }
        out.decisions.push([pa.kind, pb.kind]);
    }
    out.mean_abs_value_diff = if n > 0 { sum / n as f64 } else { 0.0 };
    out.mean_gain_when_changed = if gn > 0 { gsum / gn as f64 } else { 0.0 };
    Ok(out)
}

/// Fig. 4.6's random states (robot, solids, to move), the cue ball where `reach` (if any)
/// allows some direction; seeded per state as [`crate::depth_study::depth_decisions`] does.
pub fn fig46_states(g: &mimic_pool::TableGeometry, reach: Option<&ReachMap>, n: usize, seed: u64) -> Vec<Game> {
    (0..n)
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let table = crate::depth_study::random_state(g, &mut rng, |p| reach.is_none_or(|m| m.theta_r(p) > 0.0));
            let mut game = Game::in_progress(table, 0);
            game.group0 = Some(Group::Solids);
            game
        })
        .collect()
}

/// The states at which the robot (player 0, planner `robot`) is to move in `games` study
/// games against `human` (breaks excluded), every `every`-th one kept.
pub fn study_states<S: ShotSimulator + ?Sized>(
    sim: &S,
    reach: &ReachMap,
    robot: &SearchConfig,
    human: HumanPlayer,
    games: usize,
    every: usize,
    seed: u64,
) -> Result<Vec<Game>> {
    let m = Match::new(sim, [PlayerSpec::Robot(SearchConfig { parallel: false, ..robot.clone() }), PlayerSpec::Human(human)], Some(reach));
    let per_game: Vec<Result<Vec<Game>>> = (0..games)
        .into_par_iter()
        .map(|i| {
            let g = *sim.geometry();
            let mut game = Game::new(TableState::rack(&g), i % 2);
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let mut rec =
                GameRecord { winner: None, first: i % 2, shots: Vec::new(), choices: Vec::new(), planning_shots: 0, aborted: None };
            let mut kept = Vec::new();
            let mut k = 0usize;
            while game.winner.is_none() && rec.shots.len() < m.max_shots {
                if game.to_move == 0 && !game.is_break {
                    if k.is_multiple_of(every.max(1)) {
                        kept.push(game);
                    }
                    k += 1;
                }
                if let Err(e) = m.step(&mut game, &mut rng, &mut rec) {
                    match e {
                        mimic_strategy::StrategyError::Pool(_) => break,
                        e => return Err(e),
                    }
                }
            }
            Ok(kept)
        })
        .collect();
    let mut out = Vec::new();
    for v in per_game {
        out.extend(v?);
    }
    Ok(out)
}
