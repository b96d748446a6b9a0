//! Every unit kind this build of `mimic` can instantiate.

use mimic_cosim::{FactoryError, ParamError, ParamValue, Registry};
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

/// As [`registry`], for `mimic validate`: Python and remote units are checked as far as
/// their own keys go (`module`, `timeout_ms`, `wait_ms`) and deferred, never started: a
/// Python unit's import runs its code, and a remote unit needs its server.
pub fn validation_registry(settings: ZenohSettings) -> Registry {
    let mut r = registry(settings, Role::Master);
    let summary = |r: &Registry, kind: &str| r.get(kind).map(|k| k.summary.clone()).unwrap_or_default();
    let python = summary(&r, mimic_cosim::system::PYTHON_KIND);
    r.register_with_setup(mimic_cosim::system::PYTHON_KIND, &python, |_, p| {
        proxy_keys(p)?;
        let module = match p.all().get("module") {
            Some(ParamValue::Str(m)) => m.clone(),
            _ => return Err(ParamError::Other("parameter 'module' is required: \"package.module:Class\"".into()).into()),
        };
        if !module.split_once(':').is_some_and(|(m, c)| !m.is_empty() && !c.is_empty()) {
            return Err(ParamError::Other(format!("module = \"{module}\": expected \"package.module:Class\"")).into());
        }
        Err(FactoryError::Deferred { reason: format!("a Python unit ({module}), run in a child process") })
    });
    let remote = summary(&r, mimic_cosim::system::REMOTE_KIND);
    r.register_with_setup(mimic_cosim::system::REMOTE_KIND, &remote, |ctx, p| {
        proxy_keys(p)?;
        let unit = p.str_or("unit", &ctx.name)?;
        Err(FactoryError::Deferred { reason: format!("a remote unit, served by `mimic serve --unit {unit}`") })
    });
    r
}

/// The proxy keys every child or remote unit accepts, type-checked.
fn proxy_keys(p: &mimic_cosim::Params) -> Result<(), FactoryError> {
    p.usize_or("timeout_ms", 5000)?;
    p.usize_or("wait_ms", 10000)?;
    Ok(())
}
