//! The one error type of the crate and its `Result` alias.
//!
//! Every fallible entry point validates its input up front, so a comparison never panics
//! and never returns NaN: a bad path is rejected with a variant that names the culprit
//! (which point, which coordinate, which depth) and what was expected instead.

use thiserror::Error;

/// Everything that can go wrong in `mimic-classify`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClassifyError {
    /// The flat row-major buffer does not hold a whole number of points.
    #[error("path buffer of {len} values is not a whole number of {dim}-dimensional points (expected a multiple of {dim})")]
    ShapeMismatch { len: usize, dim: usize },

    /// The point dimension is too small for the measure.
    #[error("path dimension {dim} is too small: expected at least {min}")]
    DimensionTooSmall { dim: usize, min: usize },

    /// The path has fewer points than the measure needs.
    #[error("path has {n_points} points: expected at least {needed}")]
    TooFewPoints { n_points: usize, needed: usize },

    /// A coordinate is NaN or infinite.
    #[error("coordinate {coord} of point {point} is {value}: expected a finite number")]
    NonFinite { point: usize, coord: usize, value: f64 },

    /// All points coincide, so no shape (and no scale to normalize by) exists.
    #[error("all {n_points} points coincide: expected a path with non-zero spatial extent")]
    ZeroExtent { n_points: usize },

    /// Two paths or trees of different dimension were compared.
    #[error("cannot compare a {left}-dimensional path with a {right}-dimensional one: expected equal dimensions")]
    DimensionMismatch { left: usize, right: usize },

    /// Two curvature trees built with different basis methods were compared.
    #[error("cannot compare a tree built with the {left:?} method with one built with the {right:?} method: expected the same method")]
    MethodMismatch { left: crate::BasisMethod, right: crate::BasisMethod },

    /// A depth outside the valid range was requested.
    #[error("depth {depth} is out of range: expected 1..={max}")]
    InvalidDepth { depth: usize, max: usize },

    /// A deserialized curvature tree is internally inconsistent.
    #[error("stored curvature tree is corrupt: {reason}: expected a tree written by CurvatureTree::build")]
    CorruptTree { reason: &'static str },

    /// Two inputs that must have matching lengths do not.
    #[error("{what} has length {len}: expected {expected}")]
    LengthMismatch { what: &'static str, len: usize, expected: usize },

    /// An index is out of range.
    #[error("{what} index {index} is out of range: expected < {len}")]
    IndexOutOfRange { what: &'static str, index: usize, len: usize },

    /// A scalar parameter is outside its valid range.
    #[error("parameter `{name}` = {value} is out of range: expected {expected}")]
    InvalidParameter { name: &'static str, value: f64, expected: &'static str },
}

/// `Result` with [`ClassifyError`].
pub type Result<T> = std::result::Result<T, ClassifyError>;
