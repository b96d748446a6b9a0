//! Turns a fuzz corpus into a differential test file: for every input, how a request
//! decoder and a reply decoder must classify it (`ok`, `malformed`, `version_mismatch`,
//! `trailing`, `too_large`) and, where JSON can hold it exactly, the decoded value.
//!
//! `cargo run -p mimic-wire --example classify_corpus -- engine/wire/fuzz/corpus/decode > fmu-spec/wire/corpus.json`
//!
//! Inputs are transformed as the fuzz target does (the first byte, when odd, forces the
//! version to ours); duplicates are dropped and the list is sorted by hex.

use std::collections::BTreeSet;

use mimic_wire::codec::BodyKind;
use mimic_wire::{Envelope, PROTOCOL_VERSION, Reply, Request, WireError, decode, encode};
use serde::{Serialize, de::DeserializeOwned};
use serde_json::{Value, json};

/// The class name of a decode result.
fn class(e: &WireError) -> &'static str {
    match e {
        WireError::Malformed { .. } => "malformed",
        WireError::VersionMismatch { .. } => "version_mismatch",
        WireError::Trailing { .. } => "trailing",
        WireError::TooLarge { .. } => "too_large",
        WireError::Encode(_) => unreachable!("decode never reports an encode error"),
    }
}

/// `{"class": ..}` plus `"value"` when the JSON form re-encodes to the same bytes
/// (it cannot for NaN or infinite f64).
fn verdict<B: Serialize + DeserializeOwned + BodyKind>(bytes: &[u8]) -> Value {
    match decode::<B>(bytes) {
        Err(e) => json!({ "class": class(&e) }),
        Ok(msg) => {
            let value = serde_json::to_value(&msg).expect("messages have a JSON form");
            let exact =
                serde_json::from_value::<Envelope<B>>(value.clone()).ok().and_then(|m| encode(&m).ok()).is_some_and(|again| again == bytes);
            if exact { json!({ "class": "ok", "value": value }) } else { json!({ "class": "ok" }) }
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args().nth(1).ok_or("usage: classify_corpus CORPUS_DIR")?;
    let mut inputs = BTreeSet::new();
    for entry in std::fs::read_dir(dir)? {
        let data = std::fs::read(entry?.path())?;
        let Some((&switch, rest)) = data.split_first() else {
            continue;
        };
        let mut bytes = rest.to_vec();
        if switch & 1 == 1 && bytes.len() >= 4 {
            bytes[0..4].copy_from_slice(&PROTOCOL_VERSION.to_le_bytes());
        }
        inputs.insert(bytes);
    }
    // One entry per line, so a regenerated file diffs readably.
    let mut lines = Vec::with_capacity(inputs.len());
    for b in &inputs {
        let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
        let entry = json!({ "hex": hex, "request": verdict::<Request>(b), "reply": verdict::<Reply>(b) });
        lines.push(serde_json::to_string(&entry)?);
    }
    println!("[\n{}\n]", lines.join(",\n"));
    Ok(())
}
