//! `mimic serve SYSTEM.toml --unit NAME`: one unit of a system file, served over Zenoh.

use crate::registry;
use mimic_cosim::system;
use mimic_transport::Role;
use mimic_wire::keys::UnitKeys;
use std::path::Path;
use std::process::ExitCode;

const EXIT_INVALID: u8 = 3;
const EXIT_TRANSPORT: u8 = 4;

/// Serves `unit`; with `run` set, for that run only (a child its master started), else
/// for the first master that claims it.
pub fn serve(path: &Path, unit: &str, run: Option<&str>) -> ExitCode {
    let settings = match registry::zenoh_settings(path) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let registry = registry::registry(settings.clone(), Role::Server);
    let (system_name, instance) = match system::instantiate_unit(path, &registry, unit) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let keys = match UnitKeys::new(&system_name, unit).and_then(|k| match run {
        Some(r) => k.for_run(r),
        None => Ok(k),
    }) {
        Ok(k) => k,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_INVALID);
        }
    };
    let session = match mimic_transport::open(&settings, Role::Server) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_TRANSPORT);
        }
    };
    match run {
        Some(r) => eprintln!("serving unit '{unit}' of system '{system_name}' for run {r} on {}", keys.rpc),
        None => eprintln!("serving unit '{unit}' of system '{system_name}' on {} (for the first master that claims it)", keys.rpc),
    }
    match mimic_transport::serve(&session, &keys, instance) {
        Ok(_) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_TRANSPORT)
        }
    }
}
