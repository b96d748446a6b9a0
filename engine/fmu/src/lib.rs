//! # mimic-fmu
//!
//! FMI interop, outward: mimic's units as FMI 3.0 Co-Simulation FMUs that any FMI master
//! (FMPy, OMSimulator, Simulink, Dymola, libcosim) can run.
//!
//! - [`api`]: the FMI 3.0 C API over a mimic [`mimic_cosim::Unit`]: this crate's cdylib is
//!   the binary of every exported FMU; the unit it runs is named in
//!   `resources/mimic-unit.toml` ([`config`]).
//! - [`pack`]: `mimic export KIND --param k=v -o NAME.fmu` writes the archive.
//!
//! See `docs/fmi.md`, "Export".

pub mod api;
pub mod config;
mod instance;
pub mod pack;
pub mod registry;

pub use pack::{Export, Exported, default_library, export};
