//! The crate's one error type.

/// What went wrong in building, training or evaluating a distance mesh.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// An input of the wrong size.
    #[error("{what}: expected {expected}, got {got}")]
    WrongSize {
        /// What was given.
        what: &'static str,
        /// The size it must have.
        expected: usize,
        /// The size it had.
        got: usize,
    },
    /// A value that is NaN, infinite or out of its range.
    #[error("{what} = {value}: {expected}")]
    BadValue {
        /// What was given.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// An input that must not be empty was (no demonstrations, no states, a zero-length
    /// sequence, an HMM state that no sample falls into at initialisation).
    #[error("{what} is empty")]
    Empty {
        /// What was empty.
        what: &'static str,
    },
    /// An index past the end of what it indexes (a mesh element, a point, a state).
    #[error("{what}: index {index} out of range 0..{len}")]
    OutOfRange {
        /// What was indexed.
        what: &'static str,
        /// The index given.
        index: usize,
        /// The length of what it indexes.
        len: usize,
    },
    /// The kinematics failed (an unknown site, a wrong-sized configuration).
    #[error("kinematics")]
    Kin(#[from] mimic_kin::KinError),
}
