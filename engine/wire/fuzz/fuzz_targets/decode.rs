//! Decodes arbitrary bytes as a request and as a reply. Decoding must never panic, and
//! whatever decodes must re-encode to exactly the input (the encoding is canonical).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mimic_wire::{PROTOCOL_VERSION, Reply, Request, decode, encode};

fuzz_target!(|data: &[u8]| {
    // The first input byte decides whether the version is forced to ours, so half the
    // inputs get past the version check into the body decoder.
    let Some((&switch, rest)) = data.split_first() else {
        return;
    };
    let mut bytes = rest.to_vec();
    if switch & 1 == 1 && bytes.len() >= 4 {
        bytes[0..4].copy_from_slice(&PROTOCOL_VERSION.to_le_bytes());
    }
    if let Ok(msg) = decode::<Request>(&bytes) {
        assert_eq!(encode(&msg).expect("a decoded request encodes"), bytes);
    }
    if let Ok(msg) = decode::<Reply>(&bytes) {
        assert_eq!(encode(&msg).expect("a decoded reply encodes"), bytes);
    }
});
