//! Unit kinds by name: the built-in reference units plus whatever a crate registers
//! (algorithm units, Python and remote units).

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
pub type Factory = Arc<dyn Fn(&UnitContext, &Params) -> Result<Box<dyn Unit>, ParamError> + Send + Sync>;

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
    pub name: String,
    pub summary: String,
    pub factory: Factory,
    pub origin: Origin,
}

/// The table of unit kinds a master can instantiate.
#[derive(Clone, Default)]
pub struct Registry {
    kinds: Vec<UnitKind>,
}

impl Registry {
    pub fn empty() -> Self {
        Registry::default()
    }
    /// The built-in reference units (`mimic list` shows them).
    pub fn with_reference_units() -> Self {
        let mut r = Registry::empty();
        crate::reference::register(&mut r);
        r
    }
    pub fn register<F>(&mut self, name: &str, summary: &str, factory: F)
    where
        F: Fn(&UnitContext, &Params) -> Result<Box<dyn Unit>, ParamError> + Send + Sync + 'static,
    {
        self.kinds.retain(|k| k.name != name);
        self.kinds.push(UnitKind { name: name.into(), summary: summary.into(), factory: Arc::new(factory), origin: Origin::Engine });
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
    pub fn get(&self, name: &str) -> Option<&UnitKind> {
        self.kinds.iter().find(|k| k.name == name)
    }
    pub fn kinds(&self) -> impl Iterator<Item = &UnitKind> {
        self.kinds.iter()
    }
    pub fn names(&self) -> Vec<&str> {
        self.kinds.iter().map(|k| k.name.as_str()).collect()
    }
}
