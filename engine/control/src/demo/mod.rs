//! Demonstrations to a prototype trajectory with spatial variance (thesis Sec. 3.9.2):
//! [`dtw`] alignment and GMM/GMR encoding ([`gmr`]), combined in [`prototype`].
//!
//! These run once, offline (they allocate); the variance feeds the PL-field strengths
//! through [`crate::pl_field::kappa_from_covariances`].

pub mod dtw;
mod error;
pub mod gmr;
pub mod prototype;

pub use dtw::{Warping, dtw, warp_onto};
pub use error::{DemoError, Result};
pub use gmr::{EmOptions, Gmm};
pub use prototype::{Demonstration, Prototype, PrototypeOptions, prototype};
