//! The codec against the committed test vectors in `fmu-spec/wire/`.

use std::path::PathBuf;

use mimic_wire::samples::{self, Sample};
use mimic_wire::{Envelope, Reply, Request, decode, encode};
use serde_json::Value;

fn spec_file(name: &str) -> Vec<Value> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fmu-spec/wire").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap()
}

fn unhex(s: &str) -> Vec<u8> {
    assert_eq!(s.len() % 2, 0, "odd hex length");
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap()).collect()
}

fn field<'a>(v: &'a Value, key: &str) -> &'a str {
    v[key].as_str().unwrap_or_else(|| panic!("vector without '{key}': {v}"))
}

/// Decodes `bytes`, checks the JSON of the result, and re-encodes the JSON value.
fn check_one<B>(name: &str, bytes: &[u8], value: &Value)
where
    B: serde::Serialize + serde::de::DeserializeOwned + mimic_wire::codec::BodyKind + PartialEq + std::fmt::Debug,
{
    let decoded: Envelope<B> = decode(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(&serde_json::to_value(&decoded).unwrap(), value, "{name}: decoded value differs");
    let from_json: Envelope<B> = serde_json::from_value(value.clone()).unwrap();
    assert_eq!(from_json, decoded, "{name}: JSON value and bytes disagree");
    assert_eq!(encode(&from_json).unwrap(), bytes, "{name}: re-encoding differs");
}

#[test]
fn every_vector_decodes_to_its_value_and_encodes_byte_for_byte() {
    let vectors = spec_file("vectors.json");
    assert!(vectors.len() >= Request::NAMES.len() + Reply::NAMES.len());
    for v in &vectors {
        let (name, bytes) = (field(v, "name"), unhex(field(v, "hex")));
        match field(v, "kind") {
            "request" => check_one::<Request>(name, &bytes, &v["value"]),
            "reply" => check_one::<Reply>(name, &bytes, &v["value"]),
            other => panic!("{name}: unknown kind {other}"),
        }
    }
}

#[test]
fn vectors_file_is_what_the_samples_encode_to() {
    let vectors = spec_file("vectors.json");
    let samples = samples::all();
    let file: Vec<(&str, &str)> = vectors.iter().map(|v| (field(v, "name"), field(v, "hex"))).collect();
    let ours: Vec<(&str, String)> = samples
        .iter()
        .map(|(n, s)| {
            let bytes = match s {
                Sample::Request(m) => encode(m).unwrap(),
                Sample::Reply(m) => encode(m).unwrap(),
            };
            (*n, bytes.iter().map(|b| format!("{b:02x}")).collect())
        })
        .collect();
    let ours: Vec<(&str, &str)> = ours.iter().map(|(n, h)| (*n, h.as_str())).collect();
    assert_eq!(file, ours, "fmu-spec/wire/vectors.json is stale: cargo run -p mimic-wire --example gen_vectors");
}

#[test]
fn every_invalid_vector_is_rejected_with_its_class() {
    let invalid = spec_file("invalid.json");
    let garbled = samples::garbled();
    assert_eq!(invalid.len(), garbled.len(), "fmu-spec/wire/invalid.json is stale");
    for (v, g) in invalid.iter().zip(&garbled) {
        let (name, bytes) = (field(v, "name"), unhex(field(v, "hex")));
        assert_eq!((name, &bytes), (g.name, &g.bytes), "invalid.json is stale at {name}");
        assert_eq!(field(v, "error"), g.rejection.name());
        let err = match field(v, "kind") {
            "request" => decode::<Request>(&bytes).map(|_| ()).unwrap_err(),
            "reply" => decode::<Reply>(&bytes).map(|_| ()).unwrap_err(),
            other => panic!("{name}: unknown kind {other}"),
        };
        assert!(g.rejection.matches(&err), "{name}: expected {:?}, got {err:?}", g.rejection);
    }
}

/// The class name of a decode error, as in `corpus.json`.
fn class(e: &mimic_wire::WireError) -> &'static str {
    use mimic_wire::WireError as W;
    match e {
        W::Malformed { .. } => "malformed",
        W::VersionMismatch { .. } => "version_mismatch",
        W::Trailing { .. } => "trailing",
        W::TooLarge { .. } => "too_large",
        W::Encode(_) => "encode",
    }
}

fn verdict<B>(bytes: &[u8], expected: &Value, what: &str)
where
    B: serde::Serialize + serde::de::DeserializeOwned + mimic_wire::codec::BodyKind,
{
    match decode::<B>(bytes) {
        Err(e) => assert_eq!(class(&e), expected["class"], "{what}: {e}"),
        Ok(msg) => {
            assert_eq!(expected["class"], "ok", "{what}: decoded");
            if let Some(value) = expected.get("value") {
                assert_eq!(&serde_json::to_value(&msg).unwrap(), value, "{what}");
            }
            assert_eq!(encode(&msg).unwrap(), bytes, "{what}: not re-encoded exactly");
        }
    }
}

#[test]
fn fuzz_corpus_is_classified_as_recorded() {
    let corpus = spec_file("corpus.json");
    assert!(corpus.len() > 100, "corpus.json holds {} inputs", corpus.len());
    let accepted = corpus.iter().filter(|e| e["request"]["class"] == "ok" || e["reply"]["class"] == "ok").count();
    assert!(accepted > 20, "only {accepted} accepted inputs");
    for e in &corpus {
        let hex = field(e, "hex");
        let bytes = unhex(hex);
        verdict::<Request>(&bytes, &e["request"], &format!("request {hex}"));
        verdict::<Reply>(&bytes, &e["reply"], &format!("reply {hex}"));
    }
}
