//! Secured links over real Zenoh sessions: mutual TLS with user/password authentication
//! gives the local results; plaintext on a routable address, an unbuilt protocol or
//! security feature, and a password written into the system file are refused when the
//! file is read (`security_refused.rs`: wrong password, foreign CA). Certificates are made
//! by `scripts/make-certs.sh` (openssl) in the test.

mod common;

use common::{certs, msd, secure_zenoh, temp_dir, write};
use mimic_cosim::{Registry, system};
use mimic_transport::{LazySession, Role, ZenohSettings};
use std::path::{Path, PathBuf};

/// The tests of this file take turns: several TLS sessions opening and failing at once in
/// one process were seen to interfere (a refused connect reported as open, a run stalled;
/// never with one test at a time, and a real node has one session per process).
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn turn() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner())
}

fn registry(settings: &ZenohSettings, role: Role) -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_transport::register(&mut r, LazySession::new(settings.clone(), role));
    r
}

/// Serves `mass` of the system file `path` (its own settings), in a thread.
fn serve_in_thread(path: PathBuf) -> std::thread::JoinHandle<Result<(), String>> {
    std::thread::spawn(move || {
        let settings = ZenohSettings::from_system_file(&path).map_err(|e| e.to_string())?;
        let reg = registry(&settings, Role::Server);
        let (system, instance) = system::instantiate_unit(&path, &reg, "mass").map_err(|e| e.to_string())?;
        let keys = mimic_wire::keys::UnitKeys::new(&system, "mass").unwrap();
        let session = mimic_transport::open(&settings, Role::Server).map_err(|e| e.to_string())?;
        mimic_transport::serve(&session, &keys, instance).map(drop).map_err(|e| e.to_string())
    })
}

fn run_master(path: &Path, out: &Path) -> Result<String, String> {
    let settings = ZenohSettings::from_system_file(path).map_err(|e| e.to_string())?;
    let mut m = system::load(path, &registry(&settings, Role::Master)).map_err(|e| e.to_string())?;
    m.run(out, false).map_err(|e| e.to_string())?;
    Ok(std::fs::read_to_string(out.join("msd.csv")).unwrap())
}

#[test]
fn mutual_tls_with_a_password_gives_the_local_results_to_the_last_bit() {
    zenoh::try_init_log_from_env();
    let _turn = turn();
    let dir = temp_dir("mtls");
    certs(&dir.join("certs"), &["master", "unit"]);
    std::fs::write(dir.join("password"), "correct horse battery staple\n").unwrap();
    let port = 17491;
    let master = write(&dir, "master.toml", &msd(true, &secure_zenoh(port, "master", "password")));
    let unit = write(&dir, "unit.toml", &msd(true, &secure_zenoh(port, "unit", "password")));
    let server = serve_in_thread(unit);
    let remote = run_master(&master, &dir.join("out"));
    let served = server.join().unwrap();
    let (remote, ()) = (remote.unwrap(), served.unwrap());
    let local = run_master(&write(&dir, "local.toml", &msd(false, "")), &dir.join("local")).unwrap();
    assert_eq!(local.lines().count(), 502);
    assert!(remote == local, "results over mutual TLS differ from the local run");
}

#[test]
fn plaintext_on_a_routable_address_unbuilt_features_and_inline_passwords_are_refused_when_read() {
    let _turn = turn();
    let dir = temp_dir("policy");
    let refused = |zenoh: &str| -> String {
        let path = write(&dir, "system.toml", &msd(true, zenoh));
        ZenohSettings::from_system_file(&path).unwrap_err().to_string()
    };
    let e = refused("[zenoh]\nendpoint = \"tcp/10.1.2.3:7447\"\n");
    assert!(e.contains("system.toml") && e.contains("tcp/10.1.2.3:7447") && e.contains("allow_plaintext"), "{e}");
    let e = refused("[zenoh]\nlisten = [\"tcp/0.0.0.0:7448\"]\n");
    assert!(e.contains("tcp/0.0.0.0:7448"), "{e}");
    let e = refused("[zenoh]\nendpoint = \"tls/10.1.2.3:7447\"\n");
    assert!(e.contains("[zenoh.tls]"), "{e}");
    let e = refused("[zenoh]\nendpoint = \"quic/10.1.2.3:7447\"\n");
    assert!(e.contains("'quic' is not built into mimic"), "{e}");
    let e = refused("[zenoh.auth]\nuser = \"lab\"\npassword = \"hunter2\"\n");
    assert!(e.contains("password_file") && !e.contains("hunter2"), "{e}");
    std::fs::write(dir.join("pubkey.json5"), "{ transport: { auth: { pubkey: { public_key_file: \"k.pem\" } } } }").unwrap();
    let e = refused("[zenoh]\nconfig = \"pubkey.json5\"\n");
    assert!(e.contains("public-key authentication") && e.contains("pubkey.json5") || e.contains("public_key_file"), "{e}");
    // A partial config file that opens a routable plaintext listener is refused the same way.
    std::fs::write(dir.join("open.json5"), "{ listen: { endpoints: [\"tcp/0.0.0.0:17483\"] } }").unwrap();
    let e = refused("[zenoh]\nconfig = \"open.json5\"\n");
    assert!(e.contains("tcp/0.0.0.0:17483") && e.contains("allow_plaintext"), "{e}");
    // A trusted network is the user's explicit choice.
    let path = write(&dir, "system.toml", &msd(true, "[zenoh]\nendpoint = \"tcp/10.1.2.3:7447\"\nallow_plaintext = true\n"));
    ZenohSettings::from_system_file(&path).unwrap();
}

#[test]
fn a_partial_zenoh_config_file_is_merged_over_the_safe_defaults() {
    let _turn = turn();
    let dir = temp_dir("merge");
    // The file only changes a timeout: scouting stays off, the master stays on loopback.
    std::fs::write(dir.join("zenoh.json5"), "{ transport: { link: { tx: { lease: 5000 } } } }").unwrap();
    let port = 17494;
    let text = msd(true, &format!("[zenoh]\nendpoint = \"tcp/127.0.0.1:{port}\"\nconfig = \"zenoh.json5\"\n"));
    let path = write(&dir, "master.toml", &text);
    let unit = write(&dir, "unit.toml", &text);
    let server = serve_in_thread(unit);
    let remote = run_master(&path, &dir.join("out")).unwrap();
    server.join().unwrap().unwrap();
    assert_eq!(remote.lines().count(), 502);
}
