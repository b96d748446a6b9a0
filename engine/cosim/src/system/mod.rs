//! System files: parsing, validation, and building a [`crate::Master`].
//!
//! [`load`] reads a TOML system file ([`mod@file`]), instantiates every unit through the
//! registry, resolves variable references ([`mod@reference`]), checks connections, events,
//! recorders, the algorithm and the units' capabilities, reports every problem at once
//! ([`error`]), and lays out the exchange buffers of a ready master. [`overrides`] edits a
//! parsed file before that (the command line's `--set`). Every unit of the master sits
//! behind a fuse (`fuse.rs`): after a fatal error no further call reaches it.

mod build;
pub mod error;
pub mod file;
mod fuse;
mod graph;
mod layout;
pub mod overrides;
pub mod reference;
pub(crate) mod resolve;

pub use build::{Checked, PYTHON_KIND, REMOTE_KIND, check, instantiate_unit, load, load_str};
pub use error::{LoadError, Problem, ValidationError};
