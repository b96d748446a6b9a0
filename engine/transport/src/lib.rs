//! # mimic-transport
//!
//! Units in other processes and on other hosts, over Zenoh: [`serve`] publishes any
//! [`mimic_cosim::Unit`]; [`RemoteUnit`] is the proxy the master uses exactly like a local
//! unit. Messages are those of `mimic-wire` (`fmu-spec/wire.md`); keys are
//! `mimic/<system>/<unit>/rpc` (queryable) and `mimic/<system>/<unit>/alive` (liveliness).

mod error;
mod launch;
mod remote;
mod server;
mod settings;

pub use error::TransportError;
pub use launch::{LaunchedUnit, python_for, register_python_launcher};
pub use remote::{RemoteOptions, RemoteUnit};
pub use server::{ServeEnd, serve};
pub use settings::{DEFAULT_ENDPOINT, Role, ZenohSettings};

use mimic_cosim::{FactoryError, Registry};
use mimic_wire::keys::UnitKeys;
use std::sync::{Arc, Mutex};
use zenoh::Wait;

/// Opens a Zenoh session for `role`.
pub fn open(settings: &ZenohSettings, role: Role) -> Result<zenoh::Session, TransportError> {
    zenoh::open(settings.config(role)?).wait().map_err(error::zerr)
}

/// A session opened on first use (a system without remote units opens none).
#[derive(Clone)]
pub struct LazySession {
    settings: ZenohSettings,
    role: Role,
    session: Arc<Mutex<Option<zenoh::Session>>>,
}

impl LazySession {
    pub fn new(settings: ZenohSettings, role: Role) -> Self {
        LazySession { settings, role, session: Arc::new(Mutex::new(None)) }
    }
    pub fn get(&self) -> Result<zenoh::Session, TransportError> {
        let mut s = self.session.lock().expect("not poisoned");
        if let Some(session) = s.as_ref() {
            return Ok(session.clone());
        }
        let session = open(&self.settings, self.role)?;
        *s = Some(session.clone());
        Ok(session)
    }
}

/// Registers `kind = "remote"` (parameters: `unit`, `system`, `timeout_ms`, `wait_ms`),
/// which system files reach with `remote = true` on a unit.
pub fn register(registry: &mut Registry, session: LazySession) {
    registry.register_with_setup("remote", "a unit served elsewhere over Zenoh (`mimic serve`)", move |ctx, p| {
        let unit = p.str_or("unit", &ctx.name)?;
        let system = p.str_or("system", &ctx.system)?;
        let timeout = p.usize_or("timeout_ms", 5000)?;
        let wait = p.usize_or("wait_ms", 10000)?;
        let keys = UnitKeys::new(&system, &unit).map_err(|e| FactoryError::setup(format!("the key of remote unit '{unit}'"), e))?;
        let s = session.get().map_err(|e| FactoryError::setup("zenoh", e))?;
        let opts = RemoteOptions {
            timeout: std::time::Duration::from_millis(timeout as u64),
            wait: std::time::Duration::from_millis(wait as u64),
        };
        let remote = RemoteUnit::connect(&s, keys, opts).map_err(|e| FactoryError::setup(format!("remote unit '{unit}'"), e))?;
        Ok(Box::new(remote))
    });
}
