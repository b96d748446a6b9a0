//! A unit server answers garbled, newer-version and hostile requests (a huge state slot,
//! millions of variable ids, a payload past the wire limit) with clear errors or drops
//! them, and keeps serving; an unclaimed server answers nothing but `Hello`; the proxy
//! refuses a server that speaks a newer protocol.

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
    // An unclaimed server refuses everything but Hello.
    let free = loop {
        match mimic_transport::free_servers(&master, &keys).unwrap().pop() {
            Some(k) => break k,
            None => std::thread::sleep(Duration::from_millis(20)),
        }
    };
    match ask(&master, &free.rpc, encode(&Envelope::new(1, Request::Describe)).unwrap()) {
        Reply::Error { message, .. } => assert!(message.contains("serves no run yet"), "{message}"),
        other => panic!("expected an error reply, got {other:?}"),
    }
    let _master_token = mimic_transport::master_token(&master, "faults", "run-1").unwrap();
    let mut proxy = RemoteUnit::connect(&master, keys.clone(), "run-1", RemoteOptions::default()).expect("server up");
    // Claimed, it refuses another master's Hello on its free keys at once.
    let late = Request::Hello { protocol_version: PROTOCOL_VERSION, system: "faults".into(), unit: "d".into(), run: "run-2".into() };
    match ask(&master, &free.rpc, encode(&Envelope::new(1, late)).unwrap()) {
        Reply::Error { message, .. } => assert!(message.contains("already serves run run-1"), "{message}"),
        other => panic!("expected an error reply, got {other:?}"),
    }
    let keys = keys.for_run("run-1").unwrap();

    let mut bytes = PROTOCOL_VERSION.to_le_bytes().to_vec();
    bytes.extend([7, 0, 0, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff]);
    let garbled = ask(&master, &keys.rpc, bytes);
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
    // Hostile requests: bounded before anything is allocated for them.
    match ask(&master, &keys.rpc, encode(&Envelope::new(10, Request::SaveState { slot: u32::MAX })).unwrap()) {
        Reply::Error { message, .. } => assert!(message.contains("state slot 4294967295 is out of range"), "{message}"),
        other => panic!("expected an error reply, got {other:?}"),
    }
    let millions = mimic_wire::TypedRefs { f64: (0..4_000_000).map(mimic_cosim::ValueRef).collect(), ..Default::default() };
    match ask(&master, &keys.rpc, encode(&Envelope::new(11, Request::Get(millions))).unwrap()) {
        Reply::Error { message, .. } => assert!(message.contains("value reference"), "{message}"),
        other => panic!("expected an error reply, got {other:?}"),
    }
    // 64 MiB: Zenoh's own limit (the wire limit plus framing) drops it before the server.
    let rx = master.get(&keys.rpc).payload(vec![0u8; 64 << 20]).timeout(Duration::from_secs(3)).wait().unwrap();
    assert!(rx.recv().map(|r| r.into_result().is_err()).unwrap_or(true), "a 64 MiB request must not be answered as valid");
    let hwm = std::fs::read_to_string("/proc/self/status").unwrap();
    let hwm_kb: u64 = hwm.lines().find(|l| l.starts_with("VmHWM")).and_then(|l| l.split_whitespace().nth(1)).unwrap().parse().unwrap();
    assert!(hwm_kb < 1024 * 1024, "peak memory {hwm_kb} kB: the hostile requests were not bounded");
    // The server still works after refusing them all.
    use mimic_cosim::Unit;
    assert_eq!(proxy.description().model_name, "delay");
    proxy.terminate().unwrap();
}

#[test]
fn a_server_speaking_a_newer_protocol_is_refused_by_the_proxy() {
    let port = 17472;
    let master = mimic_transport::open(&settings(port), Role::Master).unwrap();
    let keys = UnitKeys::new("faults", "future").unwrap();
    let k = keys.free("future-server").unwrap();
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
    let err = match RemoteUnit::connect(&master, keys, "run-1", RemoteOptions::default()) {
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
