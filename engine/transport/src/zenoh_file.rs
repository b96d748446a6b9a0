//! A standard Zenoh configuration file (JSON5), merged over mimic's own configuration key by
//! key, and the questions the security policy asks of the result.

use crate::error::TransportError;
use serde_json::Value;
use std::path::Path;

fn bad(msg: String) -> TransportError {
    TransportError::Settings(msg)
}

/// Applies every key `file` sets over `config` (leaves win; a table the file gives is
/// applied key by key, so the keys it leaves out keep mimic's values: scouting stays off,
/// the listener stays where mimic put it).
pub fn overlay(config: &mut zenoh::Config, file: &Path) -> Result<(), TransportError> {
    let shown = file.display();
    let text = std::fs::read_to_string(file).map_err(|e| bad(format!("zenoh config {shown}: {e}")))?;
    let value: Value = json5::from_str(&text).map_err(|e| bad(format!("zenoh config {shown}: not JSON5: {e}")))?;
    let Value::Object(top) = value else { return Err(bad(format!("zenoh config {shown}: expected an object at the top"))) };
    for (key, v) in &top {
        apply(config, key, v).map_err(|e| bad(format!("zenoh config {shown}: {e}")))?;
    }
    Ok(())
}

/// Inserts `value` at `key`: an object child by child, falling back to the whole object
/// where Zenoh's schema takes it only as one value (e.g. a per-mode table).
fn apply(config: &mut zenoh::Config, key: &str, value: &Value) -> Result<(), String> {
    if let Value::Object(map) = value
        && !map.is_empty()
    {
        let children: Result<(), String> = map.iter().try_for_each(|(k, v)| apply(config, &format!("{key}/{k}"), v));
        return match children {
            Ok(()) => Ok(()),
            Err(child) => config.insert_json5(key, &value.to_string()).map_err(|_| child),
        };
    }
    config.insert_json5(key, &value.to_string()).map_err(|e| format!("key {key} = {value}: {e}"))
}

fn json(config: &zenoh::Config, key: &str) -> Value {
    config.get_json(key).ok().and_then(|s| serde_json::from_str(&s).ok()).unwrap_or(Value::Null)
}

fn strings(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) => out.push(s.clone()),
        Value::Array(a) => a.iter().for_each(|x| strings(x, out)),
        Value::Object(m) => m.values().for_each(|x| strings(x, out)),
        _ => {}
    }
}

/// Every endpoint the configuration listens on or connects to (in any mode's list).
pub fn endpoints(config: &zenoh::Config) -> Vec<String> {
    let mut out = Vec::new();
    strings(&json(config, "listen/endpoints"), &mut out);
    strings(&json(config, "connect/endpoints"), &mut out);
    out
}

/// Whether the configuration carries TLS certificates (from mimic's `[zenoh.tls]` or the file).
pub fn has_tls(config: &zenoh::Config) -> bool {
    !json(config, "transport/link/tls/root_ca_certificate").is_null() || !json(config, "transport/link/tls/listen_certificate").is_null()
}

/// Refuses a configuration that asks for a security feature this build of Zenoh does not
/// have: Zenoh would ignore it and run unprotected.
pub fn refuse_unbuilt_features(config: &zenoh::Config) -> Result<(), TransportError> {
    for key in ["public_key_pem", "private_key_pem", "public_key_file", "private_key_file", "known_keys_file"] {
        if !json(config, &format!("transport/auth/pubkey/{key}")).is_null() {
            return Err(bad(format!(
                "zenoh config asks for public-key authentication (transport/auth/pubkey/{key}), which mimic is not built with; use mutual TLS ([zenoh.tls]) or user/password ([zenoh.auth])"
            )));
        }
    }
    Ok(())
}
