//! The wire protocol of mimic's remote units.
//!
//! A master talks to a unit in another process (later over Zenoh, see
//! `fmu-spec/wire.md`) by sending one [`Request`] per lifecycle call and receiving one
//! [`Reply`]. Every message travels inside an [`Envelope`] whose first field is the
//! protocol version, so a peer can check compatibility before decoding anything else.
//!
//! The encoding is bincode 2.0.1 through serde with one fixed configuration
//! ([`codec::config`]): little-endian, fixed-width integers, 16 MiB limit. Layout rules,
//! byte by byte, are in `fmu-spec/wire.md`; `fmu-spec/wire/vectors.json` pins them.
//!
//! ```
//! use mimic_wire::{decode, encode_into, Envelope, Request, TypedRefs};
//! use mimic_cosim::ValueRef;
//!
//! let msg = Envelope::new(7, Request::Get(TypedRefs { f64: vec![ValueRef(3)], ..Default::default() }));
//! let mut buf = Vec::new();
//! encode_into(&msg, &mut buf).unwrap();
//! let back: Envelope<Request> = decode(&buf).unwrap();
//! assert_eq!(back, msg);
//! ```

mod bytes;
pub mod codec;
mod envelope;
mod error;
pub mod keys;
mod reply;
mod request;
pub mod samples;
mod typed;

pub use codec::{Header, decode, encode, encode_into, peek_header};
pub use envelope::Envelope;
pub use error::WireError;
pub use reply::{Outcome, Reply};
pub use request::Request;
pub use typed::{Assign, TypedRefs, TypedValues};

/// The protocol version this crate speaks. Peers must match it exactly (see
/// `fmu-spec/wire.md`, "Versions"); any change to a message's layout increments it.
pub const PROTOCOL_VERSION: u32 = 2;

/// The largest encoded message, envelope included, in bytes (16 MiB).
pub const MAX_MESSAGE_LEN: usize = 16 * 1024 * 1024;
