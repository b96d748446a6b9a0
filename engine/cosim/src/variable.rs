//! Variable metadata, as in the `<ModelVariables>` section of an FMI 3.0 model description.

use crate::value::{Value, ValueRef, VarType};

/// FMI 3.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Causality {
    /// Fixed or tunable value set before initialization (system-file `parameters`).
    Parameter,
    /// Computed by the unit from parameters during initialization.
    CalculatedParameter,
    /// Changes the layout of the unit (array sizes); only set at instantiation.
    StructuralParameter,
    Input,
    Output,
    Local,
}

impl Causality {
    pub fn fmi_name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::StructuralParameter => "structuralParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }

    /// The causality in a sentence: "an input", "a parameter", ...
    pub fn with_article(self) -> &'static str {
        match self {
            Causality::Parameter => "a parameter",
            Causality::CalculatedParameter => "a calculated parameter",
            Causality::StructuralParameter => "a structural parameter",
            Causality::Input => "an input",
            Causality::Output => "an output",
            Causality::Local => "a local variable",
        }
    }
}

/// FMI 3.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    pub fn fmi_name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 3.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    pub fn fmi_name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One variable of a unit. Arrays carry `dims` (row-major, e.g. `[3]` for a joint vector).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Variable {
    pub name: String,
    pub vr: ValueRef,
    pub ty: VarType,
    /// Array dimensions; empty for a scalar.
    pub dims: Vec<usize>,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Value>,
    pub unit: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: Option<String>,
    /// For outputs: the inputs this output depends on *directly* within one step
    /// (direct feedthrough), written as FMI's `<Output dependencies="...">`.
    pub depends_on: Vec<ValueRef>,
}

impl Variable {
    /// Number of scalar elements (1 for a scalar).
    pub fn len(&self) -> usize {
        self.dims.iter().product::<usize>().max(if self.dims.is_empty() { 1 } else { 0 })
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    pub fn is_array(&self) -> bool {
        !self.dims.is_empty()
    }
    /// A human-readable shape: `f64` or `f64[3]`.
    pub fn shape(&self) -> String {
        if self.dims.is_empty() {
            self.ty.to_string()
        } else {
            let d: Vec<String> = self.dims.iter().map(|d| d.to_string()).collect();
            format!("{}[{}]", self.ty, d.join(","))
        }
    }
}
