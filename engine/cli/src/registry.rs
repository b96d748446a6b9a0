//! Every unit kind this build of `mimic` can instantiate.

use mimic_cosim::Registry;
use mimic_transport::{LazySession, Role, ZenohSettings};
use std::path::Path;

/// The Zenoh settings of a system file (its `[zenoh]` table).
pub fn zenoh_settings(system: &Path) -> Result<ZenohSettings, String> {
    ZenohSettings::from_system_file(system).map_err(|e| e.to_string())
}

/// Built-in units plus remote units over a Zenoh session opened on first use.
pub fn registry(settings: ZenohSettings, role: Role) -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_units::register(&mut r);
    mimic_experiments::register(&mut r);
    mimic_fmi::register(&mut r);
    let session = LazySession::new(settings, role);
    mimic_transport::register(&mut r, session.clone());
    mimic_transport::register_python_launcher(&mut r, session);
    r
}
