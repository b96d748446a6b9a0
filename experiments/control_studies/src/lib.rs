//! # mimic-control-studies
//!
//! The control studies of thesis chapter 3 as an experiment beside the engine: each study is a
//! scripted run on the algorithms of `mimic-control` that returns a trace, which the tests
//! assert on, the `control_figures` example writes to CSV for the plots
//! (`scripts/plots/control_figures.py`, `docs/control.md`), and the units reuse.
//!
//! Studies:
//! * [`replanning`]: Fig. 3.1 (Sec. 3.4.1), prioritized IK with continuous LTE replanning
//!   past an obstacle (`tests/fig3_1.rs`).
//! * [`singularity`]: Fig. 3.2 / Table 3.2 (Sec. 3.4.2), WDLS vs LQR-IK vs ILQR on a shifted
//!   reference through the stretched singularity of the planar 3-DOF arm (`tests/fig3_2.rs`).
//! * [`particle`]: Fig. 3.5 / Table 3.3 (Sec. 3.4.3), standard LQR vs LQR/LTE cost
//!   augmentation on the particle with friction (3.19) (`tests/fig3_5.rs`).
//!
//! Units ([`lqr_lte_tracker`]; [`register`] adds them to a [`mimic_cosim::Registry`], tagged
//! with the experiment "control_studies"):
//! * `lqr_lte_tracker`, `particle_friction`: the LQR/LTE tracker and its plant (3.19), used by
//!   `scenarios/cost_augmentation.toml` (`docs/scenarios/cost_augmentation.md`).
//! * `lqr_ik_controller`, `joint_integrator`: WDLS / LQR-IK / ILQR through the singularity and
//!   the kinematic arm, used by `scenarios/singularity.toml` (`docs/scenarios/singularity.md`).
//!
//! The WDLS / LQR-IK / ILQR switch ([`singularity::Controller`], [`singularity::Method`])
//! stays here and was not promoted into `mimic-control`: it is the study's comparison, not a
//! generic controller. It is fixed to the 3-joint planar arm and its `(x, y, phi)` task
//! (`PlanarPose`, `[f64; 3]`), to the study's damping constants (`w0 = 0.05`, `w1 = 1`) and
//! to its `lqr_unweighted` variant, and nothing generic in `engine/` uses it: its only users
//! are the study and the `lqr_ik_controller` unit, both in this crate. The algorithms it
//! switches between (`mimic_control::linalg::Wdls`, `mimic_control::lqr_ik::LqrIk`,
//! `mimic_control::ilqr::Ilqr`) are in `mimic-control` already.

// Dense kernels index rows and columns explicitly; iterators would obscure the algebra.
#![allow(clippy::needless_range_loop)]

pub mod lqr_lte_tracker;
pub mod particle;
pub mod replanning;
pub mod singularity;

/// Registers `lqr_lte_tracker`, `particle_friction`, `lqr_ik_controller` and
/// `joint_integrator` (experiment "control_studies").
pub fn register(r: &mut mimic_cosim::Registry) {
    lqr_lte_tracker::register(r);
}
