//! Why a message could not be encoded or decoded.

/// A codec failure. Every decode failure names what was wrong, so a transport can log it
/// and answer with a [`crate::Reply::Error`] instead of guessing.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WireError {
    /// The bytes are not a valid message of the expected kind: truncated, an unknown enum
    /// tag, a bool or Option tag other than 0 or 1, invalid UTF-8 in a string, ...
    #[error("malformed {kind} message: {detail}")]
    Malformed { kind: &'static str, detail: String },
    /// The peer speaks another protocol version; nothing after the version was decoded.
    #[error("protocol version mismatch: we speak version {ours}, the peer sent version {theirs}")]
    VersionMismatch { ours: u32, theirs: u32 },
    /// The message is longer than [`crate::MAX_MESSAGE_LEN`].
    #[error("message of {size} bytes exceeds the {limit}-byte limit")]
    TooLarge { size: usize, limit: usize },
    /// A complete message was decoded but bytes were left over.
    #[error("{kind} message ends after {consumed} of {len} bytes: {} trailing bytes", len - consumed)]
    Trailing { kind: &'static str, consumed: usize, len: usize },
    /// The encoder refused the value (only possible for types outside this crate's messages).
    #[error("cannot encode message: {0}")]
    Encode(String),
}
