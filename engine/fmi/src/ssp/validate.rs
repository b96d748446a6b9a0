//! Checks against the FMUs: declared connectors against the FMU's variables (name,
//! causality, type), and what one end of a connection is (direction, type, unit).

use super::Report;
use super::resolve::{Impl, Leaf, Tree};
use super::ssd::{Connector, SSD_FILE};
use crate::model::FmuVariable;
use mimic_cosim::{Initial, VarType, Variability};
use std::collections::BTreeSet;

/// Which way data flows through a connector, seen from the connection.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Role {
    Source,
    Dest,
    Unknown,
}

/// The role of an element's connector of `kind` (seen from outside the element).
pub(crate) fn role_of_kind(kind: &str) -> Role {
    match kind {
        "output" | "calculatedParameter" | "local" | "constant" => Role::Source,
        "input" | "parameter" | "structuralParameter" => Role::Dest,
        _ => Role::Unknown,
    }
}

/// The mimic lane of a connector or parameter type element.
pub(crate) fn lane(ty: &str) -> Option<VarType> {
    Some(match ty {
        "Real" | "Float64" | "Float32" => VarType::F64,
        "Integer" | "Int8" | "UInt8" | "Int16" | "UInt16" | "Int32" | "UInt32" | "Int64" | "UInt64" | "Enumeration" => VarType::I64,
        "Boolean" => VarType::Bool,
        "String" => VarType::Str,
        "Binary" => VarType::Bytes,
        _ => return None,
    })
}

/// One end of a connection, as far as it is known.
#[derive(Clone, Debug)]
pub(crate) struct End {
    /// `unit.var` (mimic names) or `system 'sub'.connector`.
    pub label: String,
    pub role: Role,
    /// The FMU's causality or the declared kind.
    pub kind: Option<String>,
    pub lane: Option<VarType>,
    /// The type as the FMU or the declaration names it (`Float64`, `Real`).
    pub ty: Option<String>,
    pub unit: Option<String>,
}

/// The end `connector` of component `leaf`; `Err(None)` when the component could not be
/// resolved (reported already), `Err(Some(message))` when it has no such connector.
pub(crate) fn leaf_end(leaf: &Leaf, connector: &str) -> Result<End, Option<String>> {
    let declared = leaf.comp.connectors.iter().find(|c| c.name == connector);
    let label = format!("{}.{connector}", leaf.name);
    match &leaf.imp {
        Impl::Broken => Err(None),
        Impl::Fmu { model, source, .. } => {
            let Some(v) = model.by_name(connector) else {
                return Err(Some(format!(
                    "component '{}' has no connector '{connector}' (neither a declared connector nor a variable of the FMU '{source}')",
                    leaf.comp.name
                )));
            };
            Ok(End {
                label,
                role: role_of_kind(v.causality.fmi_name()),
                kind: Some(v.causality.fmi_name().to_string()),
                lane: Some(v.ty.lane()),
                ty: Some(v.ty.name().to_string()),
                unit: declared.and_then(|d| d.unit.clone()).or_else(|| v.unit.clone()),
            })
        }
        Impl::Mimic { .. } => Ok(match declared {
            Some(d) => End {
                label,
                role: role_of_kind(&d.kind),
                kind: Some(d.kind.clone()),
                lane: d.ty.as_deref().and_then(lane),
                ty: d.ty.clone(),
                unit: d.unit.clone(),
            },
            None => End { label, role: Role::Unknown, kind: None, lane: None, ty: None, unit: None },
        }),
    }
}

/// The end `connector` of a (sub)system's own connector list; `inside` when the connection
/// is inside that system (an input then feeds the connection).
pub(crate) fn system_end(label: String, c: &Connector, inside: bool) -> End {
    let mut role = role_of_kind(&c.kind);
    if inside {
        role = match role {
            Role::Source => Role::Dest,
            Role::Dest => Role::Source,
            Role::Unknown => Role::Unknown,
        };
    }
    End { label, role, kind: Some(c.kind.clone()), lane: c.ty.as_deref().and_then(lane), ty: c.ty.clone(), unit: c.unit.clone() }
}

/// Whether FMI allows a start value on `v` (not constant; initial exact or approx, which
/// parameters and inputs have by default).
pub(crate) fn settable(v: &FmuVariable) -> bool {
    if v.variability == Variability::Constant {
        return false;
    }
    match v.initial {
        Some(Initial::Exact) | Some(Initial::Approx) => true,
        Some(Initial::Calculated) => false,
        None => matches!(
            v.causality,
            mimic_cosim::Causality::Parameter | mimic_cosim::Causality::StructuralParameter | mimic_cosim::Causality::Input
        ),
    }
}

/// Checks every declared connector of every component and of every system.
pub(crate) fn connectors(tree: &Tree, rep: &mut Report) {
    for leaf in &tree.leaves {
        duplicates(&leaf.comp.connectors, &format!("component '{}'", leaf.comp.name), rep);
        for c in &leaf.comp.connectors {
            if c.ty.as_deref() == Some("Clock") {
                rep.err(SSD_FILE, &c.tag, format!("component '{}': clock connectors are not supported", leaf.comp.name));
                continue;
            }
            let Impl::Fmu { model, source, .. } = &leaf.imp else { continue };
            let who = format!("component '{}'", leaf.comp.name);
            let Some(v) = model.by_name(&c.name) else {
                rep.err(SSD_FILE, &c.tag, format!("{who}: the FMU '{source}' has no variable '{}'", c.name));
                continue;
            };
            let causality = v.causality.fmi_name();
            let kind_ok =
                c.kind == causality || c.kind == "unspecified" || (c.kind == "constant" && v.variability == Variability::Constant);
            if !kind_ok {
                rep.err(
                    SSD_FILE,
                    &c.tag,
                    format!("{who}: connector '{}' has kind=\"{}\" but the FMU's variable has causality {causality}", c.name, c.kind),
                );
            }
            if let Some(ty) = &c.ty
                && lane(ty) != Some(v.ty.lane())
            {
                rep.err(
                    SSD_FILE,
                    &c.tag,
                    format!("{who}: connector '{}' is declared <ssc:{ty}> but the FMU's variable is {}", c.name, v.ty.name()),
                );
            }
        }
    }
    for (i, node) in tree.systems.iter().enumerate() {
        duplicates(&node.sys.connectors, &tree.sys_label(i), rep);
    }
}

fn duplicates(list: &[Connector], who: &str, rep: &mut Report) {
    let mut seen = BTreeSet::new();
    for c in list {
        if !seen.insert(c.name.as_str()) {
            rep.err(SSD_FILE, &c.tag, format!("{who}: connector '{}' is declared twice", c.name));
        }
    }
}
