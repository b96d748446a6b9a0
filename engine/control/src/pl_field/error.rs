//! The error type of the piecewise-linear vector field.

/// Why a PL field cannot be built or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlError {
    /// Fewer than two sampling points (no segment).
    #[error("a PL field needs at least 2 sampling points, got {0}")]
    TooFewPoints(usize),
    /// The dimension `m` is zero.
    #[error("the dimension m must be at least 1")]
    ZeroDimension,
    /// A buffer has the wrong length.
    #[error("{what} has length {got}, expected {expected}")]
    Length { what: &'static str, expected: usize, got: usize },
    /// A NaN or infinite value.
    #[error("{what}[{index}] is not finite")]
    NonFinite { what: &'static str, index: usize },
    /// Two subsequent sampling points coincide: the segment has no direction.
    #[error("segment {index} (points {index} and {next}) has zero length", next = index + 1)]
    DegenerateSegment { index: usize },
    /// Sampling times must increase strictly, or the parallel velocity (3.26) is undefined.
    #[error("time {index} ({t1}) does not exceed time {prev} ({t0})", prev = index - 1)]
    NonIncreasingTime { index: usize, t0: f64, t1: f64 },
    /// A strength kappa_i must be positive and finite.
    #[error("kappa[{index}] = {value} must be > 0")]
    Strength { index: usize, value: f64 },
    /// The intersection angle of two segments violates (3.29), `gamma_i < pi/2`.
    #[error("segments {index} and {next} meet at {degrees:.1} deg; the blending needs < 90 deg (3.29)", next = index + 1)]
    SharpTurn { index: usize, degrees: f64 },
    /// A scalar parameter outside its domain.
    #[error("{what} = {value}: {reason}")]
    Parameter { what: &'static str, value: f64, reason: &'static str },
}

/// `Result` with [`PlError`].
pub type Result<T> = std::result::Result<T, PlError>;

pub(crate) fn check_len(what: &'static str, got: usize, expected: usize) -> Result<()> {
    if got == expected { Ok(()) } else { Err(PlError::Length { what, expected, got }) }
}

pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(PlError::NonFinite { what, index }),
        None => Ok(()),
    }
}
