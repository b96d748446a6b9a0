//! A unit server answers garbled and newer-version requests with clear errors, and the
//! proxy refuses a server that speaks a newer protocol.

use mimic_cosim::Registry;
use mimic_transport::{RemoteOptions, RemoteUnit, Role, ZenohSettings};
use mimic_wire::keys::UnitKeys;
use mimic_wire::{Envelope, PROTOCOL_VERSION, Reply, Request, decode, encode};
use std::time::Duration;
use zenoh::Wait;

fn settings(port: u16) -> ZenohSettings {
    ZenohSettings { endpoint: format!("tcp/127.0.0.1:{port}"), ..Default::default() }
}

/// Sends raw bytes to `key` and decodes the reply.
fn ask(session: &zenoh::Session, key: &str, bytes: Vec<u8>) -> Reply {
    let rx = session.get(key).payload(bytes).timeout(Duration::from_secs(3)).wait().unwrap();
    let reply = rx.recv().expect("a reply");
    let sample = reply.into_result().expect("ok reply");
    decode::<Reply>(&sample.payload().to_bytes()).expect("a well-formed reply").body
}

#[test]
fn garbled_and_newer_version_requests_are_refused_with_their_reason() {
    let port = 17471;
    let master = mimic_transport::open(&settings(port), Role::Master).unwrap();
    let keys = UnitKeys::new("faults", "d").unwrap();
    let server_keys = keys.clone();
    std::thread::spawn(move || {
        let registry = Registry::with_reference_units();
        let kind = registry.get("delay").unwrap();
        let ctx = mimic_cosim::UnitContext { system: "faults".into(), name: "d".into(), system_file: None };
        let unit = (kind.factory)(&ctx, &mimic_cosim::Params::default()).unwrap();
        let session = mimic_transport::open(&settings(port), Role::Server).unwrap();
        let _ = mimic_transport::serve(&session, &server_keys, unit);
    });
    // Wait for the server through the proxy, which also checks the handshake.
    let mut proxy = RemoteUnit::connect(&master, keys.clone(), RemoteOptions::default()).expect("server up");

    let garbled = ask(&master, &keys.rpc, vec![1, 0, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff]);
    match garbled {
        Reply::Error { message, .. } => assert!(message.starts_with("garbled request refused: malformed"), "{message}"),
        other => panic!("expected an error reply, got {other:?}"),
    }
    let mut newer = encode(&Envelope::new(9, Request::Describe)).unwrap();
    newer[..4].copy_from_slice(&(PROTOCOL_VERSION + 1).to_le_bytes());
    match ask(&master, &keys.rpc, newer) {
        Reply::Error { message, .. } => assert_eq!(
            message,
            format!(
                "protocol version mismatch: this unit speaks version {PROTOCOL_VERSION}, the master sent version {}",
                PROTOCOL_VERSION + 1
            )
        ),
        other => panic!("expected an error reply, got {other:?}"),
    }
    // The server still works after refusing both.
    use mimic_cosim::Unit;
    assert_eq!(proxy.description().model_name, "delay");
    proxy.terminate().unwrap();
}

#[test]
fn a_server_speaking_a_newer_protocol_is_refused_by_the_proxy() {
    let port = 17472;
    let master = mimic_transport::open(&settings(port), Role::Master).unwrap();
    let keys = UnitKeys::new("faults", "future").unwrap();
    let k = keys.clone();
    std::thread::spawn(move || {
        // A hand-made server from the future: it answers every request with version + 1.
        let session = mimic_transport::open(&settings(port), Role::Server).unwrap();
        let q = session.declare_queryable(&k.rpc).wait().unwrap();
        let _token = session.liveliness().declare_token(&k.alive).wait().unwrap();
        while let Ok(query) = q.recv() {
            let mut bytes = encode(&Envelope::new(1, Reply::Ok)).unwrap();
            bytes[..4].copy_from_slice(&(PROTOCOL_VERSION + 1).to_le_bytes());
            query.reply(&k.rpc, bytes).wait().unwrap();
        }
    });
    let err = match RemoteUnit::connect(&master, keys, RemoteOptions::default()) {
        Ok(_) => panic!("a newer server must be refused"),
        Err(e) => e.to_string(),
    };
    assert!(
        err.contains(&format!(
            "protocol version mismatch: we speak version {PROTOCOL_VERSION}, the peer sent version {}",
            PROTOCOL_VERSION + 1
        )),
        "{err}"
    );
}
