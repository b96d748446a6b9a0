//! Variable metadata, as in the `<ModelVariables>` section of an FMI 3.0 model description.
//!
//! [`Causality`] says who sets a variable and who reads it, [`Variability`] when it may
//! change, [`Initial`] how its start value is meant; together they decide what a master may
//! set in which phase (the table in [`crate::unit`]).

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
    /// Set by the master before each step (from a connection, an event or a script); held
    /// constant over the step.
    Input,
    /// Computed by the unit; read by the master after each step and fed to connected inputs.
    Output,
    /// Computed by the unit and visible for recording, but not for connections.
    Local,
}

impl Causality {
    /// The attribute value in `modelDescription.xml` (`"parameter"`, `"calculatedParameter"`, ...).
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
    /// Never changes.
    Constant,
    /// Changes only before `exit_initialization` (a fixed parameter).
    Fixed,
    /// A parameter that may also change between steps; the unit takes up the new value at
    /// the next step.
    Tunable,
    /// Changes only at communication points or events (every non-f64 input and output by
    /// default).
    Discrete,
    /// May change at any time (f64 inputs, outputs and locals by default).
    Continuous,
}

impl Variability {
    /// The attribute value in `modelDescription.xml` (`"fixed"`, `"tunable"`, ...).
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
    /// The start value is the variable's value at the start (parameters, and inputs with a
    /// start value).
    Exact,
    /// The start value is a guess the unit may change during initialization.
    Approx,
    /// The unit computes the value during initialization; the start value, if any, is not
    /// written to the model description.
    Calculated,
}

impl Initial {
    /// The attribute value in `modelDescription.xml` (`"exact"`, `"approx"`, `"calculated"`).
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
    /// The name, unique in the unit; system files address it as `unit.name`.
    pub name: String,
    /// The value reference: in a [`crate::ModelDescription`], equal to the index of the
    /// variable (`ValueRef(i)` for `variables[i]`).
    pub vr: ValueRef,
    /// The element type.
    pub ty: VarType,
    /// Array dimensions; empty for a scalar.
    pub dims: Vec<usize>,
    /// FMI causality: who sets the variable and who reads it.
    pub causality: Causality,
    /// FMI variability: when the variable may change.
    pub variability: Variability,
    /// FMI `initial`: how the start value is meant; `None` where FMI allows no attribute.
    pub initial: Option<Initial>,
    /// The start value: every element (or one, repeated over an f64 array), of type `ty`.
    pub start: Option<Value>,
    /// The physical unit of an f64 variable as text (`"m"`, `"N/m"`, `"rad/s"`).
    pub unit: Option<String>,
    /// The smallest valid value of a numeric variable (documentation and the model
    /// description; not enforced by the store).
    pub min: Option<f64>,
    /// The largest valid value of a numeric variable (not enforced by the store).
    pub max: Option<f64>,
    /// A sentence on what the variable is.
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
    /// Whether the variable has no elements (an array with a zero dimension).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Whether the variable is an array (has `dims`), even of one element.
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
