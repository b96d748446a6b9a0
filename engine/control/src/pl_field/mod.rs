//! Piecewise-linear (PL) vector fields around a reference trajectory (thesis Sec. 3.7).
//!
//! - [`PlField`]: parallel and orthogonal PL systems per segment (3.26)-(3.28), blended
//!   across the mid hyperplanes, a point attractor at the end; the convergence region of
//!   Theorem 4 (3.30).
//! - [`bounds`]: the bounding volume (3.33)-(3.35), the transition time bounds and the
//!   spatial-bound approximation (tube) (3.36).
//! - [`strength`]: `kappa_i ~ 1 / sqrt(det Sigma_i)` from demonstration variance (Sec. 3.9.2).
//!
//! Evaluation ([`PlField::velocity`]) allocates nothing; the field can be re-pointed to a
//! deformed trajectory in place ([`PlField::set_trajectory`]).

pub mod bounds;
mod error;
mod field;
pub mod strength;
mod systems;

pub use bounds::{TransitionTime, propagate_offset};
pub use error::{PlError, Result};
pub use field::{Eval, PlField};
pub use strength::kappa_from_covariances;
pub use systems::PlSystem;
