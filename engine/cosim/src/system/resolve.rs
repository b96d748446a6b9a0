//! Resolving `unit.var[i]` references against instantiated units.
//!
//! Used by the loader (connections, events, recorders) and by steering ([`crate::steering`]):
//! an unknown unit or variable is an error that lists what exists, and a reference to a unit
//! that failed to instantiate resolves to nothing, so one mistake yields one message.

use super::error::ValidationError;
use super::reference;
use crate::description::ModelDescription;

/// A resolved reference: unit index, variable index, optional element.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Target {
    pub unit: usize,
    pub var: usize,
    pub elem: Option<usize>,
}

/// The units known to the resolver: name, description, and whether instantiation failed
/// (references to a failed unit are skipped, so one mistake yields one message).
pub struct Units<'a> {
    pub names: Vec<&'a str>,
    pub descs: Vec<Option<&'a ModelDescription>>,
}

impl Units<'_> {
    fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| *n == name)
    }

    /// `Ok(None)` when the unit exists but could not be instantiated.
    pub fn resolve(&self, text: &str) -> Result<Option<Target>, ValidationError> {
        let r = reference::parse(text).map_err(|reason| ValidationError::BadReference { reference: text.into(), reason })?;
        let variable = r
            .variable
            .ok_or(ValidationError::BadReference { reference: text.into(), reason: "a wildcard 'unit.*' is allowed only in recorders" })?;
        self.resolve_parts(text, r.unit, variable, r.index)
    }

    /// Every output of `unit`, for the recorder wildcard `unit.*`.
    pub fn outputs(&self, text: &str) -> Result<Option<Vec<Target>>, ValidationError> {
        let r = reference::parse(text).map_err(|reason| ValidationError::BadReference { reference: text.into(), reason })?;
        let Some(variable) = r.variable else {
            let u = self.unit(text, r.unit)?;
            let Some(d) = self.descs[u] else { return Ok(None) };
            return Ok(Some(
                d.variables
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.causality == crate::variable::Causality::Output)
                    .map(|(i, _)| Target { unit: u, var: i, elem: None })
                    .collect(),
            ));
        };
        Ok(self.resolve_parts(text, r.unit, variable, r.index)?.map(|t| vec![t]))
    }

    fn unit(&self, text: &str, unit: &str) -> Result<usize, ValidationError> {
        self.index(unit).ok_or_else(|| ValidationError::UnknownUnit {
            reference: text.into(),
            unit: unit.into(),
            known: self.names.join(", "),
        })
    }

    fn resolve_parts(&self, text: &str, unit: &str, variable: &str, index: Option<usize>) -> Result<Option<Target>, ValidationError> {
        let u = self.unit(text, unit)?;
        let Some(d) = self.descs[u] else { return Ok(None) };
        let var = d.variables.iter().position(|v| v.name == variable).ok_or_else(|| ValidationError::UnknownVariable {
            reference: text.into(),
            unit: unit.into(),
            variable: variable.into(),
            known: d.names().join(", "),
        })?;
        if let Some(i) = index {
            let len = d.variables[var].len();
            if i >= len || !d.variables[var].is_array() {
                return Err(ValidationError::IndexOutOfRange { reference: text.into(), variable: variable.into(), index: i, len });
            }
        }
        Ok(Some(Target { unit: u, var, elem: index }))
    }

    pub fn var(&self, t: Target) -> &crate::variable::Variable {
        &self.descs[t.unit].expect("resolved targets have descriptions").variables[t.var]
    }

    /// Number of elements the target covers.
    pub fn len(&self, t: Target) -> usize {
        if t.elem.is_some() { 1 } else { self.var(t).len() }
    }

    /// `f64[3]`, or `f64 (element 2 of f64[3])`.
    pub fn shape(&self, t: Target) -> String {
        let v = self.var(t);
        match t.elem {
            Some(i) => format!("{} (element {i} of {})", v.ty, v.shape()),
            None => v.shape(),
        }
    }
}
