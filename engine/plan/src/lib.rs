//! Collision avoidance for LTE trajectories (thesis Sec. 2.9).
//!
//! * [`obstacle`]: sphere / axis-aligned box / capsule in 2D and 3D with closed-form signed
//!   distance, gradient and support function.
//! * [`field`]: low-weighted positional constraints as force fields (2.32)-(2.34), Sec. 2.9.2.
//! * [`certify`]: high-weighted constraints with convex hulls (Sec. 2.9.1): the Bernstein hull
//!   of `mimic_lte::bounds::SplineLte` certifies the continuous path against convex obstacles,
//!   and the segment-shifting loop with neighbour coupling `eta > 1`.
//! * [`collide`]: exact segment-wise checks with parry3d-f64 (the independent reference).
//! * [`potential`]: the potential-field baseline `V = 1/2 k_r (d_0 - d)^2` (Sec. 2.10.3).
//! * [`rrt`]: RRT* (Alg. 1-3) and Laplacian-RRT* (Alg. 4-6), Sec. 2.9.3.

pub mod certify;
pub mod collide;
pub mod elastic;
mod error;
pub mod field;
pub mod obstacle;
pub mod potential;
pub mod rrt;

pub use error::{PlanError, Result};
pub use obstacle::Obstacle;
