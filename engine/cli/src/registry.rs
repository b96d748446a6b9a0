//! Every unit kind this build of `mimic` can instantiate.

use mimic_cosim::Registry;
use mimic_transport::{LazySession, Role, ZenohSettings};
use std::path::Path;

/// The Zenoh settings of a system file (its `[zenoh]` table), or the embedded default when
/// the file has none or cannot be read (loading it then reports the real problem).
pub fn zenoh_settings(system: &Path) -> Result<ZenohSettings, String> {
    let table = std::fs::read_to_string(system)
        .ok()
        .and_then(|text| text.parse::<toml::Table>().ok())
        .and_then(|t| t.get("zenoh").and_then(|z| z.as_table()).cloned());
    let base = system.parent().unwrap_or(Path::new("."));
    ZenohSettings::from_table(table.as_ref(), base).map_err(|e| format!("{}: {e}", system.display()))
}

/// Built-in units plus remote units over a Zenoh session opened on first use.
pub fn registry(settings: ZenohSettings, role: Role) -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_transport::register(&mut r, LazySession::new(settings, role));
    r
}
