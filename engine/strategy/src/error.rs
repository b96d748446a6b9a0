//! Errors of the strategy crate.

use mimic_pool::PoolError;

/// Everything that can go wrong when judging, planning or fitting.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrategyError {
    /// The game already has a winner; no stroke may follow.
    #[error("the game is over (player {winner} won); no further stroke")]
    GameOver { winner: usize },
    /// A numeric parameter is NaN, infinite or outside its range.
    #[error("parameter `{name}` = {value} is invalid: expected {expected}")]
    InvalidParameter { name: &'static str, value: f64, expected: &'static str },
    /// The cue ball is off the table and must be placed (ball in hand) first.
    #[error("the cue ball is off the table: place it (ball in hand) before a stroke")]
    CueBallNotPlaced,
    /// A placement was asked for without ball in hand.
    #[error("player {player} has no ball in hand and may not move the cue ball")]
    NoBallInHand { player: usize },
    /// The cue-ball placement is off the table or overlaps a ball.
    #[error("cue ball placement ({x:.4}, {y:.4}) m is off the table or overlaps ball {ball:?}")]
    BadPlacement { x: f64, y: f64, ball: Option<u8> },
    /// A fitting routine got no data.
    #[error("no recorded strokes to fit `{what}`")]
    NoData { what: &'static str },
    /// A recorded choice names an option that does not exist.
    #[error("record {record}: chosen option {chosen} but only {options} options")]
    BadRecord { record: usize, chosen: usize, options: usize },
    /// The table simulator refused a shot.
    #[error("table simulator: {0}")]
    Pool(#[from] PoolError),
}

/// Result with [`StrategyError`].
pub type Result<T> = std::result::Result<T, StrategyError>;

/// Checks that `value` is finite and `lo <= value <= hi`.
pub(crate) fn check_range(name: &'static str, value: f64, lo: f64, hi: f64, expected: &'static str) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi { Ok(value) } else { Err(StrategyError::InvalidParameter { name, value, expected }) }
}
