//! Zenoh settings from the `[zenoh]` table of a system file.
//!
//! ```toml
//! [zenoh]
//! mode = "peer"                        # peer (default) | client
//! endpoint = "tcp/127.0.0.1:7447"      # peer mode: the master listens here, unit servers connect here
//! connect = ["tcp/10.0.0.1:7447"]      # extra endpoints both sides connect to (a router)
//! listen = ["tcp/0.0.0.0:7448"]        # extra endpoints both sides listen on
//! shared_memory = true                 # large payloads (>= 3 KiB) through shared memory between processes of one host
//! connect_timeout_ms = 15000           # how long a unit server (or a client) tries to reach its peer before it gives up
//! allow_plaintext = false              # tcp/ on a routable address: only on a network you trust
//! config = "zenoh.json5"               # a standard Zenoh configuration file, applied over the settings above
//! [zenoh.tls]                          # TLS certificates (crate::security)
//! [zenoh.auth]                         # user/password authentication (crate::security)
//! ```
//!
//! The default is the embedded one: peer mode on loopback, multicast scouting off, no router.
//! A `config` file is merged over mimic's safe defaults, key by key (scouting stays off and
//! the listener stays on loopback unless the file says otherwise), never over Zenoh's own.
//! Every endpoint of the resulting configuration passes [`crate::security::check_endpoint`].

use crate::error::TransportError;
use crate::security::{AuthSettings, Dictionary, TlsSettings, check_endpoint};
use std::path::{Path, PathBuf};

/// Where a session stands in the system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// `mimic run`: listens on the endpoint.
    Master,
    /// `mimic serve`: connects to the endpoint.
    Server,
}

/// The embedded default: the master listens on loopback port 7447.
pub const DEFAULT_ENDPOINT: &str = "tcp/127.0.0.1:7447";

/// How long a unit server (or a client-mode node) tries to reach its peer by default.
pub const DEFAULT_CONNECT_TIMEOUT_MS: u64 = 15_000;

/// The largest message Zenoh reassembles: mimic's wire limit plus room for Zenoh's own
/// framing, so a hostile 1 GiB payload is dropped by the transport before any unit sees it.
pub const ZENOH_MAX_MESSAGE_SIZE: usize = mimic_wire::MAX_MESSAGE_LEN + 1024 * 1024;

/// The keys of the `[zenoh]` table.
const KEYS: [&str; 10] =
    ["mode", "endpoint", "connect", "listen", "config", "shared_memory", "connect_timeout_ms", "allow_plaintext", "tls", "auth"];

/// The `[zenoh]` table of a system file, read and checked.
#[derive(Clone, Debug, PartialEq)]
pub struct ZenohSettings {
    /// `peer` (the master listens on `endpoint`) or `client` (both sides connect to a router).
    pub mode: String,
    /// Peer mode: where the master listens and unit servers connect.
    pub endpoint: String,
    /// Extra endpoints both sides connect to.
    pub connect: Vec<String>,
    /// Extra endpoints both sides listen on.
    pub listen: Vec<String>,
    /// A standard Zenoh configuration file merged over these settings.
    pub config_file: Option<PathBuf>,
    /// Zenoh's implicit shared-memory transport for large messages (default on).
    pub shared_memory: bool,
    /// How long a unit server tries to reach its master (and a client its router).
    pub connect_timeout_ms: u64,
    /// `tcp/` on a routable address is allowed (a trusted network).
    pub allow_plaintext: bool,
    /// `[zenoh.tls]`.
    pub tls: Option<TlsSettings>,
    /// `[zenoh.auth]`.
    pub auth: Option<AuthSettings>,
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
            connect_timeout_ms: DEFAULT_CONNECT_TIMEOUT_MS,
            allow_plaintext: false,
            tls: None,
            auth: None,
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
        if let Some(key) = t.keys().find(|k| !KEYS.contains(&k.as_str())) {
            return Err(TransportError::Settings(format!("[zenoh] unknown key '{key}'; keys: {}", KEYS.join(", "))));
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
        if let Some(v) = t.get("connect_timeout_ms") {
            s.connect_timeout_ms = v
                .as_integer()
                .filter(|&ms| ms > 0)
                .ok_or_else(|| TransportError::Settings("[zenoh] connect_timeout_ms: expected a positive integer".into()))?
                as u64;
        }
        if let Some(v) = t.get("allow_plaintext") {
            s.allow_plaintext =
                v.as_bool().ok_or_else(|| TransportError::Settings("[zenoh] allow_plaintext: expected true or false".into()))?;
        }
        let table = |key: &str| match t.get(key) {
            None => Ok(None),
            Some(toml::Value::Table(sub)) => Ok(Some(sub)),
            Some(_) => Err(TransportError::Settings(format!("[zenoh] {key}: expected a table ([zenoh.{key}])"))),
        };
        s.tls = table("tls")?.map(|sub| TlsSettings::from_table(sub, base_dir)).transpose()?;
        s.auth = table("auth")?.map(|sub| AuthSettings::from_table(sub, base_dir)).transpose()?;
        s.check()?;
        Ok(s)
    }

    /// Builds the configuration of both roles once, so that everything a session would
    /// refuse (a plaintext routable endpoint, a protocol or security feature not built in,
    /// a malformed `config` file) is an error when the system file is read.
    pub fn check(&self) -> Result<(), TransportError> {
        for role in [Role::Master, Role::Server] {
            self.session_config(role)?;
        }
        Ok(())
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

    /// The Zenoh configuration for a session in `role`, checked against the security
    /// policy, and the user/password dictionary it names (to be kept until the session is
    /// open).
    pub(crate) fn session_config(&self, role: Role) -> Result<(zenoh::Config, Option<Dictionary>), TransportError> {
        let mut c = zenoh::Config::default();
        let set = |c: &mut zenoh::Config, key: &str, json: String| {
            c.insert_json5(key, &json).map_err(|e| TransportError::Settings(format!("zenoh {key} = {json}: {e}")))
        };
        set(&mut c, "mode", format!("\"{}\"", self.mode))?;
        set(&mut c, "scouting/multicast/enabled", "false".into())?;
        set(&mut c, "transport/shared_memory/enabled", self.shared_memory.to_string())?;
        set(&mut c, "transport/link/rx/max_message_size", ZENOH_MAX_MESSAGE_SIZE.to_string())?;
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
        if role == Role::Server || self.mode == "client" {
            // A server gives up, naming its master, instead of waiting for one forever.
            set(&mut c, "connect/timeout_ms", self.connect_timeout_ms.to_string())?;
            set(&mut c, "connect/exit_on_failure", "true".into())?;
        }
        if let Some(tls) = &self.tls {
            for (key, value) in tls.zenoh_keys() {
                set(&mut c, key, value)?;
            }
        }
        let dictionary = match &self.auth {
            Some(auth) => {
                let d = Dictionary::write(auth)?;
                set(&mut c, "transport/auth/usrpwd/user", serde_json::to_string(&auth.user).expect("a string"))?;
                set(&mut c, "transport/auth/usrpwd/password", serde_json::to_string(&auth.password).expect("a string"))?;
                set(
                    &mut c,
                    "transport/auth/usrpwd/dictionary_file",
                    serde_json::to_string(&d.file.display().to_string()).expect("a string"),
                )?;
                Some(d)
            }
            None => None,
        };
        if let Some(path) = &self.config_file {
            crate::zenoh_file::overlay(&mut c, path)?;
        }
        crate::zenoh_file::refuse_unbuilt_features(&c)?;
        for endpoint in crate::zenoh_file::endpoints(&c) {
            check_endpoint(&endpoint, self.tls.is_some() || crate::zenoh_file::has_tls(&c), self.allow_plaintext)?;
        }
        Ok((c, dictionary))
    }

    /// Where a server looks for its master (for error messages).
    pub fn master_endpoints(&self) -> Vec<String> {
        if self.mode == "peer" { vec![self.endpoint.clone()] } else { self.connect.clone() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn get(c: &zenoh::Config, key: &str) -> serde_json::Value {
        serde_json::from_str(&c.get_json(key).unwrap()).unwrap()
    }

    #[test]
    fn a_partial_config_file_keeps_mimics_safe_defaults_for_the_keys_it_leaves_out() {
        let dir = std::env::temp_dir().join(format!("mimic-settings-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("z.json5"), "{ transport: { link: { tx: { lease: 5000 } } }, scouting: { gossip: { enabled: false } } }")
            .unwrap();
        let t: toml::Table = toml::from_str("endpoint = \"tcp/127.0.0.1:17999\"\nconfig = \"z.json5\"").unwrap();
        let s = ZenohSettings::from_table(Some(&t), &dir).unwrap();
        let (c, _) = s.session_config(Role::Master).unwrap();
        assert_eq!(get(&c, "transport/link/tx/lease"), serde_json::json!(5000));
        assert_eq!(get(&c, "scouting/gossip/enabled"), serde_json::json!(false));
        assert_eq!(get(&c, "scouting/multicast/enabled"), serde_json::json!(false));
        assert_eq!(crate::zenoh_file::endpoints(&c), vec!["tcp/127.0.0.1:17999".to_string()]);
        assert_eq!(get(&c, "transport/link/rx/max_message_size"), serde_json::json!(ZENOH_MAX_MESSAGE_SIZE));
        let (server, _) = s.session_config(Role::Server).unwrap();
        assert_eq!(get(&server, "connect/exit_on_failure"), serde_json::json!(true));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
