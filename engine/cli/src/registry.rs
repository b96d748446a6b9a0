//! Every unit kind this build of `mimic` can instantiate.

use mimic_cosim::Registry;

pub fn registry() -> Registry {
    Registry::with_reference_units()
}
