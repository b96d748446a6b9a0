//! # mimic-fmi
//!
//! FMI interop, inward: third-party FMI 2.0 and FMI 3.0 Co-Simulation FMUs run as mimic
//! units (`kind = "fmu"` in a system file), with everything the master has: Jacobi,
//! Gauss-Seidel, multi-rate, variable step with rollback through the FMU's get/set state,
//! early return, events, recorders, remote serving.
//!
//! ```no_run
//! let fmu = mimic_fmi::Fmu::open("models/plant.fmu".as_ref())?;
//! for v in &fmu.description.variables {
//!     println!("{} {} {}", v.name, v.shape(), v.causality.fmi_name());
//! }
//! # Ok::<(), mimic_fmi::FmiError>(())
//! ```
//!
//! Layout: [`archive`] (the extraction cache), [`model`] (`modelDescription.xml`),
//! [`ffi`] (the C APIs as function tables), [`unit`] (instances as `Unit`s),
//! [`fmu`] (an opened FMU), [`factory`] (the `fmu` kind). See `docs/fmi.md`.

pub mod archive;
pub mod error;
pub mod factory;
pub mod ffi;
pub mod fmu;
pub mod inspect;
mod log;
pub mod model;
pub mod ssp;
pub mod unit;

pub use error::FmiError;
pub use factory::register;
pub use fmu::Fmu;
pub use model::{FmiType, FmiVersion, FmuModel, FmuVariable};
