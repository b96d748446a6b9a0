//! Transport failures.

#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    #[error("{0}")]
    Settings(String),
    #[error("zenoh: {0}")]
    Zenoh(String),
    #[error("{0}")]
    Keys(#[from] mimic_wire::keys::KeyError),
    #[error("{0}")]
    Wire(#[from] mimic_wire::WireError),
    #[error("no unit answers on '{key}' after {waited_ms} ms (is `mimic serve` running for it?)")]
    NoUnit { key: String, waited_ms: u64 },
    #[error("unit at '{key}': {message}")]
    Handshake { key: String, message: String },
}

pub(crate) fn zerr(e: impl std::fmt::Display) -> TransportError {
    TransportError::Zenoh(e.to_string())
}
