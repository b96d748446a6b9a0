//! Encoding and decoding under the one fixed bincode configuration.

use bincode::config::{Configuration, Fixint, Limit, LittleEndian};
use bincode::error::DecodeError;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::WireError;
use crate::{Envelope, MAX_MESSAGE_LEN, PROTOCOL_VERSION, Reply, Request};

/// The bincode configuration of the wire: little-endian, fixed-width integers (a u32 is 4
/// bytes, a u64 or a length 8), and a 16 MiB limit on what a decode may claim.
pub type WireConfig = Configuration<LittleEndian, Fixint, Limit<MAX_MESSAGE_LEN>>;

/// The one configuration every encode and decode uses.
pub const fn config() -> WireConfig {
    bincode::config::standard().with_little_endian().with_fixed_int_encoding().with_limit::<MAX_MESSAGE_LEN>()
}

/// The name of a message body in error messages ("request", "reply").
pub trait BodyKind {
    const KIND: &'static str;
}

impl BodyKind for Request {
    const KIND: &'static str = "request";
}

impl BodyKind for Reply {
    const KIND: &'static str = "reply";
}

/// Encodes `msg` into `buf`, replacing its contents, and returns the encoded length.
///
/// The buffer's capacity is reused: once it has grown to the largest message of a run,
/// encoding the step messages allocates nothing.
pub fn encode_into<B: Serialize>(msg: &Envelope<B>, buf: &mut Vec<u8>) -> Result<usize, WireError> {
    buf.clear();
    bincode::serde::encode_into_std_write(msg, buf, config()).map_err(|e| WireError::Encode(e.to_string()))?;
    if buf.len() > MAX_MESSAGE_LEN {
        let size = buf.len();
        buf.clear();
        return Err(WireError::TooLarge { size, limit: MAX_MESSAGE_LEN });
    }
    Ok(buf.len())
}

/// Encodes `msg` into a new buffer.
pub fn encode<B: Serialize>(msg: &Envelope<B>) -> Result<Vec<u8>, WireError> {
    let mut buf = Vec::new();
    encode_into(msg, &mut buf)?;
    Ok(buf)
}

/// The fixed-position start of every message: bytes 0..4 and 4..12.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    pub protocol_version: u32,
    pub request_id: u64,
}

/// Reads the version and request id without decoding the body, so a peer can answer a
/// message it cannot decode with an error that carries the right id.
pub fn peek_header(bytes: &[u8]) -> Option<Header> {
    let version = bytes.get(0..4)?.try_into().ok()?;
    let id = bytes.get(4..12)?.try_into().ok()?;
    Some(Header { protocol_version: u32::from_le_bytes(version), request_id: u64::from_le_bytes(id) })
}

/// Decodes one complete message of body type `B` ([`Request`] or [`Reply`]).
///
/// Checks, in this order: the length against [`MAX_MESSAGE_LEN`] ([`WireError::TooLarge`]);
/// the version in bytes 0..4 against [`PROTOCOL_VERSION`] ([`WireError::VersionMismatch`],
/// before anything else is read); the body ([`WireError::Malformed`]); and that the message
/// used every byte ([`WireError::Trailing`]).
pub fn decode<B: DeserializeOwned + BodyKind>(bytes: &[u8]) -> Result<Envelope<B>, WireError> {
    let kind = B::KIND;
    if bytes.len() > MAX_MESSAGE_LEN {
        return Err(WireError::TooLarge { size: bytes.len(), limit: MAX_MESSAGE_LEN });
    }
    let Some(version) = bytes.get(0..4) else {
        let detail = format!("{} bytes, shorter than the 4-byte protocol version", bytes.len());
        return Err(WireError::Malformed { kind, detail });
    };
    let theirs = u32::from_le_bytes(version.try_into().expect("4 bytes"));
    if theirs != PROTOCOL_VERSION {
        return Err(WireError::VersionMismatch { ours: PROTOCOL_VERSION, theirs });
    }
    let (msg, consumed) = bincode::serde::decode_from_slice::<Envelope<B>, _>(bytes, config())
        .map_err(|e| WireError::Malformed { kind, detail: describe(e) })?;
    if consumed != bytes.len() {
        return Err(WireError::Trailing { kind, consumed, len: bytes.len() });
    }
    Ok(msg)
}

/// A readable reason for a bincode decode error.
fn describe(e: DecodeError) -> String {
    match e {
        DecodeError::UnexpectedEnd { .. } => "truncated: the message ends inside a field".to_string(),
        // The input is at most the limit, so a length claiming more than the limit points
        // past the end of the message.
        DecodeError::LimitExceeded => "truncated: a length prefix points past the end of the message".to_string(),
        DecodeError::InvalidBooleanValue(b) => format!("bool byte {b:#04x} is neither 0 nor 1"),
        DecodeError::UnexpectedVariant { type_name, found, .. } => {
            format!("tag {found} is not a variant of {type_name}")
        }
        DecodeError::Utf8 { inner } => format!("string is not UTF-8: {inner}"),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_sits_at_fixed_offsets() {
        let bytes = encode(&Envelope::new(0x0102_0304_0506_0708, Request::Terminate)).unwrap();
        assert_eq!(&bytes[0..4], &PROTOCOL_VERSION.to_le_bytes());
        assert_eq!(&bytes[4..12], &[8, 7, 6, 5, 4, 3, 2, 1]);
        assert_eq!(&bytes[12..], &[11, 0, 0, 0]);
        assert_eq!(peek_header(&bytes), Some(Header { protocol_version: PROTOCOL_VERSION, request_id: 0x0102_0304_0506_0708 }));
        assert_eq!(peek_header(&bytes[..11]), None);
    }
}
