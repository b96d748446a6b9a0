//! Pool game units (thesis ch. 4): `pool_referee` keeps the 8-ball game (rules, turns, ball
//! in hand) between a table unit and two players; `pool_strategist` is a player: the robot's
//! MAXPROB strategist or the modelled human (Sec. 4.6), which reads the game state and
//! outputs its stroke.
//!
//! One shot takes four communication steps (no direct feedthrough anywhere, so any order
//! works): referee `request` -> player `decision` + `stroke` -> referee `shoot` + stroke to the
//! table -> table `shot_count` + events -> referee judges and issues the next `request`.
//! Codes: groups 0 open / 1 solids / 2 stripes; fouls 0 none, 1 scratch, 2 no hit, 3 wrong
//! ball first, 4 no rail, 5 unreachable; pockets 0-5 as `mimic_pool::Pocket::ALL`.

mod player;
mod referee;

pub use player::{PLAYER_SUMMARY, build_player};
pub use referee::{REFEREE_SUMMARY, build_referee};

use mimic_cosim::ParamError;
use mimic_pool::{Ball, BallMotion, Pocket, TableState};
use mimic_strategy::{Foul, Group};

pub(crate) fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
    ParamError::Invalid { key: key.into(), value: value.to_string(), reason: reason.to_string() }
}

/// Group code of the interface.
pub(crate) fn group_code(g: Option<Group>) -> i64 {
    match g {
        None => 0,
        Some(Group::Solids) => 1,
        Some(Group::Stripes) => 2,
    }
}

pub(crate) fn group_of_code(c: i64) -> Option<Group> {
    match c {
        1 => Some(Group::Solids),
        2 => Some(Group::Stripes),
        _ => None,
    }
}

pub(crate) fn foul_code(f: Option<Foul>) -> i64 {
    match f {
        None => 0,
        Some(Foul::Scratch) => 1,
        Some(Foul::NoHit) => 2,
        Some(Foul::WrongBallFirst { .. }) => 3,
        Some(Foul::NoRail) => 4,
        Some(Foul::Unreachable) => 5,
    }
}

/// A resting table from 32 positions and an on-table mask (bit i = ball i).
pub(crate) fn table_from(positions: &[f64], on_table: i64) -> TableState {
    let mut balls = [Ball::at_rest([0.0, 0.0]); 16];
    for (i, b) in balls.iter_mut().enumerate() {
        let p = [positions[2 * i], positions[2 * i + 1]];
        *b = if on_table >> i & 1 == 1 {
            Ball::at_rest(p)
        } else {
            Ball { motion: BallMotion::Pocketed(Pocket::BottomLeft), ..Ball::at_rest(p) }
        };
    }
    TableState { balls }
}

/// Mask of the balls on the table.
pub(crate) fn on_table_mask(t: &TableState) -> i64 {
    t.balls.iter().enumerate().filter(|(_, b)| b.on_table()).fold(0, |m, (i, _)| m | 1 << i)
}

/// Registers `pool_referee` and `pool_strategist`.
pub fn register(r: &mut mimic_cosim::Registry) {
    r.register("pool_referee", REFEREE_SUMMARY, |_ctx, p| build_referee(p));
    r.register("pool_strategist", PLAYER_SUMMARY, |_ctx, p| build_player(p));
}

#[cfg(test)]
mod tests;
