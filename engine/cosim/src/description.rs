//! The immutable description of a unit: its variables and capabilities
//! (what FMI 3.0 keeps in `modelDescription.xml`).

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
    pub description: String,
    /// Identifies this exact interface (`instantiationToken`): a hash of the variables.
    pub instantiation_token: String,
    pub capabilities: Capabilities,
    pub variables: Vec<Variable>,
    /// Suggested step in nanoseconds (`<DefaultExperiment stepSize>`), if any.
    pub default_step_ns: Option<u64>,
}

impl ModelDescription {
    pub fn variable(&self, vr: ValueRef) -> Option<&Variable> {
        self.variables.get(vr.0 as usize)
    }
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
    /// Names of all variables, for "did you mean" messages.
    pub fn names(&self) -> Vec<&str> {
        self.variables.iter().map(|v| v.name.as_str()).collect()
    }
    pub fn with_causality(&self, c: Causality) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(move |v| v.causality == c)
    }
}

/// Builder for a variable, used with [`DescriptionBuilder::var`].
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
    pub fn input(name: &str, ty: VarType) -> Self {
        let v = if ty == VarType::F64 { Variability::Continuous } else { Variability::Discrete };
        Self::new(name, ty, Causality::Input, v)
    }
    pub fn output(name: &str, ty: VarType) -> Self {
        let v = if ty == VarType::F64 { Variability::Continuous } else { Variability::Discrete };
        Self::new(name, ty, Causality::Output, v).initial(Initial::Calculated)
    }
    pub fn local(name: &str, ty: VarType) -> Self {
        let v = if ty == VarType::F64 { Variability::Continuous } else { Variability::Discrete };
        Self::new(name, ty, Causality::Local, v).initial(Initial::Calculated)
    }
    pub fn parameter(name: &str, ty: VarType) -> Self {
        Self::new(name, ty, Causality::Parameter, Variability::Fixed).initial(Initial::Exact)
    }
    pub fn structural(name: &str, ty: VarType) -> Self {
        Self::new(name, ty, Causality::StructuralParameter, Variability::Fixed).initial(Initial::Exact)
    }
    pub fn dims(mut self, dims: &[usize]) -> Self {
        self.0.dims = dims.to_vec();
        self
    }
    pub fn unit(mut self, unit: &str) -> Self {
        self.0.unit = Some(unit.to_string());
        self
    }
    pub fn start(mut self, value: Value) -> Self {
        self.0.start = Some(value);
        if self.0.causality != Causality::Output && self.0.causality != Causality::Local {
            self.0.initial = self.0.initial.or(Some(Initial::Exact));
        }
        self
    }
    pub fn start_f64(self, x: f64) -> Self {
        self.start(Value::F64(vec![x]))
    }
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.0.min = Some(min);
        self.0.max = Some(max);
        self
    }
    pub fn describe(mut self, text: &str) -> Self {
        self.0.description = Some(text.to_string());
        self
    }
    pub fn variability(mut self, v: Variability) -> Self {
        self.0.variability = v;
        self
    }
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
    pub fn capabilities(mut self, caps: Capabilities) -> Self {
        self.desc.capabilities = caps;
        self
    }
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
