//! The frame around every message.

use serde::{Deserialize, Serialize};

use crate::PROTOCOL_VERSION;

/// Every message on the wire: a request or a reply with its version and id.
///
/// `protocol_version` is the first field, so it occupies bytes 0..4 of every encoded
/// message (u32, little-endian) and a peer can read it before anything else;
/// `request_id` follows in bytes 4..12 (u64, little-endian). A reply carries the id of
/// the request it answers.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Envelope<B> {
    pub protocol_version: u32,
    pub request_id: u64,
    pub body: B,
}

impl<B> Envelope<B> {
    /// Wraps `body` with this crate's [`PROTOCOL_VERSION`].
    pub fn new(request_id: u64, body: B) -> Self {
        Envelope { protocol_version: PROTOCOL_VERSION, request_id, body }
    }
}
