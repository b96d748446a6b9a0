//! Playing a full game between two players on a table simulator, with execution noise.

use mimic_pool::{ShotSimulator, Stroke, TableGeometry};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::constraints::{ConstraintMode, ReachMap};
use crate::error::Result;
use crate::human::{ChoiceRecord, HumanPlayer};
use crate::normal::standard_sample;
use crate::rules::{Foul, Game, Verdict};
use crate::search::{Plan, Planner, SearchConfig};

/// A player of a match.
#[derive(Debug, Clone, PartialEq)]
pub enum PlayerSpec {
    /// The robot planner.
    Robot(SearchConfig),
    /// The modelled human.
    Human(HumanPlayer),
}

impl PlayerSpec {
    fn skill(&self) -> crate::skill::Skill {
        match self {
            PlayerSpec::Robot(c) => c.skill,
            PlayerSpec::Human(h) => h.skill,
        }
    }
}

/// One shot of a game.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShotRecord {
    pub player: usize,
    /// Planned stroke (None for an unreachable foul without a stroke).
    pub planned: Option<Stroke>,
    /// Executed stroke after noise.
    pub executed: Option<Stroke>,
    pub kind: Option<crate::search::PlanKind>,
    pub placed: bool,
    pub repositioned: bool,
    pub verdict: Verdict,
}

/// A finished (or abandoned) game.
#[derive(Debug, Clone, PartialEq)]
pub struct GameRecord {
    /// Winner, or None when `max_shots` ran out.
    pub winner: Option<usize>,
    pub first: usize,
    pub shots: Vec<ShotRecord>,
    /// Human choices (for gamma_h fits).
    pub choices: Vec<ChoiceRecord>,
    /// Simulator calls spent planning.
    pub planning_shots: usize,
    /// The game was abandoned because the simulator refused an executed stroke.
    pub aborted: Option<mimic_pool::PoolError>,
}

impl GameRecord {
    /// Fouls committed by `player`.
    pub fn fouls(&self, player: usize) -> usize {
        self.shots.iter().filter(|s| s.player == player && s.verdict.foul.is_some()).count()
    }
    /// Strokes of `player` that pocketed an own ball (or won).
    pub fn successful(&self, player: usize) -> usize {
        self.shots
            .iter()
            .filter(|s| s.player == player && (s.verdict.own_pocketed > 0 || s.verdict.winner.is_some_and(|w| w.0 == player)))
            .count()
    }
    /// Shots of `player`.
    pub fn strokes(&self, player: usize) -> usize {
        self.shots.iter().filter(|s| s.player == player).count()
    }
}

/// A match set-up: simulator, the two players and the robot's reach map.
pub struct Match<'a, S: ShotSimulator + ?Sized> {
    pub sim: &'a S,
    pub players: [PlayerSpec; 2],
    pub reach: Option<&'a ReachMap>,
    /// Break impulse, N s (about 6 m/s).
    pub break_impulse: f64,
    pub max_shots: usize,
}

impl<'a, S: ShotSimulator + ?Sized> Match<'a, S> {
    pub fn new(sim: &'a S, players: [PlayerSpec; 2], reach: Option<&'a ReachMap>) -> Self {
        Self { sim, players, reach, break_impulse: 1.0, max_shots: 150 }
    }

    /// Decides the stroke of the player to move.
    pub fn decide(&self, game: &Game) -> Result<(Plan, Option<ChoiceRecord>)> {
        match &self.players[game.to_move] {
            PlayerSpec::Robot(cfg) => Ok((Planner::new(self.sim, cfg.clone(), self.reach)?.plan(game)?, None)),
            PlayerSpec::Human(h) => h.decide(self.sim, game),
        }
    }

    /// Plays one shot (decision, constraints, noise, simulation, rules) and records it.
    pub fn step(&self, game: &mut Game, rng: &mut ChaCha8Rng, rec: &mut GameRecord) -> Result<()> {
        let g: TableGeometry = *self.sim.geometry();
        let player = game.to_move;
        if game.is_break {
            // The break: from near the head spot at the apex ball, with noise; a break the
            // simulator refuses (event budget) is re-tried with new noise, up to 5 times.
            let mut tries = 0;
            let (stroke, out) = loop {
                let cue = [0.25 * g.length, 0.5 * g.width + 0.05 * (standard_sample(rng)).clamp(-2.0, 2.0)];
                game.table.balls[0] = mimic_pool::Ball::at_rest(cue);
                let apex = game.table.balls[1].pos;
                let theta = (apex[1] - cue[1]).atan2(apex[0] - cue[0]) + 0.01 * standard_sample(rng);
                let stroke = Stroke::centre(self.break_impulse, theta);
                match self.sim.simulate(&game.table, &stroke) {
                    Ok(out) => break (stroke, out),
                    Err(e) if tries >= 4 => return Err(e.into()),
                    Err(_) => tries += 1,
                }
            };
            let verdict = game.apply(&g, &out)?;
            rec.shots.push(ShotRecord {
                player,
                planned: Some(stroke),
                executed: Some(stroke),
                kind: None,
                placed: false,
                repositioned: false,
                verdict,
            });
            return Ok(());
        }
        let (plan, choice) = self.decide(game)?;
        rec.planning_shots += plan.shots;
        if let Some(c) = choice {
            rec.choices.push(c);
        }
        let mode = match &self.players[player] {
            PlayerSpec::Robot(c) => c.constraints,
            PlayerSpec::Human(_) => ConstraintMode::None,
        };
        if plan.placed || plan.repositioned {
            if plan.placed {
                game.place_cue_ball(&g, plan.cue)?;
            } else {
                game.table.balls[0] = mimic_pool::Ball::at_rest(plan.cue);
            }
        }
        let reachable = !mode.enforced() || self.reach.is_some_and(|m| m.feasible(plan.cue, plan.stroke.psi, plan.stroke.impulse));
        if !reachable || plan.value == f64::NEG_INFINITY {
            let verdict = game.apply_unreachable()?;
            debug_assert_eq!(verdict.foul, Some(Foul::Unreachable));
            rec.shots.push(ShotRecord {
                player,
                planned: Some(plan.stroke),
                executed: None,
                kind: Some(plan.kind),
                placed: plan.placed,
                repositioned: plan.repositioned,
                verdict,
            });
            return Ok(());
        }
        let sk = self.players[player].skill();
        let mut executed = plan.stroke;
        executed.psi += plan.sigma_theta.unwrap_or(sk.sigma_theta) * standard_sample(rng);
        executed.impulse = (executed.impulse + sk.sigma_p * standard_sample(rng)).max(0.02);
        let out = self.sim.simulate(&game.table, &executed)?;
        let verdict = game.apply(&g, &out)?;
        rec.shots.push(ShotRecord {
            player,
            planned: Some(plan.stroke),
            executed: Some(executed),
            kind: Some(plan.kind),
            placed: plan.placed,
            repositioned: plan.repositioned,
            verdict,
        });
        Ok(())
    }

    /// Plays a game from the rack with `first` breaking; the noise is seeded by `seed`. A
    /// simulator error on an executed stroke abandons the game (`aborted`, no winner).
    pub fn play(&self, first: usize, seed: u64) -> Result<GameRecord> {
        let g = *self.sim.geometry();
        let mut game = Game::new(mimic_pool::TableState::rack(&g), first);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut rec = GameRecord { winner: None, first, shots: Vec::new(), choices: Vec::new(), planning_shots: 0, aborted: None };
        while game.winner.is_none() && rec.shots.len() < self.max_shots {
            match self.step(&mut game, &mut rng, &mut rec) {
                Ok(()) => {}
                Err(crate::StrategyError::Pool(e)) => {
                    rec.aborted = Some(e);
                    break;
                }
                Err(e) => return Err(e),
            }
        }
        rec.winner = game.winner.map(|w| w.0);
        Ok(rec)
    }
}
