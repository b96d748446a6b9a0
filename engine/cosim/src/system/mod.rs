//! System files: parsing, validation, and building a [`crate::Master`].

mod build;
pub mod error;
pub mod file;
pub mod overrides;
mod graph;
mod layout;
pub mod reference;
pub(crate) mod resolve;

pub use build::{REMOTE_KIND, instantiate_unit, load, load_str};
pub use error::{LoadError, Problem, ValidationError};
