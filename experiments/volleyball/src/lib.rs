//! # mimic-volleyball
//!
//! The volleyball experiment: the volleyball scenario (thesis Sec. 2.10.1, App. A):
//! least-squares puck tracking, impact model, spline LTE with convex-hull avoidance. A planar
//! 3-DOF arm with a plate bats a puck thrown across a tilted air-hockey table back over the
//! net. Used by `scenarios/volleyball.toml`; [`register`] adds its kinds to a
//! [`mimic_cosim::Registry`], tagged with the experiment "volleyball".
//!
//! Units:
//! * `puck_tracker` ([`tracker_unit`]): 250 Hz noisy frames, least-squares flight fit (A.1).
//! * `hit_planner` ([`planner_unit`]): impact model (App. A), temporal and spatial adaptation
//!   of a precomputed reference hit by spline LTE (Theorem 1) with convex-hull avoidance of the
//!   workspace boundary (2.28, Sec. 2.9.1), inverse kinematics and servo targets at 1 kHz.
//!
//! The algorithms are plain modules without co-simulation types: [`impact`], [`spline`],
//! [`hull`], [`timemap`], [`reference`], [`arm`], [`tracker`], [`plan`].

// `!(x > 0.0)` is deliberate: it also rejects NaN. Index loops over the fixed `DIM` arrays
// mirror the component equations they implement.
#![allow(clippy::neg_cmp_op_on_partial_ord, clippy::needless_range_loop)]

pub mod arm;
pub mod error;
pub mod hull;
pub mod impact;
mod params;
pub mod plan;
pub mod planner_unit;
pub mod reference;
pub mod spline;
pub mod timemap;
pub mod tracker;
pub mod tracker_unit;

pub use error::{NoHit, VolleyError};
pub use plan::{HitPlanner, HitTarget, PlanReport, PlannerConfig};

/// Registers `puck_tracker` and `hit_planner` (experiment "volleyball").
pub fn register(r: &mut mimic_cosim::Registry) {
    r.register_experiment("volleyball", "puck_tracker", tracker_unit::SUMMARY, |_ctx, p| tracker_unit::build(p));
    r.register_experiment("volleyball", "hit_planner", planner_unit::SUMMARY, |_ctx, p| planner_unit::build(p));
}
