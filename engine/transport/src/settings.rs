//! Zenoh settings from the `[zenoh]` table of a system file.
//!
//! ```toml
//! [zenoh]
//! mode = "peer"                        # peer (default) | client
//! endpoint = "tcp/127.0.0.1:7447"      # peer mode: the master listens here, unit servers connect here
//! connect = ["tcp/10.0.0.1:7447"]      # extra endpoints both sides connect to (a router)
//! listen = ["tcp/0.0.0.0:7448"]        # extra endpoints both sides listen on
//! shared_memory = true                 # large payloads (>= 3 KiB) through shared memory between processes of one host
//! config = "zenoh.json5"               # a standard Zenoh configuration file; overrides the rest
//! ```
//!
//! The default is the embedded one: peer mode on loopback, multicast scouting off, no router.

use crate::error::TransportError;
use std::path::{Path, PathBuf};

/// Where a session stands in the system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// `mimic run`: listens on the endpoint.
    Master,
    /// `mimic serve`: connects to the endpoint.
    Server,
}

pub const DEFAULT_ENDPOINT: &str = "tcp/127.0.0.1:7447";

#[derive(Clone, Debug, PartialEq)]
pub struct ZenohSettings {
    pub mode: String,
    pub endpoint: String,
    pub connect: Vec<String>,
    pub listen: Vec<String>,
    pub config_file: Option<PathBuf>,
    /// Zenoh's implicit shared-memory transport for large messages (default on).
    pub shared_memory: bool,
}

impl Default for ZenohSettings {
    fn default() -> Self {
        ZenohSettings {
            mode: "peer".into(),
            endpoint: DEFAULT_ENDPOINT.into(),
            connect: vec![],
            listen: vec![],
            config_file: None,
            shared_memory: true,
        }
    }
}

fn strings(t: &toml::Table, key: &str) -> Result<Vec<String>, TransportError> {
    match t.get(key) {
        None => Ok(vec![]),
        Some(toml::Value::Array(a)) => a
            .iter()
            .map(|v| v.as_str().map(String::from).ok_or_else(|| TransportError::Settings(format!("[zenoh] {key}: expected strings"))))
            .collect(),
        Some(_) => Err(TransportError::Settings(format!("[zenoh] {key}: expected an array of endpoint strings"))),
    }
}

impl ZenohSettings {
    /// Reads the `[zenoh]` table; `base_dir` anchors a relative `config` path.
    pub fn from_table(table: Option<&toml::Table>, base_dir: &Path) -> Result<Self, TransportError> {
        let mut s = ZenohSettings::default();
        let Some(t) = table else { return Ok(s) };
        for key in t.keys() {
            if !["mode", "endpoint", "connect", "listen", "config", "shared_memory"].contains(&key.as_str()) {
                return Err(TransportError::Settings(format!(
                    "[zenoh] unknown key '{key}'; keys: mode, endpoint, connect, listen, config, shared_memory"
                )));
            }
        }
        if let Some(m) = t.get("mode") {
            let m = m.as_str().ok_or_else(|| TransportError::Settings("[zenoh] mode: expected a string".into()))?;
            if !["peer", "client"].contains(&m) {
                return Err(TransportError::Settings(format!("[zenoh] mode = \"{m}\": expected \"peer\" or \"client\"")));
            }
            s.mode = m.into();
        }
        if let Some(e) = t.get("endpoint") {
            s.endpoint = e.as_str().ok_or_else(|| TransportError::Settings("[zenoh] endpoint: expected a string".into()))?.into();
        }
        if let Some(v) = t.get("shared_memory") {
            s.shared_memory =
                v.as_bool().ok_or_else(|| TransportError::Settings("[zenoh] shared_memory: expected true or false".into()))?;
        }
        s.connect = strings(t, "connect")?;
        s.listen = strings(t, "listen")?;
        if let Some(c) = t.get("config") {
            let c = c.as_str().ok_or_else(|| TransportError::Settings("[zenoh] config: expected a file path".into()))?;
            s.config_file = Some(base_dir.join(c));
        }
        Ok(s)
    }

    /// The settings of a system file (its `[zenoh]` table); the embedded default when the
    /// file has no such table or cannot be read (loading the system reports that).
    pub fn from_system_file(system: &Path) -> Result<Self, TransportError> {
        let table = std::fs::read_to_string(system)
            .ok()
            .and_then(|text| text.parse::<toml::Table>().ok())
            .and_then(|t| t.get("zenoh").and_then(|z| z.as_table()).cloned());
        let base = system.parent().unwrap_or(Path::new("."));
        Self::from_table(table.as_ref(), base).map_err(|e| TransportError::Settings(format!("{}: {e}", system.display())))
    }

    /// The Zenoh configuration for a session in `role`.
    pub fn config(&self, role: Role) -> Result<zenoh::Config, TransportError> {
        if let Some(path) = &self.config_file {
            return zenoh::Config::from_file(path).map_err(|e| TransportError::Settings(format!("zenoh config {}: {e}", path.display())));
        }
        let mut c = zenoh::Config::default();
        let set = |c: &mut zenoh::Config, key: &str, json: String| {
            c.insert_json5(key, &json).map_err(|e| TransportError::Settings(format!("zenoh {key} = {json}: {e}")))
        };
        set(&mut c, "mode", format!("\"{}\"", self.mode))?;
        set(&mut c, "scouting/multicast/enabled", "false".into())?;
        set(&mut c, "transport/shared_memory/enabled", self.shared_memory.to_string())?;
        let mut listen = self.listen.clone();
        let mut connect = self.connect.clone();
        if self.mode == "peer" {
            match role {
                Role::Master => listen.push(self.endpoint.clone()),
                Role::Server => connect.push(self.endpoint.clone()),
            }
        }
        set(&mut c, "listen/endpoints", serde_json::to_string(&listen).expect("strings"))?;
        set(&mut c, "connect/endpoints", serde_json::to_string(&connect).expect("strings"))?;
        Ok(c)
    }
}
