//! Enumerating the direct shots a player can go for, with their difficulties.

use mimic_pool::{BallId, Pocket, TableGeometry};

use crate::constraints::ReachMap;
use crate::difficulty::{objective_difficulty, pocket_probability_aad, subjective_kappa};
use crate::geometry::{DirectShot, direct_shot, placements_for};
use crate::rules::{EIGHT, Game};

/// A direct shot with the numbers the players rank it by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    pub shot: DirectShot,
    /// Subjective difficulty kappa (Table 4.2, kappa_5).
    pub kappa: f64,
    /// Pocket probability (4.5) of the player taking it, from the geometric AAD.
    pub p_pocket: f64,
    /// Reward if it drops: 1 (R1) or w for the winning 8 (R2).
    pub reward: f64,
}

impl Candidate {
    /// Objective difficulty P_o(kappa).
    pub fn p_objective(&self) -> f64 {
        objective_difficulty(self.kappa)
    }
}

/// The human's impulse for a pot (the human model of Sec. 4.6, also the planner's human-model
/// opponent): enough for the object ball to reach the pocket comfortably,
/// `p = 0.12 + 0.07 (d1 + d2)` N s, capped to [0.12, 0.4].
pub fn human_impulse(c: &Candidate) -> f64 {
    (0.12 + 0.07 * (c.shot.d1 + c.shot.d2)).clamp(0.12, 0.4)
}

/// Every playable direct shot from cue position `cue` for the player to move, into `out`
/// (cleared first). With `reach`, only shots whose nominal direction the robot can execute.
pub fn direct_candidates(
    game: &Game,
    g: &TableGeometry,
    cue: [f64; 2],
    sigma_theta: f64,
    w: f64,
    reach: Option<&ReachMap>,
    out: &mut Vec<Candidate>,
) {
    out.clear();
    let mask = game.target_mask(game.to_move);
    for ball in 1..16u8 {
        if mask & (1 << ball) == 0 {
            continue;
        }
        for pocket in Pocket::ALL {
            let Some(shot) = direct_shot(&game.table, g, cue, ball, pocket) else { continue };
            if let Some(map) = reach
                && !map.reachable(cue, shot.theta_m)
            {
                continue;
            }
            out.push(Candidate {
                shot,
                kappa: subjective_kappa(shot.cut, shot.d1, shot.d2),
                p_pocket: pocket_probability_aad(shot.aad, sigma_theta),
                reward: if mask == EIGHT { w } else { 1.0 },
            });
        }
    }
}

/// Ball-in-hand placements: for each target and pocket, the free positions of
/// [`placements_for`], each with its best candidate by `score`. Returns (position, best
/// candidate) pairs sorted best first.
pub fn placement_candidates(
    game: &Game,
    g: &TableGeometry,
    sigma_theta: f64,
    w: f64,
    reach: Option<&ReachMap>,
    score: impl Fn(&Candidate) -> f64,
) -> Vec<([f64; 2], Candidate)> {
    let mask = game.target_mask(game.to_move);
    let mut table = game.table;
    let mut spots = Vec::new();
    for ball in 1..16u8 {
        if mask & (1 << ball) != 0 {
            for pocket in Pocket::ALL {
                placements_for(&table, g, ball, pocket, &mut spots);
            }
        }
    }
    let mut best = Vec::with_capacity(spots.len());
    let mut buf = Vec::new();
    for p in spots {
        table.balls[0] = mimic_pool::Ball::at_rest(p);
        let probe = Game { table, ..*game };
        direct_candidates(&probe, g, p, sigma_theta, w, reach, &mut buf);
        if let Some(c) = buf.iter().max_by(|a, b| score(a).total_cmp(&score(b))) {
            best.push((p, *c));
        }
    }
    best.sort_by(|a, b| score(&b.1).total_cmp(&score(&a.1)));
    best
}

/// The object ball nearest to `cue` among `mask` whose centre the cue ball can reach on a
/// straight line (a safety: a legal first hit, no pot intended).
pub fn nearest_clear_target(game: &Game, g: &TableGeometry, cue: [f64; 2]) -> Option<(BallId, f64)> {
    let mask = game.target_mask(game.to_move);
    let mut best: Option<(BallId, f64, f64)> = None;
    for ball in 1..16u8 {
        if mask & (1 << ball) == 0 {
            continue;
        }
        let p = game.table.balls[ball as usize].pos;
        let d = (p[0] - cue[0]).hypot(p[1] - cue[1]);
        if crate::geometry::path_clear(&game.table, g, cue, p, [0, ball]) && best.is_none_or(|b| d < b.2) {
            best = Some((ball, (p[1] - cue[1]).atan2(p[0] - cue[0]), d));
        }
    }
    best.map(|(b, th, _)| (b, th))
}
