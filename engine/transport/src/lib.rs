//! # mimic-transport
//!
//! Units in other processes and on other hosts, over Zenoh: [`serve`] publishes any
//! [`mimic_cosim::Unit`]; [`RemoteUnit`] is the proxy the master uses exactly like a local
//! unit. Messages are those of `mimic-wire` (`fmu-spec/wire.md`); keys are
//! those of `mimic_wire::keys` (a free server's own keys until a master claims it, then the
//! run's keys; the master's liveliness token), and links are secured as
//! [`security`] describes.

mod error;
mod launch;
mod remote;
pub mod security;
mod server;
mod settings;
mod zenoh_file;

pub use error::TransportError;
pub use launch::{LaunchedUnit, python_for, register_python_launcher};
pub use remote::{RemoteOptions, RemoteUnit, free_servers};
pub use server::{ServeEnd, serve};
pub use settings::{DEFAULT_CONNECT_TIMEOUT_MS, DEFAULT_ENDPOINT, Role, ZENOH_MAX_MESSAGE_SIZE, ZenohSettings};

use mimic_cosim::{FactoryError, Registry};
use mimic_wire::keys::UnitKeys;
use std::sync::{Arc, Mutex};
use zenoh::Wait;

/// Opens a Zenoh session for `role`. A server (and a client-mode node) that cannot reach
/// its peer within `connect_timeout_ms` fails with [`TransportError::Connect`], which names
/// the endpoints and what to check (the master running, certificates, password).
pub fn open(settings: &ZenohSettings, role: Role) -> Result<zenoh::Session, TransportError> {
    let (config, _dictionary) = settings.session_config(role)?;
    zenoh::open(config).wait().map_err(|e| {
        let connecting = role == Role::Server || settings.mode == "client";
        if connecting {
            TransportError::Connect {
                endpoints: settings.master_endpoints().join(", "),
                waited_ms: settings.connect_timeout_ms,
                secured: settings.tls.is_some() || settings.auth.is_some(),
                message: e.to_string(),
            }
        } else {
            error::zerr(e)
        }
    })
}

/// A session opened on first use (a system without remote units opens none), with the run
/// id of this master: a random 64-bit id drawn once, so that two runs of one system file
/// never reach each other's units.
#[derive(Clone)]
pub struct LazySession {
    settings: ZenohSettings,
    role: Role,
    run: String,
    session: Arc<Mutex<Option<zenoh::Session>>>,
    /// The master's liveliness tokens, one per system (`mimic/<system>/master/<run>`).
    tokens: Arc<Mutex<Vec<(String, zenoh::liveliness::LivelinessToken)>>>,
}

/// A fresh run id: 16 hex digits from the system's random source.
pub fn new_run_id() -> String {
    use std::io::Read;
    let mut b = [0u8; 8];
    if std::fs::File::open("/dev/urandom").and_then(|mut f| f.read_exact(&mut b)).is_err() {
        // No /dev/urandom: time and process id still tell concurrent runs apart.
        let t = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap_or_default().as_nanos() as u64;
        b = (t ^ ((std::process::id() as u64) << 32)).to_le_bytes();
    }
    b.iter().map(|x| format!("{x:02x}")).collect()
}

impl LazySession {
    /// A session for `role` opened when first needed, for a new run.
    pub fn new(settings: ZenohSettings, role: Role) -> Self {
        LazySession { settings, role, run: new_run_id(), session: Arc::new(Mutex::new(None)), tokens: Arc::new(Mutex::new(Vec::new())) }
    }
    /// This master's run id.
    pub fn run(&self) -> &str {
        &self.run
    }
    /// The session, opened on the first call.
    pub fn get(&self) -> Result<zenoh::Session, TransportError> {
        let mut s = self.session.lock().expect("not poisoned");
        if let Some(session) = s.as_ref() {
            return Ok(session.clone());
        }
        let session = open(&self.settings, self.role)?;
        *s = Some(session.clone());
        Ok(session)
    }
    /// The session, with this master's liveliness token for `system` declared (once): the
    /// servers of the run watch it and end when it disappears.
    pub fn for_system(&self, system: &str) -> Result<zenoh::Session, TransportError> {
        let session = self.get()?;
        let mut tokens = self.tokens.lock().expect("not poisoned");
        if !tokens.iter().any(|(s, _)| s == system) {
            tokens.push((system.to_string(), master_token(&session, system, &self.run)?));
        }
        Ok(session)
    }
}

/// Declares the liveliness token of run `run`'s master for `system`
/// (`mimic/<system>/master/<run>`): the servers that run claims keep serving while it lives.
/// A master that drives [`RemoteUnit`]s itself (not through [`register`]) holds one.
pub fn master_token(session: &zenoh::Session, system: &str, run: &str) -> Result<zenoh::liveliness::LivelinessToken, TransportError> {
    let key = UnitKeys::new(system, "master")?.master(run);
    session.liveliness().declare_token(&key).wait().map_err(error::zerr)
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
        let s = session.for_system(&system).map_err(|e| FactoryError::setup("zenoh", e))?;
        let opts = RemoteOptions {
            timeout: std::time::Duration::from_millis(timeout as u64),
            wait: std::time::Duration::from_millis(wait as u64),
        };
        let remote =
            RemoteUnit::connect(&s, keys, session.run(), opts).map_err(|e| FactoryError::setup(format!("remote unit '{unit}'"), e))?;
        Ok(Box::new(remote))
    });
}
