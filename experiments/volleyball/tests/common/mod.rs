//! Helpers of the unit tests: the registry with the volleyball kinds.
#![allow(dead_code)]

use mimic_cosim::Registry;

pub fn registry() -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_volleyball::register(&mut r);
    r
}
