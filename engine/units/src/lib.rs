//! # mimic-units: algorithm units
//!
//! Units built on mimic's algorithm crates, registered by name into a
//! [`mimic_cosim::Registry`] (the CLI and the Python module call [`register`]):
//!
//! * `lte_planner` ([`lte_planner`]): follows a reference trajectory read from a CSV file and
//!   replans it with Laplacian trajectory editing (thesis Sec. 2.4, (2.4)) whenever its
//!   `goal` or `via` inputs change, reusing the factorization.

pub mod lte_planner;

/// Registers every unit kind of this crate.
pub fn register(r: &mut mimic_cosim::Registry) {
    r.register("lte_planner", lte_planner::SUMMARY, |_ctx, p| {
        lte_planner::build(p)
    });
}
