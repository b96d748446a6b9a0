//! Transport failures.

/// Why a remote unit cannot be set up or served.
#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    /// The `[zenoh]` settings are wrong or refused by the security policy.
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
    /// A claimed server's master is gone (its liveliness token vanished, or never appeared).
    #[error(
        "the master of run {run} of system '{system}' is gone ({}): this server ends instead of waiting for it",
        if *seen { format!("its liveliness token '{token}' disappeared: killed, or cut off longer than the Zenoh lease") } else { format!("its liveliness token '{token}' never appeared") }
    )]
    MasterLost { system: String, run: String, token: String, seen: bool },
    /// A server or client found no peer to talk to: none listening, or the link refused.
    #[error(
        "cannot reach the master at {endpoints} within {waited_ms} ms (is `mimic run` started, and listening there?{}): {message}",
        if *secured { " Do both sides use certificates from the same CA, and the same user and password?" } else { "" }
    )]
    Connect { endpoints: String, waited_ms: u64, secured: bool, message: String },
}

pub(crate) fn zerr(e: impl std::fmt::Display) -> TransportError {
    TransportError::Zenoh(e.to_string())
}
