//! The error type of demonstration processing (DTW, GMM/GMR).

/// Why demonstrations cannot be aligned or encoded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DemoError {
    /// No demonstrations given.
    #[error("no demonstrations given")]
    NoDemonstrations,
    /// The dimension `m` is zero.
    #[error("the dimension m must be at least 1")]
    ZeroDimension,
    /// A sequence without samples (or too few for the operation).
    #[error("{what} has {got} samples, needs at least {needed}")]
    TooShort { what: &'static str, got: usize, needed: usize },
    /// A buffer is not a whole number of `m`-vectors, or two demos disagree in `m`.
    #[error("{what} has length {got}, expected {expected}")]
    Length { what: &'static str, expected: usize, got: usize },
    /// A NaN or infinite value.
    #[error("{what}[{index}] is not finite")]
    NonFinite { what: &'static str, index: usize },
    /// Sample times must increase strictly.
    #[error("demonstration {demo}: time {index} does not exceed the one before")]
    NonIncreasingTime { demo: usize, index: usize },
    /// A parameter outside its domain.
    #[error("{what} = {value}: {reason}")]
    Parameter { what: &'static str, value: f64, reason: &'static str },
    /// EM produced a covariance that is not positive definite (regularize more).
    #[error("GMM component {component} lost positive definiteness (increase the regularization)")]
    Singular { component: usize },
}

/// `Result` with [`DemoError`].
pub type Result<T> = std::result::Result<T, DemoError>;

pub(crate) fn check_finite(what: &'static str, v: &[f64]) -> Result<()> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(DemoError::NonFinite { what, index }),
        None => Ok(()),
    }
}

/// Number of `m`-vectors in `v`; errors if `m == 0` or `v` is not a whole number of them.
pub(crate) fn rows(what: &'static str, v: &[f64], m: usize) -> Result<usize> {
    if m == 0 {
        return Err(DemoError::ZeroDimension);
    }
    if !v.len().is_multiple_of(m) {
        return Err(DemoError::Length { what, expected: (v.len() / m) * m, got: v.len() });
    }
    Ok(v.len() / m)
}
