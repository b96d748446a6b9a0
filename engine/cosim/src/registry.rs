//! Unit kinds by name: the built-in reference units plus whatever a crate registers
//! (algorithm units, Python and remote units).
//!
//! A [`Registry`] maps a system file's `kind = "..."` to a factory that builds the unit
//! from its parameters. It knows no kind itself: [`Registry::with_reference_units`] (in
//! [`crate::reference`], which registers into it) and each crate's `register` function fill
//! it.

use crate::params::typed::{ParamDoc, ParamDocs};
use crate::params::{ParamError, Params};
use crate::unit::Unit;
use std::sync::Arc;

/// What a factory knows about where its unit lives.
#[derive(Clone, Debug)]
pub struct UnitContext {
    /// The system's name (from `[system] name`).
    pub system: String,
    /// The unit instance name.
    pub name: String,
    /// The system file the unit comes from, when there is one (a launcher hands it to
    /// the child process that serves the unit).
    pub system_file: Option<std::path::PathBuf>,
}

/// Builds a unit from its parameters.
pub type Factory = Arc<dyn Fn(&UnitContext, &Params) -> Result<Box<dyn Unit>, FactoryError> + Send + Sync>;

/// Why a factory could not build its unit.
#[derive(Debug, thiserror::Error)]
pub enum FactoryError {
    /// A parameter is missing, of the wrong type or out of range: the system file is wrong.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// The parameters are fine but the unit could not be set up: a child process that did
    /// not start, a remote unit that did not answer, a session that could not open. The
    /// cause is kept as the error's source.
    #[error("{context}")]
    Setup {
        /// What was being set up ("cannot start python -m mimic_adapters", ...).
        context: String,
        /// Why it failed.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The parameters are fine, and the unit is not built now: its interface is known only
    /// once it runs (a Python unit, a remote unit), and this registry validates without
    /// starting anything (`mimic validate`). The loader skips the checks that need the
    /// unit's variables and reports the unit as not checked.
    #[error("not started: {reason}")]
    Deferred {
        /// What would have been started ("a Python child process", ...).
        reason: String,
    },
}

impl FactoryError {
    /// A setup failure of `context`, caused by `source`.
    pub fn setup(context: impl Into<String>, source: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        FactoryError::Setup { context: context.into(), source: source.into() }
    }

    /// The message with its causes, `context: cause: cause ...`.
    pub fn chain(&self) -> String {
        match self {
            // transparent: its message already is the parameter error's
            FactoryError::Param(_) => self.to_string(),
            _ => crate::error_chain(self),
        }
    }
}

/// Where a kind comes from: the generic engine, or one thesis experiment (a crate under
/// `experiments/`). `mimic list` shows the two apart.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Origin {
    /// A generic kind (the reference units, `engine/units`, FMU, Python, remote).
    Engine,
    /// A kind that belongs to one experiment, named by it (e.g. "volleyball").
    Experiment(String),
}

/// A registered kind.
#[derive(Clone)]
pub struct UnitKind {
    /// The name a system file's `kind` uses.
    pub name: String,
    /// One line on what the kind is, for `mimic list`.
    pub summary: String,
    /// Builds an instance from its context and parameters.
    pub factory: Factory,
    /// The engine, or the experiment the kind belongs to.
    pub origin: Origin,
    /// The parameter list of a kind that reads a typed parameter struct
    /// ([`Registry::document`]), for `mimic describe KIND --parameters`.
    pub params: Option<fn() -> Vec<ParamDoc>>,
}

/// The table of unit kinds a master can instantiate.
#[derive(Clone, Default)]
pub struct Registry {
    kinds: Vec<UnitKind>,
}

impl Registry {
    /// A registry without kinds.
    pub fn empty() -> Self {
        Registry::default()
    }
    /// Registers (or replaces) kind `name`, whose factory fails only on bad parameters.
    pub fn register<F>(&mut self, name: &str, summary: &str, factory: F)
    where
        F: Fn(&UnitContext, &Params) -> Result<Box<dyn Unit>, ParamError> + Send + Sync + 'static,
    {
        self.register_with_setup(name, summary, move |ctx, p| factory(ctx, p).map_err(FactoryError::Param));
    }
    /// Registers (or replaces) kind `name`, whose factory can also fail to set the unit up
    /// (a process, a network peer): [`FactoryError::Setup`] keeps the cause.
    pub fn register_with_setup<F>(&mut self, name: &str, summary: &str, factory: F)
    where
        F: Fn(&UnitContext, &Params) -> Result<Box<dyn Unit>, FactoryError> + Send + Sync + 'static,
    {
        self.kinds.retain(|k| k.name != name);
        self.kinds.push(UnitKind {
            name: name.into(),
            summary: summary.into(),
            factory: Arc::new(factory),
            origin: Origin::Engine,
            params: None,
        });
    }
    /// Registers a kind that belongs to the thesis experiment `experiment`.
    pub fn register_experiment<F>(&mut self, experiment: &str, name: &str, summary: &str, factory: F)
    where
        F: Fn(&UnitContext, &Params) -> Result<Box<dyn Unit>, ParamError> + Send + Sync + 'static,
    {
        self.register(name, summary, factory);
        if let Some(k) = self.kinds.last_mut() {
            k.origin = Origin::Experiment(experiment.into());
        }
    }
    /// Attaches the parameter list of `T` (the kind's typed parameter struct) to the
    /// registered kind `name`.
    pub fn document<T: ParamDocs>(&mut self, name: &str) {
        if let Some(k) = self.kinds.iter_mut().find(|k| k.name == name) {
            k.params = Some(T::param_docs);
        }
    }
    /// The kind registered as `name`, if any.
    pub fn get(&self, name: &str) -> Option<&UnitKind> {
        self.kinds.iter().find(|k| k.name == name)
    }
    /// Every kind, in registration order.
    pub fn kinds(&self) -> impl Iterator<Item = &UnitKind> {
        self.kinds.iter()
    }
    /// The names of every kind, in registration order (for "known kinds" messages).
    pub fn names(&self) -> Vec<&str> {
        self.kinds.iter().map(|k| k.name.as_str()).collect()
    }
}
