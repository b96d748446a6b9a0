//! The immutable description of a unit: its variables and capabilities
//! (what FMI 3.0 keeps in `modelDescription.xml`).
//!
//! A unit builds its [`ModelDescription`] once, in its factory, with a [`DescriptionBuilder`]
//! and one [`VarSpec`] per variable; value references are handed out densely in declaration
//! order. The system loader validates connections against it, the master lays out its
//! exchange buffers from it, and [`crate::xml`] writes it as FMI XML.

use crate::value::{Value, ValueRef, VarType};
use crate::variable::{Causality, Initial, Variability, Variable};

/// Optional capabilities, as the `<CoSimulation>` element declares them.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Capabilities {
    /// `canGetAndSetFMUState`: `save_state` / `restore_state` work (needed for rollback).
    pub can_get_and_set_state: bool,
    /// `canSerializeFMUState`: `serialize_state` / `deserialize_state` work.
    pub can_serialize_state: bool,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_step_size: bool,
    /// `canReturnEarlyAfterIntermediateUpdate`: `do_step` may stop before `t + dt`.
    pub can_return_early: bool,
}

/// A unit's variables and capabilities. Value references are dense: variable `i` has
/// `vr == ValueRef(i)`, which lets lookups index instead of search.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ModelDescription {
    /// The unit kind (`modelName` and `modelIdentifier`).
    pub model_name: String,
    /// One line on what the unit is (`description` attribute; `mimic list` shows it).
    pub description: String,
    /// Identifies this exact interface (`instantiationToken`): a hash of the variables.
    pub instantiation_token: String,
    /// The optional FMI features the unit implements.
    pub capabilities: Capabilities,
    /// Every variable, `variables[i].vr == ValueRef(i)`.
    pub variables: Vec<Variable>,
    /// Suggested step in nanoseconds (`<DefaultExperiment stepSize>`), if any.
    pub default_step_ns: Option<u64>,
}

impl ModelDescription {
    /// The variable with value reference `vr` (an index), if there is one.
    pub fn variable(&self, vr: ValueRef) -> Option<&Variable> {
        self.variables.get(vr.0 as usize)
    }
    /// The variable named `name` (a linear search: for loading, not for stepping).
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
    /// Names of all variables, for "did you mean" messages.
    pub fn names(&self) -> Vec<&str> {
        self.variables.iter().map(|v| v.name.as_str()).collect()
    }
    /// The variables of causality `c`, in value-reference order.
    pub fn with_causality(&self, c: Causality) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(move |v| v.causality == c)
    }
}

/// Builder for a variable, used with [`DescriptionBuilder::var`]: a constructor per
/// causality sets FMI's defaults (variability, `initial`), the chained methods the rest.
///
/// ```
/// use mimic_cosim::{VarSpec, VarType};
/// let k = VarSpec::parameter("k", VarType::F64).start_f64(10.0).unit("N/m").describe("spring stiffness");
/// let q = VarSpec::output("q", VarType::F64).dims(&[3]).unit("rad");
/// # let _ = (k, q);
/// ```
#[derive(Clone, Debug)]
pub struct VarSpec(Variable);

impl VarSpec {
    fn new(name: &str, ty: VarType, causality: Causality, variability: Variability) -> Self {
        VarSpec(Variable {
            name: name.to_string(),
            vr: ValueRef(u32::MAX),
            ty,
            dims: Vec::new(),
            causality,
            variability,
            initial: None,
            start: None,
            unit: None,
            min: None,
            max: None,
            description: None,
            depends_on: Vec::new(),
        })
    }
    /// An input: continuous for f64, discrete otherwise; give it a start value
    /// ([`VarSpec::start`]) unless every system connects it.
    pub fn input(name: &str, ty: VarType) -> Self {
        let v = if ty == VarType::F64 { Variability::Continuous } else { Variability::Discrete };
        Self::new(name, ty, Causality::Input, v)
    }
    /// An output: continuous for f64, discrete otherwise, `initial = "calculated"`.
    pub fn output(name: &str, ty: VarType) -> Self {
        let v = if ty == VarType::F64 { Variability::Continuous } else { Variability::Discrete };
        Self::new(name, ty, Causality::Output, v).initial(Initial::Calculated)
    }
    /// A local variable (recordable, not connectable): as an output otherwise.
    pub fn local(name: &str, ty: VarType) -> Self {
        let v = if ty == VarType::F64 { Variability::Continuous } else { Variability::Discrete };
        Self::new(name, ty, Causality::Local, v).initial(Initial::Calculated)
    }
    /// A fixed parameter, `initial = "exact"`; make it tunable with
    /// `.variability(Variability::Tunable)`.
    pub fn parameter(name: &str, ty: VarType) -> Self {
        Self::new(name, ty, Causality::Parameter, Variability::Fixed).initial(Initial::Exact)
    }
    /// A structural parameter (it shapes the unit, e.g. an array length): fixed, exact, set
    /// only through the factory's parameters.
    pub fn structural(name: &str, ty: VarType) -> Self {
        Self::new(name, ty, Causality::StructuralParameter, Variability::Fixed).initial(Initial::Exact)
    }
    /// Makes the variable an array of these dimensions (row-major).
    pub fn dims(mut self, dims: &[usize]) -> Self {
        self.0.dims = dims.to_vec();
        self
    }
    /// The physical unit, as text (`"m"`, `"N/m"`, `"N.s/m"`).
    pub fn unit(mut self, unit: &str) -> Self {
        self.0.unit = Some(unit.to_string());
        self
    }
    /// The start value (every element, or for f64 one to repeat); makes `initial = "exact"`
    /// for a variable that is neither an output nor a local and has no `initial` yet.
    pub fn start(mut self, value: Value) -> Self {
        self.0.start = Some(value);
        if self.0.causality != Causality::Output && self.0.causality != Causality::Local {
            self.0.initial = self.0.initial.or(Some(Initial::Exact));
        }
        self
    }
    /// [`VarSpec::start`] with one f64.
    pub fn start_f64(self, x: f64) -> Self {
        self.start(Value::F64(vec![x]))
    }
    /// The valid range `[min, max]` of a numeric variable (written to the model
    /// description, not enforced).
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.0.min = Some(min);
        self.0.max = Some(max);
        self
    }
    /// A sentence on what the variable is.
    pub fn describe(mut self, text: &str) -> Self {
        self.0.description = Some(text.to_string());
        self
    }
    /// Overrides the variability (e.g. [`Variability::Tunable`] for a parameter a master may
    /// change between steps).
    pub fn variability(mut self, v: Variability) -> Self {
        self.0.variability = v;
        self
    }
    /// Overrides FMI's `initial` attribute.
    pub fn initial(mut self, i: Initial) -> Self {
        self.0.initial = Some(i);
        self
    }
    /// Declares direct feedthrough: this output depends on the given inputs within a step.
    pub fn depends_on(mut self, inputs: &[ValueRef]) -> Self {
        self.0.depends_on = inputs.to_vec();
        self
    }
}

/// Assembles a [`ModelDescription`], handing out dense value references.
#[derive(Debug)]
pub struct DescriptionBuilder {
    desc: ModelDescription,
}

impl DescriptionBuilder {
    /// A description of kind `model_name` with one line of `description`, no variables and
    /// no capabilities.
    pub fn new(model_name: &str, description: &str) -> Self {
        DescriptionBuilder {
            desc: ModelDescription {
                model_name: model_name.to_string(),
                description: description.to_string(),
                instantiation_token: String::new(),
                capabilities: Capabilities::default(),
                variables: Vec::new(),
                default_step_ns: None,
            },
        }
    }
    /// The capabilities the unit implements (what the master may rely on: state save and
    /// restore for rollback, variable steps, early return).
    pub fn capabilities(mut self, caps: Capabilities) -> Self {
        self.desc.capabilities = caps;
        self
    }
    /// The suggested communication step, in nanoseconds.
    pub fn default_step_ns(mut self, ns: u64) -> Self {
        self.desc.default_step_ns = Some(ns);
        self
    }
    /// Adds a variable and returns its value reference.
    pub fn var(&mut self, spec: VarSpec) -> ValueRef {
        let vr = ValueRef(self.desc.variables.len() as u32);
        let mut v = spec.0;
        v.vr = vr;
        self.desc.variables.push(v);
        vr
    }
    /// The finished description, with its instantiation token computed from the interface.
    pub fn build(mut self) -> ModelDescription {
        self.desc.instantiation_token = interface_token(&self.desc);
        self.desc
    }
}

/// FNV-1a over the interface (names, types, shapes, causalities): two units with the same
/// token can be swapped in a system file without revalidating connections.
fn interface_token(d: &ModelDescription) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |s: &str| {
        for b in s.bytes().chain([0u8]) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    eat(&d.model_name);
    for v in &d.variables {
        eat(&v.name);
        eat(&v.shape());
        eat(v.causality.fmi_name());
    }
    format!("{{{:016x}-mimic}}", h)
}
