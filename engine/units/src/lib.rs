//! # mimic-units: algorithm units
//!
//! Units built on mimic's algorithm crates, registered by name into a
//! [`mimic_cosim::Registry`] (the CLI and the Python module call [`register`]):
//!
//! * `lte_planner` ([`lte_planner`]): follows a reference trajectory read from a CSV file and
//!   replans it with Laplacian trajectory editing (thesis Sec. 2.4, (2.4)) whenever its
//!   `goal` or `via` inputs change, reusing the factorization.
//! * `puck_tracker`, `hit_planner` ([`volleyball`]): the volleyball scenario (Sec. 2.10.1,
//!   App. A): least-squares puck tracking, impact model, spline LTE with convex-hull avoidance.
//! * `ik_controller` ([`ik_controller`]): prioritized WDLS inverse kinematics (Sec. 3.4.1):
//!   task targets (site positions/orientations, feet held, COM over the support) to joint
//!   position commands, for fixed-base arms and floating-base humanoids.
//! * `bin_litter_planner` ([`bin_litter`]): the bin-the-litter scenario's two-hand plan
//!   (multiresolution LTE fit, force-field avoidance, cooperative coupling; Sec. 2.10.2) and
//!   its carried objects.
//! * `pl_field_controller` ([`pl_field_controller`]): end-effector velocity from the
//!   piecewise-linear vector field (Sec. 3.7) around a DTW/GMR prototype of demonstrations,
//!   adapted by LTE to a moved obstacle and goal (Sec. 3.9.2).
//! * `lqr_lte_tracker`, `particle_friction`, `lqr_ik_controller`, `joint_integrator`
//!   ([`lqr_lte_tracker`]): the LQR/LTE cost-augmentation tracker and the WDLS/LQR/ILQR
//!   singularity study (Sec. 3.4.2-3.4.3) with their plants.
//! * `reactive_avoider` ([`reactive_avoider`]): one force-field LTE iteration (Sec. 2.9.2) per
//!   step around sphere, box, capsule and convex-mesh obstacles given as (moving) inputs.
//! * `rrt_planner` ([`rrt_planner`]): Laplacian-RRT* (Sec. 2.9.3) around sphere/box obstacles
//!   at build time, then plays the planned path.
//! * `pool_table` ([`pool_table`]): the thesis' pool table (App. C physics, event-based):
//!   plays a stroke when `shoot` changes, outputs ball positions, pocketed flags and events.
//! * `pool_referee`, `pool_strategist` ([`strategist`]): the 8-ball game (rules, turns, ball in
//!   hand) and its players: the MAXPROB strategist and the modelled human (thesis ch. 4).

pub mod bin_litter;
pub mod ik_controller;
pub mod lqr_lte_tracker;
pub mod lte_planner;
pub mod pl_field_controller;
pub mod pool_table;
pub mod reactive_avoider;
pub mod rrt_planner;
pub mod volleyball;
pub mod strategist;

/// Registers every unit kind of this crate.
pub fn register(r: &mut mimic_cosim::Registry) {
    r.register("lte_planner", lte_planner::SUMMARY, |_ctx, p| {
        lte_planner::build(p)
    });
    volleyball::register(r);
    r.register("bin_litter_planner", bin_litter::SUMMARY, |_ctx, p| {
        bin_litter::build(p)
    });
    r.register("ik_controller", ik_controller::SUMMARY, |_ctx, p| {
        ik_controller::build(p)
    });
    lqr_lte_tracker::register(r);
    strategist::register(r);
    r.register("pool_table", pool_table::SUMMARY, |_ctx, p| pool_table::build(p));
    r.register("rrt_planner", rrt_planner::SUMMARY, |_ctx, p| rrt_planner::build(p));
    r.register("reactive_avoider", reactive_avoider::SUMMARY, |_ctx, p| reactive_avoider::build(p));
    r.register("pl_field_controller", pl_field_controller::SUMMARY, |_ctx, p| pl_field_controller::build(p));
}
