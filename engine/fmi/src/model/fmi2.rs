//! FMI 2.0 `modelDescription.xml` (`fmiVersion="2.0"`): `<ScalarVariable>` elements with
//! one `<Real>`, `<Integer>`, `<Boolean>`, `<String>` or `<Enumeration>` child; value
//! references are unique per base type only; `<ModelStructure><Outputs><Unknown index>`
//! counts variables from 1 in file order.

use super::*;
use roxmltree::Node;

pub(super) fn parse(ctx: &Ctx, root: Node) -> Result<FmuModel, FmiError> {
    let Some(cs) = root.children().find(|n| n.has_tag_name("CoSimulation")) else {
        let found = if root.children().any(|n| n.has_tag_name("ModelExchange")) { "ModelExchange" } else { "no interface element" };
        return Err(FmiError::NotCoSimulation { archive: ctx.archive.to_path_buf(), found: found.into() });
    };
    let cosim = CoSimulation {
        model_identifier: cs.attribute("modelIdentifier").ok_or_else(|| ctx.err("<CoSimulation> has no modelIdentifier"))?.to_string(),
        can_handle_variable_step_size: flag(cs, "canHandleVariableCommunicationStepSize"),
        can_get_and_set_state: flag(cs, "canGetAndSetFMUstate"),
        can_serialize_state: flag(cs, "canSerializeFMUstate"),
        can_return_early: false,
        needs_execution_tool: flag(cs, "needsExecutionTool"),
        can_be_instantiated_only_once_per_process: flag(cs, "canBeInstantiatedOnlyOncePerProcess"),
        has_event_mode: false,
    };
    let units = declared_units(root);
    let mut variables = Vec::new();
    // index (1-based, over every ScalarVariable) -> position in `variables`
    let mut by_index: Vec<Option<usize>> = Vec::new();
    if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
        for sv in mv.children().filter(|n| n.has_tag_name("ScalarVariable")) {
            match scalar_variable(ctx, sv, &units)? {
                // Aliases (two names, one value reference) are legal in FMI 2.0: both
                // names stay variables and read the same value.
                Some(v) => {
                    by_index.push(Some(variables.len()));
                    variables.push(v);
                }
                None => by_index.push(None),
            }
        }
    }
    let mut deps = Vec::new();
    if let Some(outs) =
        root.children().find(|n| n.has_tag_name("ModelStructure")).and_then(|ms| ms.children().find(|n| n.has_tag_name("Outputs")))
    {
        for u in outs.children().filter(|n| n.has_tag_name("Unknown")) {
            let at = |s: &str| -> Result<usize, FmiError> {
                s.trim()
                    .parse::<usize>()
                    .ok()
                    .and_then(|k| k.checked_sub(1))
                    .and_then(|k| by_index.get(k).copied().flatten())
                    .ok_or_else(|| ctx.err(format!("<ModelStructure><Outputs><Unknown index=\"{s}\"> names no variable")))
            };
            let i = at(u.attribute("index").unwrap_or(""))?;
            let listed = match u.attribute("dependencies") {
                None => None,
                Some(list) => Some(list.split_whitespace().map(at).collect::<Result<Vec<_>, _>>()?),
            };
            deps.push((i, listed));
        }
    }
    resolve_dependencies(&mut variables, deps);
    Ok(FmuModel {
        version: FmiVersion::V2,
        model_name: root.attribute("modelName").unwrap_or_default().to_string(),
        description: root.attribute("description").unwrap_or_default().to_string(),
        token: root.attribute("guid").ok_or_else(|| ctx.err("<fmiModelDescription> has no guid"))?.to_string(),
        generation_tool: root.attribute("generationTool").map(str::to_string),
        cosim,
        default_experiment: super::fmi3::default_experiment(ctx, root)?,
        variables,
    })
}

fn declared_units(root: Node) -> std::collections::HashMap<String, String> {
    let mut out = std::collections::HashMap::new();
    if let Some(td) = root.children().find(|n| n.has_tag_name("TypeDefinitions")) {
        for t in td.children().filter(|n| n.has_tag_name("SimpleType")) {
            let unit = t.children().find(|c| c.has_tag_name("Real")).and_then(|r| r.attribute("unit"));
            if let (Some(name), Some(unit)) = (t.attribute("name"), unit) {
                out.insert(name.to_string(), unit.to_string());
            }
        }
    }
    out
}

fn scalar_variable(ctx: &Ctx, sv: Node, units: &std::collections::HashMap<String, String>) -> Result<Option<FmuVariable>, FmiError> {
    let name = sv.attribute("name").ok_or_else(|| ctx.err("a <ScalarVariable> has no name"))?.to_string();
    let vr_text = sv.attribute("valueReference").ok_or_else(|| ctx.err(format!("variable '{name}' has no valueReference")))?;
    let vr: u32 = vr_text
        .trim()
        .parse()
        .map_err(|_| ctx.err(format!("variable '{name}': valueReference=\"{vr_text}\" is not an unsigned integer")))?;
    let Some(tnode) = sv.children().find(Node::is_element) else {
        return Err(ctx.err(format!("variable '{name}' has no type element (<Real>, <Integer>, ...)")));
    };
    let ty = match tnode.tag_name().name() {
        "Real" => FmiType::Float64,
        "Integer" => FmiType::Int32,
        "Boolean" => FmiType::Boolean,
        "String" => FmiType::String,
        "Enumeration" => FmiType::Enumeration,
        other => return Err(ctx.err(format!("variable '{name}': unknown type element <{other}>"))),
    };
    let Some(causality) = causality(ctx, &name, sv.attribute("causality"))? else { return Ok(None) };
    let variability = variability(ctx, &name, sv.attribute("variability"), ty)?;
    let initial = initial(ctx, &name, sv.attribute("initial"))?;
    let start_text = tnode.attribute("start").map(str::to_string);
    let start = match &start_text {
        None => None,
        Some(s) if ty == FmiType::String => Some(Value::Str(vec![s.clone()])),
        Some(s) => Some(parse_start(ctx, &name, ty, s)?),
    };
    let unit = tnode.attribute("unit").map(str::to_string).or_else(|| tnode.attribute("declaredType").and_then(|t| units.get(t).cloned()));
    Ok(Some(FmuVariable {
        name,
        vr,
        ty,
        causality,
        variability,
        initial,
        start,
        start_text,
        unit,
        description: sv.attribute("description").map(str::to_string),
        dims: Vec::new(),
        min: parse_f64_attr(ctx, tnode, "min")?,
        max: parse_f64_attr(ctx, tnode, "max")?,
        depends_on: Vec::new(),
    }))
}
