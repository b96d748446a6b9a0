//! The crate's one error type.

/// Everything that can go wrong in `mimic-control`.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// Kinematics failed (wrong `q` length, unknown site, ...).
    #[error(transparent)]
    Kin(#[from] mimic_kin::KinError),
    /// A vector or matrix has the wrong size.
    #[error("{what} has size {got}, expected {expected}")]
    Dimension { what: &'static str, expected: String, got: String },
    /// A NaN or infinite value where a finite one is required.
    #[error("{0} is not finite")]
    NonFinite(&'static str),
    /// A matrix that must be positive definite is not (e.g. `R` singular, no damping).
    #[error("{0} is not positive definite")]
    NotPositiveDefinite(&'static str),
    /// A parameter outside its domain.
    #[error("invalid parameter: {0}")]
    Parameter(String),
    /// The distance mesh of a distance-mesh task refused its input (boxed: the mesh error
    /// is large, and `ControlError` travels in every `Result` of the crate).
    #[error("distance-mesh task")]
    Mesh(#[source] Box<mimic_mesh::MeshError>),
    /// An iteration did not converge.
    #[error("{what} did not converge in {iterations} iterations")]
    NoConvergence { what: &'static str, iterations: usize },
}

impl From<mimic_mesh::MeshError> for ControlError {
    fn from(e: mimic_mesh::MeshError) -> Self {
        ControlError::Mesh(Box::new(e))
    }
}

/// `Result` with [`ControlError`].
pub type Result<T> = std::result::Result<T, ControlError>;

pub(crate) fn dim(what: &'static str, expected: impl ToString, got: impl ToString) -> ControlError {
    ControlError::Dimension { what, expected: expected.to_string(), got: got.to_string() }
}
