//! Helpers of the security tests: certificates, the secured split oscillator, files.

#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};
use std::process::Command;

pub fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-security-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A CA and certificates for `names`, all valid for 127.0.0.1, in `dir`.
pub fn certs(dir: &Path, names: &[&str]) {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/make-certs.sh");
    let specs: Vec<String> = names.iter().map(|n| format!("{n}=IP:127.0.0.1,DNS:localhost")).collect();
    let out = Command::new(&script).arg(dir).args(&specs).output().expect("scripts/make-certs.sh runs (needs openssl)");
    assert!(out.status.success(), "make-certs: {}", String::from_utf8_lossy(&out.stderr));
}

/// The split oscillator with the mass served remotely over `zenoh` (the `[zenoh]` body).
pub fn msd(remote: bool, zenoh: &str) -> String {
    let remote = if remote { "remote = true\ntimeout_ms = 3000\nwait_ms = 20000\n" } else { "" };
    format!(
        r#"
[system]
name = "msd_secure"
stop = 0.5
step = 0.001
[[units]]
name = "mass"
kind = "msd_mass"
{remote}parameters = {{ m = 1.0, k = 10.0, c = 0.1, x0 = 1.0 }}
[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = {{ m = 1.5, k = 20.0, kc = 100.0, cc = 1.0 }}
[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
[[recorders]]
file = "msd.csv"
variables = ["mass.x", "mass.v", "coupled.F"]
{zenoh}"#
    )
}

pub fn secure_zenoh(port: u16, cert: &str, password_file: &str) -> String {
    format!(
        "[zenoh]\nendpoint = \"tls/127.0.0.1:{port}\"\nconnect_timeout_ms = 20000\n[zenoh.tls]\nroot_ca = \"certs/ca.pem\"\ncertificate = \"certs/{cert}.pem\"\nprivate_key = \"certs/{cert}.key\"\n[zenoh.auth]\nuser = \"lab\"\npassword_file = \"{password_file}\"\n"
    )
}

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}
