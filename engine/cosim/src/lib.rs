//! # mimic-cosim
//!
//! The co-simulation core of mimic: units with FMI 3.0 co-simulation semantics, the
//! master that steps them (Jacobi, Gauss-Seidel, multi-rate, variable step with rollback),
//! TOML system files with validation, and observers (CSV recorder, progress, summary).
//!
//! ```no_run
//! use mimic_cosim::{Registry, system};
//! let registry = Registry::with_reference_units();
//! let mut master = system::load("scenarios/msd.toml".as_ref(), &registry)?;
//! let summary = master.run("out".as_ref(), true)?;
//! println!("{summary}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod description;
pub mod master;
pub mod observe;
pub mod params;
pub mod reference;
pub mod registry;
pub mod steering;
pub mod store;
pub mod system;
pub mod time;
pub mod unit;
pub mod value;
pub mod variable;
pub mod xml;

pub use description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
pub use master::{Algorithm, Master, RunError};
pub use observe::summary::Summary;
pub use params::{ParamError, ParamValue, Params};
pub use registry::{Origin, Registry, UnitContext};
pub use time::{Duration, Time};
pub use unit::{InitConfig, Status, StepOutcome, Unit, UnitError, UnitResult};
pub use value::{Value, ValueRef, VarType};
pub use variable::{Causality, Initial, Variability, Variable};
