//! # mimic-units: algorithm units
//!
//! Units built on mimic's algorithm crates, registered by name into a
//! [`mimic_cosim::Registry`] (the CLI and the Python module call [`register`]):
//!
//! * `lte_planner` ([`lte_planner`]): follows a reference trajectory read from a CSV file and
//!   replans it with Laplacian trajectory editing (thesis Sec. 2.4, (2.4)) whenever its
//!   `goal` or `via` inputs change, reusing the factorization.
//! * `ik_controller` ([`ik_controller`]): prioritized WDLS inverse kinematics (Sec. 3.4.1):
//!   task targets (site positions/orientations, feet held, COM over the support) to joint
//!   position commands, for fixed-base arms and floating-base humanoids.
//! * `pl_field_controller` ([`pl_field_controller`]): end-effector velocity from the
//!   piecewise-linear vector field (Sec. 3.7) around a DTW/GMR prototype of demonstrations,
//!   adapted by LTE to a moved obstacle and goal (Sec. 3.9.2).
//! * `reactive_avoider` ([`reactive_avoider`]): one force-field LTE iteration (Sec. 2.9.2) per
//!   step around sphere, box, capsule and convex-mesh obstacles given as (moving) inputs.
//! * `rrt_planner` ([`rrt_planner`]): Laplacian-RRT* (Sec. 2.9.3) around sphere/box obstacles
//!   at build time, then plays the planned path.
//! * `pool_table` ([`pool_table`]): the thesis' pool table (App. C physics, event-based):
//!   plays a stroke when `shoot` changes, outputs ball positions, pocketed flags and events.
//! * `pool_referee`, `pool_strategist` ([`strategist`]): the 8-ball game (rules, turns, ball in
//!   hand) and its players: the MAXPROB strategist and the modelled human (thesis ch. 4).

pub mod ik_controller;
pub mod lte_planner;
pub mod pl_field_controller;
pub mod pool_table;
pub mod reactive_avoider;
pub mod rrt_planner;
pub mod strategist;

/// Registers every unit kind of this crate.
pub fn register(r: &mut mimic_cosim::Registry) {
    r.register("lte_planner", lte_planner::SUMMARY, |_ctx, p| lte_planner::build(p));
    r.document::<lte_planner::LteParams>("lte_planner");
    r.register("ik_controller", ik_controller::SUMMARY, |_ctx, p| ik_controller::build(p));
    r.document::<ik_controller::IkControllerParams>("ik_controller");
    strategist::register(r);
    r.register("pool_table", pool_table::SUMMARY, |_ctx, p| pool_table::build(p));
    r.register("rrt_planner", rrt_planner::SUMMARY, |_ctx, p| rrt_planner::build(p));
    r.document::<rrt_planner::RrtParams>("rrt_planner");
    r.register("reactive_avoider", reactive_avoider::SUMMARY, |_ctx, p| reactive_avoider::build(p));
    r.register("pl_field_controller", pl_field_controller::SUMMARY, |_ctx, p| pl_field_controller::build(p));
    r.document::<pl_field_controller::PlFieldParams>("pl_field_controller");
}
