//! Writes the test vectors of the wire protocol:
//! `fmu-spec/wire/vectors.json` (every sample message: name, kind, hex, JSON value) and
//! `fmu-spec/wire/invalid.json` (garbled messages and the error class they must raise).
//!
//! `cargo run -p mimic-wire --example gen_vectors [OUT_DIR]`

use std::path::PathBuf;

use mimic_wire::samples::{self, Sample};
use serde_json::{Value, json};

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = match std::env::args().nth(1) {
        Some(dir) => PathBuf::from(dir),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fmu-spec/wire"),
    };
    std::fs::create_dir_all(&out)?;

    let mut valid = Vec::new();
    for (name, sample) in samples::all() {
        let (bytes, value) = match &sample {
            Sample::Request(m) => (mimic_wire::encode(m)?, serde_json::to_value(m)?),
            Sample::Reply(m) => (mimic_wire::encode(m)?, serde_json::to_value(m)?),
        };
        valid.push(json!({ "name": name, "kind": sample.kind(), "hex": hex(&bytes), "value": value }));
    }
    let invalid: Vec<Value> = samples::garbled()
        .into_iter()
        .map(|g| json!({ "name": g.name, "kind": g.kind, "hex": hex(&g.bytes), "error": g.rejection.name() }))
        .collect();

    for (file, list) in [("vectors.json", &valid), ("invalid.json", &invalid)] {
        let path = out.join(file);
        std::fs::write(&path, serde_json::to_string_pretty(list)? + "\n")?;
        println!("wrote {} entries to {}", list.len(), path.display());
    }
    Ok(())
}
