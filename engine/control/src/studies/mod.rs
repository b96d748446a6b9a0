//! The thesis' control studies as reusable runs: each returns a trace that the tests assert
//! on, the `control_figures` example writes to CSV for the plots, and the units reuse.
//!
//! - [`singularity`]: Fig. 3.2 / Table 3.2, WDLS vs LQR-IK vs ILQR through a singularity.
//! - [`particle`]: Fig. 3.5 / Table 3.3, standard LQR vs LQR/LTE cost augmentation.
//! - [`replanning`]: Fig. 3.1, prioritized IK with continuous LTE replanning past an obstacle.

pub mod particle;
pub mod replanning;
pub mod singularity;
