//! Built-in reference units: analytic test systems for the master, and test doubles.
//!
//! Each unit lives in its own file with its equations, its description and its factory;
//! [`register`] puts all of them into a [`Registry`]. `msd.rs` (the two-mass oscillator) is
//! the template for a new unit: see "How to write a unit" in the crate documentation.

mod bouncing_ball;
mod dahlquist;
mod delay;
mod fault;
mod feedthrough;
pub(crate) mod forward;
mod msd;
mod signal;

use crate::registry::Registry;

impl Registry {
    /// The built-in reference units (`mimic list` shows them).
    pub fn with_reference_units() -> Self {
        let mut r = Registry::empty();
        register(&mut r);
        r
    }
}

/// Registers every reference unit kind.
pub fn register(r: &mut Registry) {
    r.register("dahlquist", dahlquist::SUMMARY, |_, p| dahlquist::build(p));
    r.register("msd_mass", msd::SUMMARY_MASS, |_, p| msd::build_mass(p));
    r.register("msd_coupled", msd::SUMMARY_COUPLED, |_, p| msd::build_coupled(p));
    r.register("bouncing_ball", bouncing_ball::SUMMARY, |_, p| bouncing_ball::build(p));
    r.register("feedthrough", feedthrough::SUMMARY, |_, p| feedthrough::build(p));
    r.register("delay", delay::SUMMARY, |_, p| delay::build(p));
    r.register("signal", signal::SUMMARY, |_, p| signal::build(p));
    r.register("fault", fault::SUMMARY, |_, p| fault::build(p));
}
