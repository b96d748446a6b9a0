//! `mimic-control`: the control layer of thesis chapter 3 on top of `mimic-kin`.
//!
//! - [`linalg`]: in-place Cholesky solves and the weighted damped least-squares inverse
//!   (3.3)-(3.4) with the manipulability (3.5) and its adaptive damping (3.6), allocation free.
//! - [`ik`]: tasks (site position / orientation, centre of mass) on priority levels, solved by
//!   WDLS with strict null-space prioritization and joint-limit clamping; no allocation per step.
//! - [`lqr`]: finite-horizon discrete LQR by backward induction (3.7)-(3.11) and the
//!   infinite-horizon gain by Hewer's (Newton-Kleinman) iteration as an independent reference.
//! - [`lqr_ik`]: LQR inverse kinematics (3.12) with the singularity weighting (3.13)-(3.14).
//! - [`torque_bound`]: Theorem 3, torque bound of a Bernstein deformation (3.20)-(3.24).
//! - [`pl_field`]: piecewise-linear vector fields (3.26)-(3.36), Theorem 4.
//! - [`demo`]: DTW alignment and GMR of demonstrations (Sec. 3.9.2).

// Dense kernels index rows and columns explicitly; iterators would obscure the algebra.
#![allow(clippy::needless_range_loop)]

pub mod collision;
pub mod demo;
pub mod error;
pub mod ik;
pub mod ilqr;
pub mod kernels;
pub mod linalg;
pub mod lqr;
pub mod lqr_ik;
pub mod lqr_lte;
pub mod particle;
pub mod pl_field;
pub mod rls;
pub mod support;
pub mod task_map;
pub mod torque_bound;

pub use error::{ControlError, Result};
