//! 8-ball rules (WPA-style, as the thesis' games): open table and group assignment, legal
//! shots, fouls, ball in hand, the 8 ball, and the game state machine.
//!
//! Simplifications, stated: ball in hand is anywhere on the table (also after a break
//! scratch); the break is legal unless the cue ball is pocketed, and the table stays open
//! after it; an 8 ball pocketed on the break is re-spotted; no call-shot (any legally
//! pocketed own ball continues the turn); three consecutive fouls do not lose.

use mimic_pool::{Ball, BallId, ShotOutcome, TableGeometry, TableState, tidy_rest_state};

use crate::error::{Result, StrategyError};
use crate::geometry::placement_free;

/// The two groups of object balls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Group {
    /// Balls 1-7.
    Solids,
    /// Balls 9-15.
    Stripes,
}

impl Group {
    /// Group of an object ball (`None` for the cue ball and the 8).
    pub fn of(ball: BallId) -> Option<Group> {
        match ball {
            1..=7 => Some(Group::Solids),
            9..=15 => Some(Group::Stripes),
            _ => None,
        }
    }
    /// The other group.
    pub fn other(self) -> Group {
        match self {
            Group::Solids => Group::Stripes,
            Group::Stripes => Group::Solids,
        }
    }
    /// Bit mask of the group's balls (bit i = ball i).
    pub fn mask(self) -> u16 {
        match self {
            Group::Solids => 0b0000_0000_1111_1110,
            Group::Stripes => 0b1111_1110_0000_0000,
        }
    }
}

/// Bit of the 8 ball.
pub const EIGHT: u16 = 1 << 8;
/// Every object ball except the 8 (the open-table targets).
pub const OPEN: u16 = 0b1111_1110_1111_1110;

/// A foul: the turn passes and the opponent gets ball in hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Foul {
    /// The cue ball was pocketed.
    Scratch,
    /// The cue ball touched no object ball.
    NoHit,
    /// The first ball touched was not one of the player's targets.
    WrongBallFirst { hit: BallId },
    /// No ball was pocketed and no ball touched a cushion after the first contact.
    NoRail,
    /// The robot could not reach the stroke (kinematic constraints, Sec. 4.7).
    Unreachable,
}

/// How the game ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum WinReason {
    /// The winner legally pocketed the 8 after clearing the group.
    EightPocketed,
    /// The loser pocketed the 8 early or with a foul.
    EightLost,
}

/// The judgement of one shot, from the shooter's point of view.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Verdict {
    /// Shooter (0 or 1).
    pub shooter: usize,
    pub foul: Option<Foul>,
    /// Object balls of the shooter's group pocketed (after a group assignment, of the new group).
    pub own_pocketed: u8,
    /// Object balls of the opponent's group pocketed.
    pub opp_pocketed: u8,
    /// The shooter shoots again.
    pub continues: bool,
    /// The game ended with this shot.
    pub winner: Option<(usize, WinReason)>,
    /// Groups fixed by this shot (shooter's group).
    pub assigned: Option<Group>,
}

impl Verdict {
    /// Reward R1 (4.6) + R2 (4.7) of the shot for the shooter: +1 per own ball, -1 per
    /// opponent ball, +w / -w when the shooter wins / loses.
    pub fn reward(&self, w: f64) -> f64 {
        let mut r = self.own_pocketed as f64 - self.opp_pocketed as f64;
        if let Some((winner, _)) = self.winner {
            r += if winner == self.shooter { w } else { -w };
        }
        r
    }
}

/// The state of an 8-ball game between players 0 and 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Game {
    pub table: TableState,
    /// Player to shoot next.
    pub to_move: usize,
    /// Group of player 0 once assigned (player 1 has the other).
    pub group0: Option<Group>,
    /// The player to move may place the cue ball anywhere first.
    pub ball_in_hand: bool,
    /// The next shot is the break.
    pub is_break: bool,
    pub winner: Option<(usize, WinReason)>,
    /// Shots played so far (fouls without a shot included).
    pub shots: u32,
}

impl Game {
    /// A game on `table` (usually a rack) with `first` to break.
    pub fn new(table: TableState, first: usize) -> Self {
        Self { table, to_move: first & 1, group0: None, ball_in_hand: false, is_break: true, winner: None, shots: 0 }
    }

    /// A game in the middle: open table, no break, `to_move` shoots.
    pub fn in_progress(table: TableState, to_move: usize) -> Self {
        Self { is_break: false, ..Self::new(table, to_move) }
    }

    /// Group of `player`, if assigned.
    pub fn group(&self, player: usize) -> Option<Group> {
        self.group0.map(|g| if player == 0 { g } else { g.other() })
    }

    /// Object balls still on the table, as a mask.
    pub fn on_table_mask(&self) -> u16 {
        let mut m = 0u16;
        for (i, b) in self.table.balls.iter().enumerate().skip(1) {
            if b.on_table() {
                m |= 1 << i;
            }
        }
        m
    }

    /// Balls `player` may legally hit first (and pocket), as a mask: open table: every object
    /// ball but the 8; assigned: the own group left on the table, or the 8 once it is cleared.
    pub fn target_mask(&self, player: usize) -> u16 {
        let on = self.on_table_mask();
        match self.group(player) {
            None => on & OPEN,
            Some(g) => {
                let own = on & g.mask();
                if own == 0 { on & EIGHT } else { own }
            }
        }
    }

    /// Errors when the game is over or the cue ball must be placed first.
    pub fn check_playable(&self) -> Result<()> {
        if let Some((winner, _)) = self.winner {
            return Err(StrategyError::GameOver { winner });
        }
        if !self.table.balls[0].on_table() {
            return Err(StrategyError::CueBallNotPlaced);
        }
        Ok(())
    }

    /// Ball in hand: puts the cue ball at `pos`.
    pub fn place_cue_ball(&mut self, g: &TableGeometry, pos: [f64; 2]) -> Result<()> {
        if let Some((winner, _)) = self.winner {
            return Err(StrategyError::GameOver { winner });
        }
        if !self.ball_in_hand {
            return Err(StrategyError::NoBallInHand { player: self.to_move });
        }
        placement_free(&self.table, g, pos).map_err(|ball| StrategyError::BadPlacement { x: pos[0], y: pos[1], ball })?;
        self.table.balls[0] = Ball::at_rest(pos);
        Ok(())
    }

    /// Judges `outcome` as a shot of the player to move, without changing the game.
    pub fn judge(&self, outcome: &ShotOutcome) -> Verdict {
        let shooter = self.to_move;
        let targets = self.target_mask(shooter);
        let scratch = !outcome.final_state.balls[0].on_table();
        let first = outcome.first_hit();
        let mut pocketed_mask = 0u16;
        let mut first_pocketed_group = None;
        for (ball, _) in outcome.pocketed() {
            if ball != 0 {
                pocketed_mask |= 1 << ball;
                if first_pocketed_group.is_none() {
                    first_pocketed_group = Group::of(ball);
                }
            }
        }
        let eight_down = pocketed_mask & EIGHT != 0;
        let mut v = Verdict { shooter, foul: None, own_pocketed: 0, opp_pocketed: 0, continues: false, winner: None, assigned: None };

        if self.is_break {
            if scratch {
                v.foul = Some(Foul::Scratch);
            }
            v.continues = v.foul.is_none() && (pocketed_mask & OPEN) != 0;
            return v; // table stays open; an 8 on the break is re-spotted in `apply`
        }

        v.foul = if scratch {
            Some(Foul::Scratch)
        } else {
            match first {
                None => Some(Foul::NoHit),
                Some(b) if targets & (1 << b) == 0 => Some(Foul::WrongBallFirst { hit: b }),
                Some(_) if pocketed_mask == 0 && !outcome.rail_after_contact() => Some(Foul::NoRail),
                Some(_) => None,
            }
        };
        // Group: the shooter's current one, or the one this legal shot assigns.
        let group = match self.group(shooter) {
            Some(g) => Some(g),
            None if v.foul.is_none() => {
                v.assigned = first_pocketed_group;
                first_pocketed_group
            }
            None => None,
        };
        if let Some(g) = group {
            v.own_pocketed = (pocketed_mask & g.mask()).count_ones() as u8;
            v.opp_pocketed = (pocketed_mask & g.other().mask()).count_ones() as u8;
        }
        if eight_down {
            let legal_eight = v.foul.is_none() && targets == EIGHT;
            v.winner = Some(if legal_eight { (shooter, WinReason::EightPocketed) } else { (1 - shooter, WinReason::EightLost) });
        }
        v.continues = v.winner.is_none() && v.foul.is_none() && (group.is_none() && pocketed_mask != 0 || v.own_pocketed > 0);
        v
    }

    /// Applies `outcome` as the shot of the player to move; returns its verdict.
    pub fn apply(&mut self, g: &TableGeometry, outcome: &ShotOutcome) -> Result<Verdict> {
        self.check_playable()?;
        let v = self.judge(outcome);
        self.table = outcome.final_state;
        tidy_rest_state(g, &mut self.table);
        if self.is_break && !self.table.balls[8].on_table() {
            self.respot_eight(g);
        }
        self.finish(v);
        Ok(v)
    }

    /// A foul without a stroke (the robot cannot reach): the turn passes with ball in hand.
    pub fn apply_unreachable(&mut self) -> Result<Verdict> {
        if let Some((winner, _)) = self.winner {
            return Err(StrategyError::GameOver { winner });
        }
        let v = Verdict {
            shooter: self.to_move,
            foul: Some(Foul::Unreachable),
            own_pocketed: 0,
            opp_pocketed: 0,
            continues: false,
            winner: None,
            assigned: None,
        };
        self.finish(v);
        Ok(v)
    }

    fn finish(&mut self, v: Verdict) {
        self.shots += 1;
        self.is_break = false;
        if let Some(grp) = v.assigned {
            self.group0 = Some(if v.shooter == 0 { grp } else { grp.other() });
        }
        self.winner = v.winner;
        if !v.continues {
            self.to_move = 1 - v.shooter;
        }
        self.ball_in_hand = v.foul.is_some() || !self.table.balls[0].on_table();
    }

    /// Puts the 8 back on the foot spot, or the nearest free point behind it on the long axis.
    fn respot_eight(&mut self, g: &TableGeometry) {
        let y = 0.5 * g.width;
        let mut x = 0.75 * g.length;
        while x < g.length - g.ball_radius {
            let free = self
                .table
                .balls
                .iter()
                .enumerate()
                .all(|(i, b)| i == 8 || !b.on_table() || ((b.pos[0] - x).hypot(b.pos[1] - y) >= 2.0 * g.ball_radius + 1e-6));
            if free {
                break;
            }
            x += 0.25 * g.ball_radius;
        }
        self.table.balls[8] = Ball::at_rest([x, y]);
    }
}

#[cfg(test)]
mod tests;
