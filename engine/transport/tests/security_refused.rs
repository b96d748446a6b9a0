//! A wrong password or a certificate of another CA fails at connect, naming what to check
//! (in its own test binary: failed TLS opens leave Zenoh tasks behind that were seen to
//! stall another test's TLS run in the same process).

mod common;

use common::{certs, msd, secure_zenoh, temp_dir, write};
use mimic_transport::{Role, TransportError, ZenohSettings};

#[test]
fn a_wrong_password_or_a_foreign_certificate_fails_at_connect_naming_what_to_check() {
    let dir = temp_dir("refused");
    certs(&dir.join("certs"), &["master", "unit"]);
    certs(&dir.join("other/certs"), &["unit"]);
    std::fs::write(dir.join("password"), "right\n").unwrap();
    std::fs::write(dir.join("wrong"), "wrong\n").unwrap();
    std::fs::write(dir.join("other/password"), "right\n").unwrap();
    let port = 17492;
    let master =
        ZenohSettings::from_system_file(&write(&dir, "master.toml", &msd(true, &secure_zenoh(port, "master", "password")))).unwrap();
    let _listening = mimic_transport::open(&master, Role::Master).expect("the master listens");
    let short = |text: String| text.replace("connect_timeout_ms = 20000", "connect_timeout_ms = 1500");
    let wrong_password = write(&dir, "wrong.toml", &short(msd(true, &secure_zenoh(port, "unit", "wrong"))));
    let foreign_ca = write(&dir.join("other"), "unit.toml", &short(msd(true, &secure_zenoh(port, "unit", "password"))));
    for (what, path) in [("wrong password", wrong_password), ("certificate of another CA", foreign_ca)] {
        let settings = ZenohSettings::from_system_file(&path).unwrap();
        let err = mimic_transport::open(&settings, Role::Server).map(drop).unwrap_err();
        assert!(matches!(err, TransportError::Connect { .. }), "{what}: {err}");
        let text = err.to_string();
        assert!(text.contains("tls/127.0.0.1:17492") && text.contains("same CA") && text.contains("password"), "{what}: {text}");
    }
}
