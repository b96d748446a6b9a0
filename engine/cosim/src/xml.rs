//! Writes a [`ModelDescription`] as an FMI 3.0 `modelDescription.xml`.
//!
//! Element and attribute names follow the FMI 3.0 schema (`fmi3ModelDescription.xsd`):
//! `<fmiModelDescription>`, `<CoSimulation>`, `<UnitDefinitions>`, `<DefaultExperiment>`,
//! `<ModelVariables>` with `<Float64>`/`<Int64>`/`<Boolean>`/`<String>`/`<Binary>` and
//! `<Dimension start=".."/>` for arrays, `<ModelStructure>` with `<Output>` (direct
//! dependencies) and `<InitialUnknown>`. The test suite validates the output against the
//! official XSD shipped with fmpy.

use crate::description::ModelDescription;
use crate::time::format_secs;
use crate::value::{Value, VarType};
use crate::variable::{Causality, Initial};
use std::fmt::Write;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn attr(out: &mut String, name: &str, value: &str) {
    let _ = write!(out, " {name}=\"{}\"", esc(value));
}

/// Renders the description as FMI 3.0 XML.
pub fn model_description_xml(d: &ModelDescription) -> String {
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription");
    attr(&mut x, "fmiVersion", "3.0");
    attr(&mut x, "modelName", &d.model_name);
    attr(&mut x, "instantiationToken", &d.instantiation_token);
    attr(&mut x, "description", &d.description);
    attr(&mut x, "generationTool", concat!("mimic ", env!("CARGO_PKG_VERSION")));
    attr(&mut x, "variableNamingConvention", "structured");
    x.push_str(">\n  <CoSimulation");
    let c = &d.capabilities;
    attr(&mut x, "modelIdentifier", &d.model_name);
    attr(&mut x, "canHandleVariableCommunicationStepSize", bool_text(c.can_handle_variable_step_size));
    attr(&mut x, "canReturnEarlyAfterIntermediateUpdate", bool_text(c.can_return_early));
    attr(&mut x, "canGetAndSetFMUState", bool_text(c.can_get_and_set_state));
    attr(&mut x, "canSerializeFMUState", bool_text(c.can_serialize_state));
    attr(&mut x, "hasEventMode", "false");
    x.push_str("/>\n");

    let mut units: Vec<&str> = d.variables.iter().filter_map(|v| v.unit.as_deref()).collect();
    units.sort();
    units.dedup();
    if !units.is_empty() {
        x.push_str("  <UnitDefinitions>\n");
        for u in units {
            x.push_str("    <Unit");
            attr(&mut x, "name", u);
            x.push_str("/>\n");
        }
        x.push_str("  </UnitDefinitions>\n");
    }
    if let Some(step) = d.default_step_ns {
        x.push_str("  <DefaultExperiment");
        attr(&mut x, "stepSize", &format_secs(step));
        x.push_str("/>\n");
    }

    x.push_str("  <ModelVariables>\n");
    // FMI 3.0 requires exactly one independent variable; it is the `t` of `do_step`, not a
    // stored variable, so its value reference follows the unit's own.
    x.push_str("    <Float64");
    attr(&mut x, "name", "time");
    attr(&mut x, "valueReference", &d.variables.len().to_string());
    attr(&mut x, "causality", "independent");
    attr(&mut x, "variability", "continuous");
    attr(&mut x, "description", "simulation time");
    x.push_str("/>\n");
    for v in &d.variables {
        let _ = write!(x, "    <{}", v.ty.fmi_element());
        attr(&mut x, "name", &v.name);
        attr(&mut x, "valueReference", &v.vr.0.to_string());
        if let Some(text) = &v.description {
            attr(&mut x, "description", text);
        }
        attr(&mut x, "causality", v.causality.fmi_name());
        attr(&mut x, "variability", v.variability.fmi_name());
        let initial = if v.causality == Causality::Input { None } else { v.initial };
        if let Some(i) = initial {
            attr(&mut x, "initial", i.fmi_name());
        }
        let numeric = matches!(v.ty, VarType::F64 | VarType::I64);
        if numeric {
            if let Some(u) = &v.unit
                && v.ty == VarType::F64
            {
                attr(&mut x, "unit", u);
            }
            if let Some(m) = v.min {
                attr(&mut x, "min", &number_text(v.ty, m));
            }
            if let Some(m) = v.max {
                attr(&mut x, "max", &number_text(v.ty, m));
            }
        }
        let start = if initial == Some(Initial::Calculated) { None } else { v.start.as_ref() };
        let mut children = String::new();
        match start {
            Some(Value::Str(items)) => {
                for s in items {
                    children.push_str("      <Start");
                    attr(&mut children, "value", s);
                    children.push_str("/>\n");
                }
            }
            Some(val @ Value::Bytes(_)) => {
                for s in val.to_fmi_text().split(' ') {
                    children.push_str("      <Start");
                    attr(&mut children, "value", s);
                    children.push_str("/>\n");
                }
            }
            Some(val) => attr(&mut x, "start", &val.to_fmi_text()),
            None => {}
        }
        for dim in &v.dims {
            children.push_str("      <Dimension");
            attr(&mut children, "start", &dim.to_string());
            children.push_str("/>\n");
        }
        if children.is_empty() {
            x.push_str("/>\n");
        } else {
            x.push_str(">\n");
            x.push_str(&children);
            let _ = writeln!(x, "    </{}>", v.ty.fmi_element());
        }
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    for v in d.with_causality(Causality::Output) {
        x.push_str("    <Output");
        attr(&mut x, "valueReference", &v.vr.0.to_string());
        let deps: Vec<String> = v.depends_on.iter().map(|r| r.0.to_string()).collect();
        attr(&mut x, "dependencies", &deps.join(" "));
        x.push_str("/>\n");
    }
    for v in d.variables.iter().filter(|v| {
        (v.causality == Causality::Output && v.initial != Some(Initial::Exact)) || v.causality == Causality::CalculatedParameter
    }) {
        x.push_str("    <InitialUnknown");
        attr(&mut x, "valueReference", &v.vr.0.to_string());
        x.push_str("/>\n");
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

fn bool_text(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

fn number_text(ty: VarType, v: f64) -> String {
    if ty == VarType::I64 { format!("{}", v as i64) } else { format!("{v:e}") }
}
