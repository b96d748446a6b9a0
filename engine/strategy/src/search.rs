//! The MAXPROB MDP strategist (Sec. 4.5, "Pool-specific adaptation"): expectiminimax over
//! simulated strokes with a per-node optimisation of (mu_p, mu_theta).
//!
//! At the root (and, for depth 2, at the shooter's own follow-up node) the action space is
//! sampled around each candidate pot: angles on a grid over `[theta_l - eps, theta_u + eps]`
//! (eps = `eps_sigmas * sigma_theta`, the widening of the text), impulses as three-point
//! Gauss-Hermite nodes `mu_p + {-sqrt 3, 0, sqrt 3} sigma_p` around each impulse level. Each
//! sample A_k is simulated; its action value is
//! `Q(S, A_k) = R1 + R2 (4.6, 4.7) + gamma V(S')` and the node value (4.8) is
//! `V(S) = max_{mu_p, mu_theta} sum_k Q_k f_n(A_k; mu, sigma) / sum_k f_n(A_k; mu, sigma)`
//! (the weighting by the execution noise f_n; normalised over the sampled window, which is
//! wide enough to hold the noise mass for the robot's sigma). At the opponent's node the
//! value is subtracted: the opponent's best (rational model) or the stroke the human model
//! predicts. Depth 1: the opponent's node is a leaf (its pot rated with its pocket
//! probability). Depth 2 searches it: robot -> opponent -> robot, the opponent's strokes
//! sampled and simulated with its own skill, its follow-ups (its own next stroke or the
//! robot's) as leaves ([`Planner::opponent_node_value`]). Leaf nodes take "the stroke with
//! the highest success rate", from the geometric AAD (no simulation) — the budget choice
//! that lets the 2400-game study fit (docs/pool.md).

use mimic_pool::{BallId, Pocket, ShotSimulator, Stroke, TableGeometry};
use rayon::prelude::*;

use crate::candidates::{Candidate, direct_candidates, nearest_clear_target, placement_candidates};
use crate::constraints::{ConstraintMode, ReachMap};
use crate::error::{Result, StrategyError, check_range};
use crate::geometry::direct_shot;
use crate::normal::density;
use crate::rules::Game;
use crate::skill::Skill;

/// How the robot models the opponent at opponent nodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum OpponentModel {
    /// A rational opponent: the pot with the highest pocket probability (AAD).
    Rational,
    /// The human model (Sec. 4.6): the pot with the largest subjective kappa.
    Human,
}

/// Planner settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SearchConfig {
    /// Search depth n of (4.8): 0, 1 or 2.
    pub depth: u8,
    pub skill: Skill,
    /// The opponent's skill as the planner believes it.
    pub opponent: Skill,
    pub opponent_model: OpponentModel,
    pub constraints: ConstraintMode,
    /// R2 weight w of (4.7).
    pub w: f64,
    /// Candidate pots sampled at the root.
    pub root_candidates: usize,
    /// Candidate pots sampled at an inner own node (depth 2).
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
    /// The robot of Table 4.5 at `depth` against the Table 4.5 human.
    pub fn robot(depth: u8, opponent_model: OpponentModel, constraints: ConstraintMode) -> Self {
        Self {
            depth,
            skill: Skill::ROBOT,
            opponent: Skill::HUMAN,
            opponent_model,
            constraints,
            w: 8.0,
            root_candidates: 3,
            inner_candidates: 2,
            theta_samples: 7,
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
        check_range("depth", self.depth as f64, 0.0, 2.0, "0, 1 or 2")?;
        check_range("w", self.w, 0.0, 1e6, "a non-negative R2 weight")?;
        check_range("root_candidates", self.root_candidates as f64, 1.0, 64.0, "1..64")?;
        check_range("theta_samples", self.theta_samples as f64, 1.0, 201.0, "1..201")?;
        check_range("eps_sigmas", self.eps_sigmas, 0.0, 10.0, "0..10")?;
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
    /// No pot found: a full hit on the nearest legal ball.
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
}

/// Planner over a table simulator `S`.
pub struct Planner<'a, S: ShotSimulator + ?Sized> {
    pub sim: &'a S,
    pub cfg: SearchConfig,
    /// Reach map of the robot (needed when `cfg.constraints` is enforced).
    pub reach: Option<&'a ReachMap>,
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
        Ok(Self { sim, cfg, reach })
    }

    fn g(&self) -> &TableGeometry {
        self.sim.geometry()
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
        if let Some((winner, _)) = game.winner {
            return Err(StrategyError::GameOver { winner });
        }
        if game.ball_in_hand {
            return self.plan_ball_in_hand(game);
        }
        game.check_playable()?;
        let cue = game.table.balls[0].pos;
        if let Some(p) = self.root(game, cue, self.cfg.depth, self.cfg.root_candidates, self.planning_reach())? {
            return Ok(p);
        }
        if self.cfg.constraints == ConstraintMode::WithRepositioning
            && let Some(p) = self.reposition(game, cue)?
        {
            return Ok(p);
        }
        self.safety(game, cue)
    }

    fn plan_ball_in_hand(&self, game: &Game) -> Result<Plan> {
        let g = *self.g();
        let reach = self.planning_reach();
        let spots = placement_candidates(game, &g, self.cfg.skill.sigma_theta, self.cfg.w, reach, |c| c.p_pocket * c.reward);
        let mut best: Option<Plan> = None;
        for (pos, _) in spots.into_iter().take(self.cfg.placements) {
            let mut probe = *game;
            probe.place_cue_ball(&g, pos)?;
            if let Some(mut p) = self.root(&probe, pos, self.cfg.depth, self.cfg.root_candidates, reach)? {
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
                if let Some(mut p) = self.root(&moved, pos, self.cfg.depth, self.cfg.root_candidates, Some(map))? {
                    p.repositioned = true;
                    return Ok(Some(p));
                }
            }
        }
        Ok(None)
    }

    /// A full hit on the nearest legal ball (reachable under the planner's model), else the
    /// rule's answer: no legal shot.
    fn safety(&self, game: &Game, cue: [f64; 2]) -> Result<Plan> {
        let reach = self.planning_reach();
        let impulse = self.cfg.impulses.iter().copied().fold(0.0, f64::max);
        if let Some((target, theta)) = nearest_clear_target(game, self.g(), cue)
            && reach.is_none_or(|m| m.reachable(cue, theta))
        {
            return Ok(Plan {
                kind: PlanKind::Safety { target },
                stroke: Stroke::centre(impulse, theta),
                cue,
                placed: false,
                repositioned: false,
                value: 0.0,
                shots: 0,
            });
        }
        // Any reachable direction towards a legal ball's centre (it may be blocked).
        let mask = game.target_mask(game.to_move);
        for b in 1..16u8 {
            if mask & (1 << b) != 0 {
                let p = game.table.balls[b as usize].pos;
                let theta = (p[1] - cue[1]).atan2(p[0] - cue[0]);
                if reach.is_none_or(|m| m.reachable(cue, theta)) {
                    return Ok(Plan {
                        kind: PlanKind::NoLegalShot,
                        stroke: Stroke::centre(impulse, theta),
                        cue,
                        placed: false,
                        repositioned: false,
                        value: 0.0,
                        shots: 0,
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
        })
    }

    /// The sampled, optimised root (or inner own) node: best plan over the top `k` pots.
    fn root(&self, game: &Game, cue: [f64; 2], depth: u8, k: usize, reach: Option<&ReachMap>) -> Result<Option<Plan>> {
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
            let p = self.optimise(game, cue, c, depth, reach)?;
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
    fn optimise(&self, game: &Game, cue: [f64; 2], c: &Candidate, depth: u8, reach: Option<&ReachMap>) -> Result<Plan> {
        let samples = self.samples(c, self.cfg.skill, &self.cfg.impulses);
        let eval = |s: &Sample| -> Result<Option<f64>> { self.action_value(game, s, depth) };
        let q: Vec<Result<Option<f64>>> =
            if self.cfg.parallel { samples.par_iter().map(eval).collect() } else { samples.iter().map(eval).collect() };
        let mut qv = Vec::with_capacity(q.len());
        for r in q {
            qv.push(r?);
        }
        // mu_theta candidates: the sampled angles inside [theta_l, theta_u] and theta_m.
        let mut mus: Vec<f64> =
            samples.iter().map(|s| s.theta).filter(|t| *t >= c.shot.theta_l() - 1e-12 && *t <= c.shot.theta_u() + 1e-12).collect();
        mus.push(c.shot.theta_m);
        mus.dedup();
        mus.retain(|&mu_t| reach.is_none_or(|m| m.reachable(cue, mu_t)));
        let mut best = best_weighted(&samples, &qv, self.cfg.impulses.len(), &mus, self.cfg.skill.sigma_theta).unwrap_or((
            f64::NEG_INFINITY,
            c.shot.theta_m,
            0,
        ));
        let shots = samples.len();
        if !best.0.is_finite() {
            // Every sample failed to simulate: fall back to the nominal stroke, value 0.
            best = (0.0, c.shot.theta_m, 0);
        }
        Ok(Plan {
            kind: PlanKind::Pot { target: c.shot.target, pocket: c.shot.pocket },
            stroke: Stroke::centre(self.cfg.impulses[best.2], best.1),
            cue,
            placed: false,
            repositioned: false,
            value: best.0,
            shots,
        })
    }

    /// Q(S, A) = R + gamma V(S') for one sampled action; `None` when the simulator refuses.
    fn action_value(&self, game: &Game, s: &Sample, depth: u8) -> Result<Option<f64>> {
        let g = *self.g();
        let Ok(out) = self.sim.simulate(&game.table, &Stroke::centre(s.p, s.theta)) else { return Ok(None) };
        let mut next = *game;
        let v = next.apply(&g, &out)?;
        let mut q = v.reward(self.cfg.w);
        if depth == 0 || next.winner.is_some() {
            return Ok(Some(q));
        }
        let gamma = self.cfg.skill.gamma;
        if next.to_move == game.to_move {
            q += gamma * self.own_value(&next, depth - 1)?;
        } else {
            q -= gamma * self.opponent_node_value(&next, depth - 1)?;
        }
        Ok(Some(q))
    }

    /// The shooter's value of a follow-up state: a sampled node at depth >= 1, else the
    /// leaf "stroke with the highest success rate".
    fn own_value(&self, game: &Game, depth: u8) -> Result<f64> {
        let reach = self.lookahead_reach();
        if depth >= 1 && !game.ball_in_hand {
            let cue = game.table.balls[0].pos;
            let inner = Planner { sim: self.sim, cfg: SearchConfig { parallel: false, ..self.cfg.clone() }, reach: self.reach };
            return Ok(inner.root(game, cue, depth, self.cfg.inner_candidates, reach)?.map_or(0.0, |p| p.value));
        }
        Ok(leaf(game, self.g(), self.cfg.skill.sigma_theta, self.cfg.w, reach, |c| c.p_pocket * c.reward)
            .map_or(0.0, |c| c.p_pocket * c.reward))
    }

    /// The opponent's value (from its side: its rewards count positive) of the state `game`
    /// it is to move in, as the planner models it, with `depth` further levels below it.
    ///
    /// * `depth == 0`: a leaf, [`Self::opponent_value`] (its pot by the model, rated with its
    ///   pocket probability).
    /// * `depth >= 1` (the planner's depth 2: robot -> opponent -> robot): a searched node.
    ///   The opponent's strokes are sampled around its candidate pots with *its* skill
    ///   (`cfg.opponent`: the window widened by `eps_sigmas` of its sigma_theta, weighted by
    ///   its noise), each sample simulated and valued
    ///   `Q_o = R_o + gamma (V_o(S'') if it shoots again, else -V_robot(S''))` with both
    ///   follow-ups as leaves (the robot's leaf under its look-ahead constraints). The
    ///   rational opponent maximises over its top `inner_candidates` pots and over
    ///   `(mu_p, mu_theta)` as the robot does at its own nodes; the human model's opponent
    ///   plays the pot with the largest kappa, aimed at the ghost ball with the human's
    ///   impulse rule ([`crate::candidates::human_impulse`]), so its node value is that stroke's
    ///   noise-weighted mean. Ball in hand: the opponent places the cue ball where the leaf
    ///   model would (its best placement) and is searched from there.
    pub fn opponent_node_value(&self, game: &Game, depth: u8) -> Result<f64> {
        if depth == 0 || game.winner.is_some() {
            return Ok(self.opponent_value(game));
        }
        let g = *self.g();
        let st = self.cfg.opponent;
        let human = self.cfg.opponent_model == OpponentModel::Human;
        let score = move |c: &Candidate| if human { c.kappa } else { c.p_pocket * c.reward };
        let mut state = *game;
        if game.ball_in_hand || !game.table.balls[0].on_table() {
            let Some(spot) = placement_candidates(game, &g, st.sigma_theta, self.cfg.w, None, score).first().map(|x| x.0) else {
                return Ok(0.0);
            };
            state.ball_in_hand = true; // a dropped cue ball is always ball in hand
            state.place_cue_ball(&g, spot)?;
        }
        let cue = state.table.balls[0].pos;
        let mut cands = Vec::new();
        direct_candidates(&state, &g, cue, st.sigma_theta, self.cfg.w, None, &mut cands);
        cands.sort_by(|a, b| score(b).total_cmp(&score(a)));
        cands.truncate(if human { 1 } else { self.cfg.inner_candidates.max(1) });
        let mut best: Option<f64> = None;
        for c in &cands {
            let levels = if human { vec![crate::candidates::human_impulse(c)] } else { self.cfg.impulses.clone() };
            let samples = self.samples(c, st, &levels);
            let mut qv = Vec::with_capacity(samples.len());
            for smp in &samples {
                qv.push(self.opponent_action_value(&state, smp)?);
            }
            let mus: Vec<f64> = if human {
                vec![c.shot.theta_m]
            } else {
                let mut m: Vec<f64> =
                    samples.iter().map(|s| s.theta).filter(|t| *t >= c.shot.theta_l() - 1e-12 && *t <= c.shot.theta_u() + 1e-12).collect();
                m.push(c.shot.theta_m);
                m.dedup();
                m
            };
            if let Some((v, _, _)) = best_weighted(&samples, &qv, levels.len(), &mus, st.sigma_theta) {
                best = Some(best.map_or(v, |b: f64| b.max(v)));
            }
        }
        Ok(best.unwrap_or(0.0))
    }

    /// `Q_o` of one sampled opponent stroke (see [`Self::opponent_node_value`]); `None` when
    /// the simulator refuses it.
    fn opponent_action_value(&self, state: &Game, s: &Sample) -> Result<Option<f64>> {
        let g = *self.g();
        let Ok(out) = self.sim.simulate(&state.table, &Stroke::centre(s.p, s.theta)) else { return Ok(None) };
        let mut next = *state;
        let v = next.apply(&g, &out)?;
        let mut q = v.reward(self.cfg.w);
        if next.winner.is_some() {
            return Ok(Some(q));
        }
        let gamma = self.cfg.skill.gamma;
        if next.to_move == state.to_move {
            q += gamma * self.opponent_value(&next);
        } else {
            q -= gamma * self.own_value(&next, 0)?;
        }
        Ok(Some(q))
    }

    /// The opponent's value of the state it is to move in, as the planner models it.
    fn opponent_value(&self, game: &Game) -> f64 {
        let st = self.cfg.opponent.sigma_theta;
        let pick = match self.cfg.opponent_model {
            OpponentModel::Rational => leaf(game, self.g(), st, self.cfg.w, None, |c| c.p_pocket * c.reward),
            OpponentModel::Human => leaf(game, self.g(), st, self.cfg.w, None, |c| c.kappa),
        };
        pick.map_or(0.0, |c| c.p_pocket * c.reward)
    }
}

/// Node value (4.8) over sampled actions: the largest noise-weighted mean
/// `sum_k Q_k f_n(A_k) / sum_k f_n(A_k)` over the impulse levels `0..levels` and the aim
/// directions `mus` (f_n: the normal density of the angle with `sigma_theta`, times the
/// impulse node weight; refused samples (`None`) are left out). Returns (value, mu_theta,
/// level), or `None` when no (mu, level) has a valued sample.
fn best_weighted(samples: &[Sample], qv: &[Option<f64>], levels: usize, mus: &[f64], sigma_theta: f64) -> Option<(f64, f64, usize)> {
    let mut best: Option<(f64, f64, usize)> = None;
    for level in 0..levels {
        for &mu_t in mus {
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
