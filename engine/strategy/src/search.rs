//! The MAXPROB MDP strategist (Sec. 4.5, "Pool-specific adaptation"): expectiminimax over
//! simulated strokes with a per-node optimisation of (mu_p, mu_theta), and the robot's model
//! of its opponent (Sec. 4.6).
//!
//! At the root (and, for depth 2, at the shooter's own follow-up node) the action space is
//! sampled around each candidate pot: angles on a grid over `[theta_l - eps, theta_u + eps]`
//! (eps = `eps_sigmas * sigma_theta`, the widening of the text), impulses at each impulse
//! level (optionally three-point Gauss-Hermite nodes `mu_p + {-sqrt 3, 0, sqrt 3} sigma_p`).
//! Each sample A_k is simulated; its action value is
//! `Q(S, A_k) = R1 + R2 (4.6, 4.7) + gamma V(S')` and the node value (4.8) is
//! `V(S) = max_{mu_p, mu_theta} sum_k Q_k f_n(A_k; mu, sigma) / sum_k f_n(A_k; mu, sigma)`
//! (the weighting by the execution noise f_n; normalised over the sampled window, which is
//! wide enough to hold the noise mass for the robot's sigma).
//!
//! **The opponent's turn** ([`Planner::opponent_turn_value`], the "min ... if opponent's
//! turn" of (4.8)) is a node at every depth >= 1, not a leaf: the opponent's stroke is
//! predicted by the opponent model, its outcome simulated over the opponent's stroke noise
//! (a three-point quadrature: the pocketing mass P at the nominal aim, the missing mass
//! (1 - P) / 2 at each side, at the mean miss angle `theta_m +- E[x | |x| > AAD]`), and each
//! outcome valued from the robot's side as
//! `-R_o - gamma_o L_o(S'')` when the opponent shoots again, `-R_o + gamma L_robot(S'')` when
//! the turn comes back (L: leaves, "the stroke with the highest success rate").
//! * [`OpponentModel::Rational`] (the robot without the human model, Sec. 4.6: "so far it is
//!   assumed that the stroke difficulty experienced by each player is described by the
//!   AAD"): a rational player with the skill of [`SearchConfig::opponent`] (Table 4.5's
//!   measured human sigma_p, sigma_theta) and the robot's own discount; it takes the pot that
//!   minimises the robot's value among its `inner_candidates` pots of highest AAD pocket
//!   probability (4.5), P = that pocket probability.
//! * [`OpponentModel::Human`] (Sec. 4.6): the human model of [`SearchConfig::human`], the
//!   same code as the simulated human ([`HumanPlayer::choose`]): its pot by subjective
//!   difficulty kappa and its gamma_h look-ahead, P = P_o(kappa), its own continuation
//!   discounted by gamma_h.
//!
//! **Safeties** are valued by what they leave the opponent: the nominal safety simulated,
//! `Q = R + gamma V(S')` with the opponent's turn node above; at depth >= 1 the robot plays
//! the better of its best pot and its best safety.
//!
//! Depth 0: the immediate R1 + R2. Depth 1: the robot's own follow-up is a leaf, the
//! opponent's turn the node above (its follow-ups leaves). Depth 2: the robot's own follow-up
//! is a sampled node (of depth 1, `inner_candidates` pots). Leaves use the geometric AAD (no
//! simulation) — the budget choice that lets the 2400-game study fit (docs/pool.md).

use std::sync::atomic::{AtomicUsize, Ordering};

use mimic_pool::{BallId, Pocket, ShotOutcome, ShotSimulator, Stroke, TableGeometry, TableState};
use rayon::prelude::*;

use crate::candidates::{Candidate, direct_candidates, human_impulse, nearest_clear_target, placement_candidates};
use crate::constraints::{ConstraintMode, ReachMap};
use crate::error::{Result, StrategyError, check_range};
use crate::geometry::direct_shot;
use crate::human::HumanPlayer;
use crate::normal::{density, upper_tail_mean};
use crate::rules::{Game, Verdict};
use crate::skill::Skill;

/// How the robot models the opponent at the opponent's turn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum OpponentModel {
    /// A rational opponent perceiving difficulty by the AAD (4.3): its pot by pocket
    /// probability (4.5) with [`SearchConfig::opponent`]'s skill, the robot's discount.
    Rational,
    /// The human model (Sec. 4.6): its pot by subjective kappa (with its gamma_h
    /// look-ahead), success P_o(kappa), its future discounted by gamma_h.
    Human,
}

/// Planner settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchConfig {
    /// Search depth n of (4.8): 0, 1 or 2.
    pub depth: u8,
    pub skill: Skill,
    /// The rational opponent's skill as the robot without the human model assumes it:
    /// sigma_p, sigma_theta of the opponent for (4.5), `gamma` its discount (the robot's own
    /// by default: a rational player plans like the robot).
    pub opponent: Skill,
    /// The robot's human model (used with [`OpponentModel::Human`]).
    pub human: HumanPlayer,
    pub opponent_model: OpponentModel,
    pub constraints: ConstraintMode,
    /// R2 weight w of (4.7).
    pub w: f64,
    /// Candidate pots sampled at the root.
    pub root_candidates: usize,
    /// Candidate pots sampled at an inner own node (depth 2) and pots the rational opponent
    /// weighs.
    pub inner_candidates: usize,
    /// Angle samples per candidate.
    pub theta_samples: usize,
    /// Window widening eps_theta in units of sigma_theta.
    pub eps_sigmas: f64,
    /// Impulse levels mu_p considered, N s.
    pub impulses: Vec<f64>,
    /// Three-point impulse quadrature (else one node per level).
    pub impulse_quadrature: bool,
    /// Ball-in-hand placements searched.
    pub placements: usize,
    /// Evaluate the samples of a node in parallel (rayon).
    pub parallel: bool,
}

impl SearchConfig {
    /// The robot of Table 4.5 at `depth` against the Table 4.5 human: the rational model
    /// assumes the human's measured sigma_p, sigma_theta ([`Skill::HUMAN`]) with the robot's
    /// discount; the human model is [`HumanPlayer::default`].
    pub fn robot(depth: u8, opponent_model: OpponentModel, constraints: ConstraintMode) -> Self {
        Self {
            depth,
            skill: Skill::ROBOT,
            opponent: Skill { gamma: Skill::ROBOT.gamma, ..Skill::HUMAN },
            human: HumanPlayer::default(),
            opponent_model,
            constraints,
            w: 8.0,
            root_candidates: 3,
            inner_candidates: 2,
            theta_samples: 5,
            eps_sigmas: 2.0,
            impulses: vec![0.17, 0.3],
            impulse_quadrature: false,
            placements: 2,
            parallel: true,
        }
    }

    /// Checks every number.
    pub fn validated(&self) -> Result<&Self> {
        self.skill.validated()?;
        self.opponent.validated()?;
        self.human.skill.validated()?;
        check_range("depth", self.depth as f64, 0.0, 2.0, "0, 1 or 2")?;
        check_range("w", self.w, 0.0, 1e6, "a non-negative R2 weight")?;
        check_range("root_candidates", self.root_candidates as f64, 1.0, 64.0, "1..64")?;
        check_range("inner_candidates", self.inner_candidates as f64, 1.0, 64.0, "1..64")?;
        check_range("theta_samples", self.theta_samples as f64, 1.0, 201.0, "1..201")?;
        check_range("eps_sigmas", self.eps_sigmas, 0.0, 10.0, "0..10")?;
        check_range("human.lookahead", self.human.lookahead as f64, 1.0, 64.0, "1..64")?;
        if self.impulses.is_empty() {
            return Err(StrategyError::InvalidParameter { name: "impulses", value: 0.0, expected: "at least one impulse level" });
        }
        for &p in &self.impulses {
            check_range("impulses", p, 1e-3, 10.0, "impulse levels in (0, 10] N s")?;
        }
        Ok(self)
    }
}

/// What the planner decided.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum PlanKind {
    /// A pot of `target` into `pocket`.
    Pot { target: BallId, pocket: Pocket },
    /// No pot chosen: a full hit on a legal ball.
    Safety { target: BallId },
    /// Nothing legal could be found: hit towards the nearest legal ball anyway (a foul is
    /// the rule's answer), or, under constraints, no reachable direction at all.
    NoLegalShot,
}

/// The planner's answer for the player to move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    pub kind: PlanKind,
    /// The planned (mean) stroke (mu_p, mu_theta).
    pub stroke: Stroke,
    /// Cue-ball position the stroke is for (a placement, a repositioned or the current one).
    pub cue: [f64; 2],
    /// The cue ball is placed (ball in hand).
    pub placed: bool,
    /// The cue ball was moved slightly so the robot can reach (with repositioning).
    pub repositioned: bool,
    /// Planner value V(S0) of (4.8).
    pub value: f64,
    /// Simulator calls spent.
    pub shots: usize,
    /// Angular execution noise of this stroke when the player's model fixes it per stroke
    /// (the human model: the P_o(kappa) equivalent), else `None` (the player's sigma_theta).
    pub sigma_theta: Option<f64>,
}

/// Planner over a table simulator `S`.
pub struct Planner<'a, S: ShotSimulator + ?Sized> {
    pub sim: &'a S,
    pub cfg: SearchConfig,
    /// Reach map of the robot (needed when `cfg.constraints` is enforced).
    pub reach: Option<&'a ReachMap>,
    /// Simulator calls so far (all threads).
    sims: AtomicUsize,
}

/// One sampled action.
#[derive(Clone, Copy)]
struct Sample {
    theta: f64,
    level: usize,
    /// Quadrature weight of the impulse node.
    wp: f64,
    p: f64,
}

impl<'a, S: ShotSimulator + ?Sized> Planner<'a, S> {
    pub fn new(sim: &'a S, cfg: SearchConfig, reach: Option<&'a ReachMap>) -> Result<Self> {
        cfg.validated()?;
        if cfg.constraints.enforced() && reach.is_none() {
            return Err(StrategyError::InvalidParameter {
                name: "reach",
                value: 0.0,
                expected: "a reach map when constraints are enforced",
            });
        }
        Ok(Self { sim, cfg, reach, sims: AtomicUsize::new(0) })
    }

    fn g(&self) -> &TableGeometry {
        self.sim.geometry()
    }

    /// Simulator calls spent by this planner so far.
    pub fn simulations(&self) -> usize {
        self.sims.load(Ordering::Relaxed)
    }

    fn simulate(&self, table: &TableState, stroke: &Stroke) -> mimic_pool::Result<ShotOutcome> {
        self.sims.fetch_add(1, Ordering::Relaxed);
        self.sim.simulate(table, stroke)
    }

    /// The reach map for the stroke about to be played: the robot at the table knows what it
    /// can reach now, in every constrained mode.
    fn planning_reach(&self) -> Option<&ReachMap> {
        if self.cfg.constraints.enforced() { self.reach } else { None }
    }

    /// The reach map for planning ahead: none under `FakeRepositioning` (the "fake" model
    /// ignores the constraints for the follow-up strokes).
    fn lookahead_reach(&self) -> Option<&ReachMap> {
        if self.cfg.constraints.planner_knows() { self.reach } else { None }
    }

    /// Decides the stroke for the player to move in `game`.
    pub fn plan(&self, game: &Game) -> Result<Plan> {
        let start = self.simulations();
        let mut p = self.plan_inner(game)?;
        p.shots = self.simulations() - start;
        Ok(p)
    }

    fn plan_inner(&self, game: &Game) -> Result<Plan> {
        if let Some((winner, _)) = game.winner {
            return Err(StrategyError::GameOver { winner });
        }
        if game.ball_in_hand {
            return self.plan_ball_in_hand(game);
        }
        game.check_playable()?;
        let cue = game.table.balls[0].pos;
        let mut pot = self.root(game, cue, self.cfg.depth, self.cfg.root_candidates, self.planning_reach(), self.cfg.parallel)?;
        if pot.is_none() && self.cfg.constraints == ConstraintMode::WithRepositioning {
            pot = self.reposition(game, cue)?;
        }
        if let Some(p) = pot
            && self.cfg.depth == 0
        {
            return Ok(p);
        }
        let safe = self.safety(game, cue)?;
        Ok(match pot {
            Some(p) if p.value >= safe.value => p,
            _ => safe,
        })
    }

    fn plan_ball_in_hand(&self, game: &Game) -> Result<Plan> {
        let g = *self.g();
        let reach = self.planning_reach();
        let spots = placement_candidates(game, &g, self.cfg.skill.sigma_theta, self.cfg.w, reach, |c| c.p_pocket * c.reward);
        let mut best: Option<Plan> = None;
        for (pos, _) in spots.into_iter().take(self.cfg.placements) {
            let mut probe = *game;
            probe.place_cue_ball(&g, pos)?;
            if let Some(mut p) = self.root(&probe, pos, self.cfg.depth, self.cfg.root_candidates, reach, self.cfg.parallel)? {
                p.placed = true;
                if best.is_none_or(|b| p.value > b.value) {
                    best = Some(p);
                }
            }
        }
        if let Some(p) = best {
            return Ok(p);
        }
        // Nothing pottable from any placement: keep a free spot (the current one, the head
        // spot or the first free ring position) and play safe.
        let mut probe = *game;
        let spot = free_spot(game, &g, reach);
        probe.place_cue_ball(&g, spot)?;
        let mut p = self.safety(&probe, spot)?;
        p.placed = true;
        Ok(p)
    }

    /// With repositioning: the nearest cue position (within the model's radius) from which
    /// the best unconstrained pot is reachable, then the root search from there.
    fn reposition(&self, game: &Game, cue: [f64; 2]) -> Result<Option<Plan>> {
        let Some(map) = self.reach else { return Ok(None) };
        let g = *self.g();
        let mut cands = Vec::new();
        direct_candidates(game, &g, cue, self.cfg.skill.sigma_theta, self.cfg.w, None, &mut cands);
        cands.sort_by(|a, b| (b.p_pocket * b.reward).total_cmp(&(a.p_pocket * a.reward)));
        for c in cands.iter().take(2) {
            let mut table = game.table;
            let found = map.reposition(
                cue,
                |p| {
                    table.balls[0] = mimic_pool::Ball::at_rest(p);
                    direct_shot(&table, &g, p, c.shot.target, c.shot.pocket).map(|s| s.theta_m)
                },
                |p| crate::geometry::placement_free(&game.table, &g, p).is_ok(),
            );
            if let Some((pos, _)) = found {
                let mut moved = *game;
                moved.table.balls[0] = mimic_pool::Ball::at_rest(pos);
                if let Some(mut p) = self.root(&moved, pos, self.cfg.depth, self.cfg.root_candidates, Some(map), self.cfg.parallel)? {
                    p.repositioned = true;
                    return Ok(Some(p));
                }
            }
        }
        Ok(None)
    }

    /// A safety: a full hit on the nearest legal ball the cue ball reaches on a straight
    /// line, at each impulse level the robot can execute (with repositioning, from the
    /// nearest cue position within the radius that makes it executable), valued at depth >= 1
    /// by what it leaves: the expectation over the robot's angular noise of `R + gamma V(S')`,
    /// V(S') the opponent's turn node (or the robot's leaf if a ball dropped and it shoots
    /// again). Else the rule's
    /// answer: no legal shot.
    pub fn safety(&self, game: &Game, cue: [f64; 2]) -> Result<Plan> {
        let g = *self.g();
        let reach = self.planning_reach();
        let feasible = |c: [f64; 2], th: f64, p: f64| reach.is_none_or(|m| m.feasible(c, th, p));
        let mut best: Option<Plan> = None;
        if let Some((target, theta)) = nearest_clear_target(game, &g, cue) {
            let mut from = Some((cue, theta, false));
            if !self.cfg.impulses.iter().any(|&p| feasible(cue, theta, p))
                && self.cfg.constraints == ConstraintMode::WithRepositioning
                && let Some(map) = self.reach
            {
                let p_min = self.cfg.impulses.iter().copied().fold(f64::INFINITY, f64::min);
                from = map
                    .reposition(
                        cue,
                        |p| {
                            let mut t = game.table;
                            t.balls[0] = mimic_pool::Ball::at_rest(p);
                            let o = game.table.balls[target as usize].pos;
                            crate::geometry::path_clear(&t, &g, p, o, [0, target]).then(|| (o[1] - p[1]).atan2(o[0] - p[0]))
                        },
                        |p| crate::geometry::placement_free(&game.table, &g, p).is_ok(),
                    )
                    .filter(|&(p, th)| map.feasible(p, th, p_min))
                    .map(|(p, th)| (p, th, true));
            }
            if let Some((c, th, moved)) = from {
                let mut state = *game;
                state.table.balls[0] = mimic_pool::Ball::at_rest(c);
                for &p in &self.cfg.impulses {
                    if !feasible(c, th, p) {
                        continue;
                    }
                    let stroke = Stroke::centre(p, th);
                    let value = if self.cfg.depth == 0 { 0.0 } else { self.noisy_stroke_value(&state, &stroke)? };
                    if best.is_none_or(|b| value > b.value) {
                        best = Some(Plan {
                            kind: PlanKind::Safety { target },
                            stroke,
                            cue: c,
                            placed: false,
                            repositioned: moved,
                            value,
                            shots: 0,
                            sigma_theta: None,
                        });
                    }
                }
            }
        }
        if let Some(b) = best
            && b.value > f64::NEG_INFINITY
        {
            return Ok(b);
        }
        // Any executable direction towards a legal ball's centre (it may be blocked).
        let impulse = self.cfg.impulses.iter().copied().fold(f64::INFINITY, f64::min);
        let mask = game.target_mask(game.to_move);
        for b in 1..16u8 {
            if mask & (1 << b) != 0 {
                let p = game.table.balls[b as usize].pos;
                let theta = (p[1] - cue[1]).atan2(p[0] - cue[0]);
                if feasible(cue, theta, impulse) {
                    return Ok(Plan {
                        kind: PlanKind::NoLegalShot,
                        stroke: Stroke::centre(impulse, theta),
                        cue,
                        placed: false,
                        repositioned: false,
                        value: 0.0,
                        shots: 0,
                        sigma_theta: None,
                    });
                }
            }
        }
        Ok(Plan {
            kind: PlanKind::NoLegalShot,
            stroke: Stroke::centre(impulse, 0.0),
            cue,
            placed: false,
            repositioned: false,
            value: f64::NEG_INFINITY,
            shots: 0,
            sigma_theta: None,
        })
    }

    /// The value of playing `plan` (from [`Planner::plan`], possibly another planner's) in
    /// `game` under *this* planner's model: the expectation over the robot's angular noise
    /// (three-point Gauss-Hermite) of `R + gamma V(S')`, V(S') this planner's opponent turn
    /// node or own leaf (depth-1 semantics at any depth); -inf for a stroke nothing can
    /// execute. Used to price a decision change between two opponent models.
    pub fn evaluate(&self, game: &Game, plan: &Plan) -> Result<f64> {
        if plan.value == f64::NEG_INFINITY {
            return Ok(f64::NEG_INFINITY);
        }
        let mut state = *game;
        if plan.placed {
            state.place_cue_ball(self.g(), plan.cue)?;
        } else if plan.repositioned {
            state.table.balls[0] = mimic_pool::Ball::at_rest(plan.cue);
        }
        state.ball_in_hand = false;
        self.noisy_stroke_value(&state, &plan.stroke)
    }

    /// The expected `R + gamma V(S')` of a stroke of the robot over its angular noise: the
    /// three-point Gauss-Hermite rule (`mu +- sqrt 3 sigma_theta` with weight 1/6 each, `mu`
    /// with 2/3); -inf when the simulator refuses every node.
    fn noisy_stroke_value(&self, state: &Game, stroke: &Stroke) -> Result<f64> {
        let st = self.cfg.skill.sigma_theta;
        let (mut num, mut den) = (0.0, 0.0);
        for (z, w) in [(0.0, 2.0 / 3.0), (-1.732_050_807_568_877_2, 1.0 / 6.0), (1.732_050_807_568_877_2, 1.0 / 6.0)] {
            if let Some(q) = self.stroke_value(state, &Stroke::centre(stroke.impulse, stroke.psi + z * st))? {
                num += w * q;
                den += w;
            }
        }
        Ok(if den > 0.0 { num / den } else { f64::NEG_INFINITY })
    }

    /// `R + gamma V(S')` of one stroke of the robot from `state`, simulated once (`None`
    /// when the simulator refuses it).
    fn stroke_value(&self, state: &Game, stroke: &Stroke) -> Result<Option<f64>> {
        let g = *self.g();
        let Ok(out) = self.simulate(&state.table, stroke) else { return Ok(None) };
        let mut next = *state;
        let v = next.apply(&g, &out)?;
        let mut q = v.reward(self.cfg.w);
        if next.winner.is_none() {
            q += self.cfg.skill.gamma
                * if next.to_move == state.to_move { self.own_value(&next, 0, false)? } else { self.opponent_turn_value(&next)? };
        }
        Ok(Some(q))
    }

    /// The sampled, optimised root (or inner own) node: best plan over the top `k` pots.
    fn root(&self, game: &Game, cue: [f64; 2], depth: u8, k: usize, reach: Option<&ReachMap>, parallel: bool) -> Result<Option<Plan>> {
        let g = *self.g();
        let mut cands = Vec::new();
        direct_candidates(game, &g, cue, self.cfg.skill.sigma_theta, self.cfg.w, reach, &mut cands);
        if cands.is_empty() {
            return Ok(None);
        }
        cands.sort_by(|a, b| (b.p_pocket * b.reward).total_cmp(&(a.p_pocket * a.reward)));
        cands.truncate(k);
        let mut best: Option<Plan> = None;
        for c in &cands {
            let p = self.optimise(game, cue, c, depth, reach, parallel)?;
            if best.is_none_or(|b| p.value > b.value) {
                best = Some(p);
            }
        }
        Ok(best)
    }

    /// The sampled actions around candidate `c` for a player of skill `sk` with impulse
    /// levels `levels`: `theta_samples` angles over `[theta_l - eps, theta_u + eps]` times
    /// the levels (times the impulse quadrature nodes).
    fn samples(&self, c: &Candidate, sk: Skill, levels: &[f64]) -> Vec<Sample> {
        let eps = self.cfg.eps_sigmas * sk.sigma_theta;
        let (lo, hi) = (c.shot.theta_l() - eps, c.shot.theta_u() + eps);
        let n = self.cfg.theta_samples;
        let nodes: &[(f64, f64)] = if self.cfg.impulse_quadrature && sk.sigma_p > 0.0 {
            &[(-1.732_050_807_568_877_2, 1.0 / 6.0), (0.0, 2.0 / 3.0), (1.732_050_807_568_877_2, 1.0 / 6.0)]
        } else {
            &[(0.0, 1.0)]
        };
        let mut out = Vec::with_capacity(n * levels.len() * nodes.len());
        for i in 0..n {
            let theta = if n == 1 { c.shot.theta_m } else { lo + (hi - lo) * i as f64 / (n - 1) as f64 };
            for (level, &mu_p) in levels.iter().enumerate() {
                for &(z, wp) in nodes {
                    out.push(Sample { theta, level, wp, p: (mu_p + z * sk.sigma_p).max(0.02) });
                }
            }
        }
        out
    }

    /// Per-node optimisation of (mu_p, mu_theta) for candidate `c`.
    fn optimise(&self, game: &Game, cue: [f64; 2], c: &Candidate, depth: u8, reach: Option<&ReachMap>, parallel: bool) -> Result<Plan> {
        let samples = self.samples(c, self.cfg.skill, &self.cfg.impulses);
        let eval = |s: &Sample| -> Result<Option<f64>> { self.action_value(game, s, depth) };
        let q: Vec<Result<Option<f64>>> =
            if parallel { samples.par_iter().map(eval).collect() } else { samples.iter().map(eval).collect() };
        let mut qv = Vec::with_capacity(q.len());
        for r in q {
            qv.push(r?);
        }
        // mu_theta candidates: the sampled angles inside [theta_l, theta_u] and theta_m.
        let mut mus: Vec<f64> =
            samples.iter().map(|s| s.theta).filter(|t| *t >= c.shot.theta_l() - 1e-12 && *t <= c.shot.theta_u() + 1e-12).collect();
        mus.push(c.shot.theta_m);
        mus.dedup();
        let levels = &self.cfg.impulses;
        let allowed = |mu: f64, level: usize| reach.is_none_or(|m| m.feasible(cue, mu, levels[level]));
        let mut best = best_weighted(&samples, &qv, levels.len(), &mus, self.cfg.skill.sigma_theta, allowed).unwrap_or((
            f64::NEG_INFINITY,
            c.shot.theta_m,
            0,
        ));
        if !best.0.is_finite() {
            // Every sample failed to simulate (or nothing is executable): the nominal
            // stroke at the first executable level, value -inf unless it can be played.
            let level = (0..levels.len()).find(|&l| allowed(c.shot.theta_m, l));
            best = match level {
                Some(l) => (0.0, c.shot.theta_m, l),
                None => (f64::NEG_INFINITY, c.shot.theta_m, 0),
            };
        }
        Ok(Plan {
            kind: PlanKind::Pot { target: c.shot.target, pocket: c.shot.pocket },
            stroke: Stroke::centre(levels[best.2], best.1),
            cue,
            placed: false,
            repositioned: false,
            value: best.0,
            shots: samples.len(),
            sigma_theta: None,
        })
    }

    /// Q(S, A) = R + gamma V(S') for one sampled action; `None` when the simulator refuses.
    fn action_value(&self, game: &Game, s: &Sample, depth: u8) -> Result<Option<f64>> {
        let g = *self.g();
        let Ok(out) = self.simulate(&game.table, &Stroke::centre(s.p, s.theta)) else { return Ok(None) };
        let mut next = *game;
        let v = next.apply(&g, &out)?;
        let mut q = v.reward(self.cfg.w);
        if depth == 0 || next.winner.is_some() {
            return Ok(Some(q));
        }
        let gamma = self.cfg.skill.gamma;
        if next.to_move == game.to_move {
            q += gamma * self.own_value(&next, depth - 1, false)?;
        } else {
            q += gamma * self.opponent_turn_value(&next)?;
        }
        Ok(Some(q))
    }

    /// The shooter's value of a follow-up state: a sampled node at depth >= 1, else the
    /// leaf "stroke with the highest success rate".
    fn own_value(&self, game: &Game, depth: u8, parallel: bool) -> Result<f64> {
        let reach = self.lookahead_reach();
        if depth >= 1 && !game.ball_in_hand {
            let cue = game.table.balls[0].pos;
            return Ok(self.root(game, cue, depth, self.cfg.inner_candidates, reach, parallel)?.map_or(0.0, |p| p.value));
        }
        Ok(self.robot_leaf(game))
    }

    /// The robot's leaf: its best pocket probability times the reward, under the look-ahead
    /// constraints.
    fn robot_leaf(&self, game: &Game) -> f64 {
        leaf(game, self.g(), self.cfg.skill.sigma_theta, self.cfg.w, self.lookahead_reach(), |c| c.p_pocket * c.reward)
            .map_or(0.0, |c| c.p_pocket * c.reward)
    }

    /// The opponent's leaf, from its side: the success rate of its stroke as the model has it
    /// times the reward (human: P_o(kappa) of its kappa-best pot; rational: the AAD pocket
    /// probability of its best).
    fn opponent_leaf(&self, game: &Game) -> f64 {
        match self.cfg.opponent_model {
            OpponentModel::Rational => leaf(game, self.g(), self.cfg.opponent.sigma_theta, self.cfg.w, None, |c| c.p_pocket * c.reward)
                .map_or(0.0, |c| c.p_pocket * c.reward),
            OpponentModel::Human => leaf(game, self.g(), self.cfg.human.skill.sigma_theta, self.cfg.w, None, |c| c.kappa)
                .map_or(0.0, |c| c.p_objective() * c.reward),
        }
    }

    /// U(S): the robot's value of a state `game` in which the opponent is to move (the
    /// opponent's node of (4.8), "min ... if opponent's turn"; see the module doc). The
    /// opponent's stroke comes from the model; its outcome is a three-point quadrature of
    /// its angular noise (mass P at the nominal aim, (1 - P) / 2 at `theta_m +- E[x | |x| >
    /// AAD]`), each point simulated and valued
    /// `-R_o - gamma_o L_o(S'')` (it shoots again) or `-R_o + gamma L_robot(S'')` (the turn
    /// returns). The rational opponent takes the minimum over its top pots; with no pot it
    /// is worth 0 (it plays safe).
    pub fn opponent_turn_value(&self, game: &Game) -> Result<f64> {
        if game.winner.is_some() {
            return Ok(0.0);
        }
        let g = *self.g();
        match self.cfg.opponent_model {
            OpponentModel::Human => {
                let h = self.cfg.human;
                let (state, _) = h.place(&g, game)?;
                let Some(ch) = h.choose(self.sim, &state)? else { return Ok(0.0) };
                self.sims.fetch_add(ch.shots, Ordering::Relaxed);
                self.opponent_branches(&state, &ch.candidate, ch.stroke.impulse, ch.p_o, ch.sigma_theta, ch.nominal, h.skill.gamma)
            }
            OpponentModel::Rational => {
                let st = self.cfg.opponent;
                let score = |c: &Candidate| c.p_pocket * c.reward;
                let mut state = *game;
                if game.ball_in_hand || !game.table.balls[0].on_table() {
                    let Some(spot) = placement_candidates(game, &g, st.sigma_theta, self.cfg.w, None, score).first().map(|x| x.0) else {
                        return Ok(0.0);
                    };
                    state.ball_in_hand = true;
                    state.place_cue_ball(&g, spot)?;
                }
                let mut cands = Vec::new();
                direct_candidates(&state, &g, state.table.balls[0].pos, st.sigma_theta, self.cfg.w, None, &mut cands);
                cands.sort_by(|a, b| score(b).total_cmp(&score(a)));
                cands.truncate(self.cfg.inner_candidates);
                let mut best: Option<f64> = None;
                for c in &cands {
                    let u = self.opponent_branches(&state, c, human_impulse(c), c.p_pocket, st.sigma_theta, None, st.gamma)?;
                    best = Some(best.map_or(u, |b: f64| b.min(u)));
                }
                Ok(best.unwrap_or(0.0))
            }
        }
    }

    /// The three-point quadrature of the opponent's stroke at `c` (see
    /// [`Self::opponent_turn_value`]); `nominal`: the already simulated nominal outcome.
    #[allow(clippy::too_many_arguments)]
    fn opponent_branches(
        &self,
        state: &Game,
        c: &Candidate,
        impulse: f64,
        p: f64,
        sigma: f64,
        nominal: Option<(Game, Verdict)>,
        gamma_o: f64,
    ) -> Result<f64> {
        let g = *self.g();
        let p = p.clamp(0.0, 1.0);
        let miss = upper_tail_mean(c.shot.aad, sigma.max(1e-9));
        let nodes = [(c.shot.theta_m, p), (c.shot.theta_m - miss, 0.5 * (1.0 - p)), (c.shot.theta_m + miss, 0.5 * (1.0 - p))];
        let (mut num, mut den) = (0.0, 0.0);
        for (k, &(theta, w)) in nodes.iter().enumerate() {
            if w <= 1e-12 {
                continue;
            }
            let outcome = match (k, nominal) {
                (0, Some(n)) => Some(n),
                _ => match self.simulate(&state.table, &Stroke::centre(impulse, theta)) {
                    Ok(out) => {
                        let mut next = *state;
                        let v = next.apply(&g, &out)?;
                        Some((next, v))
                    }
                    Err(_) => None,
                },
            };
            let Some((next, v)) = outcome else { continue };
            let mut q = -v.reward(self.cfg.w);
            if next.winner.is_none() {
                if next.to_move == state.to_move {
                    q -= gamma_o * self.opponent_leaf(&next);
                } else {
                    q += self.cfg.skill.gamma * self.robot_leaf(&next);
                }
            }
            num += w * q;
            den += w;
        }
        Ok(if den > 0.0 { num / den } else { 0.0 })
    }
}

/// Node value (4.8) over sampled actions: the largest noise-weighted mean
/// `sum_k Q_k f_n(A_k) / sum_k f_n(A_k)` over the impulse levels `0..levels` and the aim
/// directions `mus` for which `allowed(mu, level)` (f_n: the normal density of the angle
/// with `sigma_theta`, times the impulse node weight; refused samples (`None`) are left out).
/// Returns (value, mu_theta, level), or `None` when no (mu, level) has a valued sample.
fn best_weighted(
    samples: &[Sample],
    qv: &[Option<f64>],
    levels: usize,
    mus: &[f64],
    sigma_theta: f64,
    allowed: impl Fn(f64, usize) -> bool,
) -> Option<(f64, f64, usize)> {
    let mut best: Option<(f64, f64, usize)> = None;
    for level in 0..levels {
        for &mu_t in mus {
            if !allowed(mu_t, level) {
                continue;
            }
            let (mut num, mut den) = (0.0, 0.0);
            for (s, q) in samples.iter().zip(qv) {
                let Some(q) = q else { continue };
                if s.level != level {
                    continue;
                }
                let w = s.wp
                    * if sigma_theta > 0.0 {
                        density(s.theta, mu_t, sigma_theta)
                    } else if (s.theta - mu_t).abs() < 1e-12 {
                        1.0
                    } else {
                        0.0
                    };
                num += w * q;
                den += w;
            }
            if den > 0.0 && best.is_none_or(|b| num / den > b.0) {
                best = Some((num / den, mu_t, level));
            }
        }
    }
    best
}

/// The best candidate by `score` for the player to move (placing the cue ball on ball in
/// hand), from the geometric difficulty.
pub fn leaf(
    game: &Game,
    g: &TableGeometry,
    sigma_theta: f64,
    w: f64,
    reach: Option<&ReachMap>,
    score: impl Fn(&Candidate) -> f64 + Copy,
) -> Option<Candidate> {
    if game.ball_in_hand || !game.table.balls[0].on_table() {
        return placement_candidates(game, g, sigma_theta, w, reach, score).first().map(|x| x.1);
    }
    let mut cands = Vec::new();
    direct_candidates(game, g, game.table.balls[0].pos, sigma_theta, w, reach, &mut cands);
    cands.into_iter().max_by(|a, b| score(a).total_cmp(&score(b)))
}

/// A free cue-ball spot for a placement with nothing to pot: the head spot or, if taken, the
/// first free point on rings around it (reachable under `reach` when possible).
pub fn free_spot(game: &Game, g: &TableGeometry, reach: Option<&ReachMap>) -> [f64; 2] {
    let head = [0.25 * g.length, 0.5 * g.width];
    let mut fallback = None;
    for i in 0..60 {
        let r = 0.03 * i as f64;
        let n = if i == 0 { 1 } else { 12 + 2 * i };
        for k in 0..n {
            let a = k as f64 * std::f64::consts::TAU / n as f64;
            let p = [head[0] + r * a.cos(), head[1] + r * a.sin() * 0.5];
            if crate::geometry::placement_free(&game.table, g, p).is_ok() {
                if reach.is_none_or(|m| m.theta_r(p) > 0.0) {
                    return p;
                }
                fallback.get_or_insert(p);
            }
        }
    }
    fallback.unwrap_or(head)
}
