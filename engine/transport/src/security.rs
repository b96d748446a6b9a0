//! Link security of a system's Zenoh sessions: TLS (and mutual TLS) and user/password
//! authentication, through Zenoh's own `transport_tls` and `auth_usrpwd`, and the policy
//! that keeps plaintext off routable addresses.
//!
//! ```toml
//! [zenoh]
//! endpoint = "tls/10.0.0.1:7447"
//! [zenoh.tls]
//! root_ca = "certs/ca.pem"          # the CA that signed every node's certificate
//! certificate = "certs/node.pem"    # this node's certificate (listening, and for mutual TLS connecting)
//! private_key = "certs/node.key"
//! mutual = true                     # both sides present a certificate (default: true)
//! verify_name = true                # the listener's certificate must name its address (default: true)
//! [zenoh.auth]
//! user = "lab"
//! password_file = "secrets/zenoh"   # first line; or password_env = "MIMIC_ZENOH_PASSWORD"
//! ```
//!
//! The policy ([`check_endpoint`]): loopback and Unix sockets need nothing; a `tcp/` endpoint
//! on any other address is refused unless `allow_plaintext = true` says the network is
//! trusted; a `tls/` endpoint needs `[zenoh.tls]`; any other protocol is not compiled in.

use crate::error::TransportError;
use std::net::IpAddr;
use std::path::{Path, PathBuf};

/// The protocols mimic's Zenoh is built with.
pub const PROTOCOLS: [&str; 3] = ["tcp", "tls", "unixsock-stream"];

/// `[zenoh.tls]`: certificates for every `tls/` link of the system.
#[derive(Clone, Debug, PartialEq)]
pub struct TlsSettings {
    /// The certificate authority that signed the certificates of all nodes.
    pub root_ca: PathBuf,
    /// This node's certificate chain (PEM); needed to listen, and to connect under mutual TLS.
    pub certificate: Option<PathBuf>,
    /// The private key of `certificate` (PEM).
    pub private_key: Option<PathBuf>,
    /// Mutual TLS: a listener accepts only connectors that present a certificate of `root_ca`.
    pub mutual: bool,
    /// Whether a connector checks that the listener's certificate names the address it dialled.
    pub verify_name: bool,
}

/// `[zenoh.auth]`: Zenoh user/password authentication of every link.
#[derive(Clone, PartialEq)]
pub struct AuthSettings {
    /// The user every node of the system presents.
    pub user: String,
    /// Its password (read from `password_file` or `password_env`, never from the system file).
    pub password: String,
}

impl std::fmt::Debug for AuthSettings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AuthSettings").field("user", &self.user).field("password", &"<redacted>").finish()
    }
}

fn bad(msg: impl Into<String>) -> TransportError {
    TransportError::Settings(msg.into())
}

fn string(t: &toml::Table, table: &str, key: &str) -> Result<Option<String>, TransportError> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::String(s)) => Ok(Some(s.clone())),
        Some(_) => Err(bad(format!("[zenoh.{table}] {key}: expected a string"))),
    }
}

fn boolean(t: &toml::Table, table: &str, key: &str, default: bool) -> Result<bool, TransportError> {
    match t.get(key) {
        None => Ok(default),
        Some(toml::Value::Boolean(b)) => Ok(*b),
        Some(_) => Err(bad(format!("[zenoh.{table}] {key}: expected true or false"))),
    }
}

fn only_keys(t: &toml::Table, table: &str, keys: &[&str]) -> Result<(), TransportError> {
    match t.keys().find(|k| !keys.contains(&k.as_str())) {
        Some(k) => Err(bad(format!("[zenoh.{table}] unknown key '{k}'; keys: {}", keys.join(", ")))),
        None => Ok(()),
    }
}

/// A file the settings name: relative to the system file, and it must be readable now (so
/// a typo fails at start, naming the key, not at the first connection).
fn readable(base: &Path, table: &str, key: &str, file: &str) -> Result<PathBuf, TransportError> {
    let path = base.join(file);
    std::fs::File::open(&path).map_err(|e| bad(format!("[zenoh.{table}] {key} = \"{file}\": cannot read {}: {e}", path.display())))?;
    Ok(path)
}

impl TlsSettings {
    /// Reads `[zenoh.tls]`; file paths are relative to `base`.
    pub fn from_table(t: &toml::Table, base: &Path) -> Result<Self, TransportError> {
        only_keys(t, "tls", &["root_ca", "certificate", "private_key", "mutual", "verify_name"])?;
        let file = |key: &str| -> Result<Option<PathBuf>, TransportError> {
            string(t, "tls", key)?.map(|f| readable(base, "tls", key, &f)).transpose()
        };
        let root_ca = file("root_ca")?
            .ok_or_else(|| bad("[zenoh.tls] root_ca is required: the CA certificate (PEM) that signed the nodes' certificates"))?;
        let (certificate, private_key) = (file("certificate")?, file("private_key")?);
        if certificate.is_some() != private_key.is_some() {
            return Err(bad("[zenoh.tls] certificate and private_key go together: give both or neither"));
        }
        let mutual = boolean(t, "tls", "mutual", true)?;
        if mutual && certificate.is_none() {
            return Err(bad(
                "[zenoh.tls] mutual = true (the default) needs this node's certificate and private_key; set mutual = false for server-only certificates",
            ));
        }
        Ok(TlsSettings { root_ca, certificate, private_key, mutual, verify_name: boolean(t, "tls", "verify_name", true)? })
    }

    /// The `transport/link/tls` keys of Zenoh's configuration.
    pub(crate) fn zenoh_keys(&self) -> Vec<(&'static str, String)> {
        let path = |p: &Path| serde_json::to_string(&p.display().to_string()).expect("a string");
        let mut keys = vec![
            ("transport/link/tls/root_ca_certificate", path(&self.root_ca)),
            ("transport/link/tls/enable_mtls", self.mutual.to_string()),
            ("transport/link/tls/verify_name_on_connect", self.verify_name.to_string()),
        ];
        if let (Some(cert), Some(key)) = (&self.certificate, &self.private_key) {
            keys.extend([
                ("transport/link/tls/listen_certificate", path(cert)),
                ("transport/link/tls/listen_private_key", path(key)),
                ("transport/link/tls/connect_certificate", path(cert)),
                ("transport/link/tls/connect_private_key", path(key)),
            ]);
        }
        keys
    }
}

impl AuthSettings {
    /// Reads `[zenoh.auth]`; a `password_file` is relative to `base`.
    pub fn from_table(t: &toml::Table, base: &Path) -> Result<Self, TransportError> {
        if t.contains_key("password") {
            return Err(bad(
                "[zenoh.auth] password: a password does not belong in a system file (it is shared and versioned); use password_file = \"PATH\" or password_env = \"VARIABLE\"",
            ));
        }
        only_keys(t, "auth", &["user", "password_file", "password_env"])?;
        let user = string(t, "auth", "user")?.ok_or_else(|| bad("[zenoh.auth] user is required"))?;
        if user.is_empty() || user.contains(':') || user.contains('\n') {
            return Err(bad(format!("[zenoh.auth] user = {user:?}: must be non-empty, without ':' or line breaks")));
        }
        let password = match (string(t, "auth", "password_file")?, string(t, "auth", "password_env")?) {
            (Some(f), None) => {
                let path = readable(base, "auth", "password_file", &f)?;
                let text =
                    std::fs::read_to_string(&path).map_err(|e| bad(format!("[zenoh.auth] password_file {}: {e}", path.display())))?;
                text.lines().next().unwrap_or("").trim_end().to_string()
            }
            (None, Some(var)) => std::env::var(&var)
                .map_err(|_| bad(format!("[zenoh.auth] password_env = \"{var}\": the environment variable {var} is not set")))?,
            (Some(_), Some(_)) => return Err(bad("[zenoh.auth] give password_file or password_env, not both")),
            (None, None) => {
                return Err(bad("[zenoh.auth] a password is required: password_file = \"PATH\" or password_env = \"VARIABLE\""));
            }
        };
        if password.is_empty() || password.contains('\n') {
            return Err(bad("[zenoh.auth] the password is empty"));
        }
        Ok(AuthSettings { user, password })
    }
}

/// A user/password dictionary file for the listening side of `auth_usrpwd` (Zenoh reads
/// it while the session opens): private to this process (mode 0600 in a 0700 directory)
/// and removed when dropped.
pub(crate) struct Dictionary {
    dir: PathBuf,
    pub(crate) file: PathBuf,
}

impl Dictionary {
    pub(crate) fn write(auth: &AuthSettings) -> Result<Self, TransportError> {
        use std::io::Write;
        use std::os::unix::fs::{DirBuilderExt, OpenOptionsExt};
        static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("mimic-auth-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let err = |e: std::io::Error| bad(format!("cannot write the user/password dictionary under {}: {e}", dir.display()));
        std::fs::DirBuilder::new().mode(0o700).create(&dir).map_err(err)?;
        let file = dir.join("dictionary");
        let mut f = std::fs::OpenOptions::new().write(true).create_new(true).mode(0o600).open(&file).map_err(err)?;
        writeln!(f, "{}:{}", auth.user, auth.password).map_err(err)?;
        Ok(Dictionary { dir, file })
    }
}

impl Drop for Dictionary {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// Whether the host of an endpoint's address is this machine only.
fn is_loopback(host: &str) -> bool {
    let host = host.trim_start_matches('[').trim_end_matches(']');
    host == "localhost" || host.parse::<IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

/// Checks one endpoint (`proto/address[?config][#metadata]`) against the policy: the
/// protocol is compiled in; `tls/` has certificates; `tcp/` off loopback needs TLS instead
/// or `allow_plaintext`.
pub fn check_endpoint(endpoint: &str, tls: bool, allow_plaintext: bool) -> Result<(), TransportError> {
    let (proto, rest) = endpoint
        .split_once('/')
        .ok_or_else(|| bad(format!("zenoh endpoint \"{endpoint}\": expected PROTOCOL/ADDRESS, e.g. tcp/127.0.0.1:7447")))?;
    if !PROTOCOLS.contains(&proto) {
        return Err(bad(format!(
            "zenoh endpoint \"{endpoint}\": protocol '{proto}' is not built into mimic (it has: {})",
            PROTOCOLS.join(", ")
        )));
    }
    let address = rest.split(['?', '#']).next().unwrap_or(rest);
    let host = address.rsplit_once(':').map_or(address, |(h, _)| h);
    match proto {
        "unixsock-stream" => Ok(()),
        "tls" if !tls => Err(bad(format!(
            "zenoh endpoint \"{endpoint}\" is TLS but the system has no [zenoh.tls] table; add root_ca, certificate and private_key (docs/distributed.md, Security)"
        ))),
        "tls" => Ok(()),
        _ if is_loopback(host) || allow_plaintext => Ok(()),
        _ => Err(bad(format!(
            "zenoh endpoint \"{endpoint}\" would carry the run unencrypted and unauthenticated on a routable address; use \"tls/{address}\" with a [zenoh.tls] table (and [zenoh.auth]), or, on a network you trust, set allow_plaintext = true in [zenoh] (docs/distributed.md, Security)"
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_and_unix_sockets_need_nothing_else_is_refused_in_plaintext() {
        for ok in ["tcp/127.0.0.1:7447", "tcp/[::1]:7447", "tcp/localhost:7447", "unixsock-stream//tmp/m.sock", "tcp/127.0.0.5:1?so=1"] {
            check_endpoint(ok, false, false).unwrap_or_else(|e| panic!("{ok}: {e}"));
        }
        for open in ["tcp/10.0.0.1:7447", "tcp/0.0.0.0:7447", "tcp/[::]:7447", "tcp/lab-host:7447"] {
            let e = check_endpoint(open, false, false).unwrap_err().to_string();
            assert!(e.contains("allow_plaintext") && e.contains(open), "{e}");
            check_endpoint(open, false, true).unwrap();
        }
        assert!(check_endpoint("tls/10.0.0.1:7447", false, false).unwrap_err().to_string().contains("[zenoh.tls]"));
        check_endpoint("tls/10.0.0.1:7447", true, false).unwrap();
        let e = check_endpoint("quic/10.0.0.1:7447", true, true).unwrap_err().to_string();
        assert!(e.contains("'quic' is not built into mimic"), "{e}");
        assert!(check_endpoint("10.0.0.1:7447", false, false).is_err());
    }

    #[test]
    fn passwords_stay_out_of_system_files_and_out_of_debug_output() {
        let t: toml::Table = toml::from_str("user = \"lab\"\npassword = \"x\"").unwrap();
        assert!(AuthSettings::from_table(&t, Path::new(".")).unwrap_err().to_string().contains("password_file"));
        // SAFETY: a variable only this test reads.
        unsafe { std::env::set_var("MIMIC_TEST_AUTH_PW", "s3cret") };
        let t: toml::Table = toml::from_str("user = \"lab\"\npassword_env = \"MIMIC_TEST_AUTH_PW\"").unwrap();
        let a = AuthSettings::from_table(&t, Path::new(".")).unwrap();
        assert_eq!(a.password, "s3cret");
        assert!(!format!("{a:?}").contains("s3cret"));
        let d = Dictionary::write(&a).unwrap();
        assert_eq!(std::fs::read_to_string(&d.file).unwrap(), "lab:s3cret\n");
        let file = d.file.clone();
        drop(d);
        assert!(!file.exists());
    }

    #[test]
    fn tls_files_must_exist_and_mutual_needs_a_certificate() {
        let dir = std::env::temp_dir().join(format!("mimic-tls-settings-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("ca.pem"), "x").unwrap();
        let t: toml::Table = toml::from_str("root_ca = \"missing.pem\"").unwrap();
        assert!(TlsSettings::from_table(&t, &dir).unwrap_err().to_string().contains("root_ca = \"missing.pem\""));
        let t: toml::Table = toml::from_str("root_ca = \"ca.pem\"").unwrap();
        assert!(TlsSettings::from_table(&t, &dir).unwrap_err().to_string().contains("mutual"));
        let t: toml::Table = toml::from_str("root_ca = \"ca.pem\"\nmutual = false").unwrap();
        let s = TlsSettings::from_table(&t, &dir).unwrap();
        assert!(!s.mutual && s.certificate.is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
