//! Errors of the pool crate.

/// Everything that can go wrong when setting up or simulating a shot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PoolError {
    /// A stroke parameter is NaN or infinite.
    #[error("stroke parameter `{name}` is not finite ({value})")]
    NonFiniteStroke { name: &'static str, value: f64 },
    /// The stroke impulse is zero or negative: nothing would move.
    #[error("stroke impulse must be positive, got {0} N s")]
    NonPositiveImpulse(f64),
    /// The cue tip would miss the ball (offset beyond the ball radius).
    #[error("cue offset ({alpha}, {beta}) lies outside the ball")]
    MissCue { alpha: f64, beta: f64 },
    /// Two balls on the table overlap.
    #[error("balls {a} and {b} overlap by {depth:.3e} m")]
    Overlap { a: u8, b: u8, depth: f64 },
    /// A ball lies outside the playing surface.
    #[error("ball {ball} at ({x:.4}, {y:.4}) m is off the table")]
    OffTable { ball: u8, x: f64, y: f64 },
    /// A ball state holds NaN or infinite numbers.
    #[error("ball {ball} has a non-finite state")]
    NonFiniteState { ball: u8 },
    /// The cue ball is pocketed (it must be placed before a stroke).
    #[error("the cue ball is not on the table")]
    CueBallPocketed,
    /// A stroke parameter is finite but outside the range the model covers.
    #[error("stroke parameter `{name}` = {value} is outside [{min}, {max}]")]
    StrokeOutOfRange { name: &'static str, value: f64, min: f64, max: f64 },
    /// A physics coefficient is NaN, infinite or outside its physical range.
    #[error("physics parameter `{name}` has the invalid value {value}")]
    InvalidParameter { name: &'static str, value: f64 },
    /// The simulation did not come to rest within its event budget.
    #[error("shot did not settle within {0} events")]
    EventBudget(usize),
}

/// Result with [`PoolError`].
pub type Result<T> = std::result::Result<T, PoolError>;
