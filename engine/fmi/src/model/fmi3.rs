//! FMI 3.0 `modelDescription.xml` (`fmiVersion="3.0"`): `<ModelVariables>` holds one
//! element per typed variable (`<Float64>`, `<Int8>`, ..., `<Binary>`), arrays carry
//! `<Dimension>` children, and `<ModelStructure>` lists outputs by value reference.

use super::*;
use roxmltree::Node;
use std::collections::HashMap;

pub(super) fn parse(ctx: &Ctx, root: Node) -> Result<FmuModel, FmiError> {
    let cosim_node = root.children().find(|n| n.has_tag_name("CoSimulation"));
    let Some(cs) = cosim_node else {
        let found: Vec<&str> = root
            .children()
            .filter(|n| n.has_tag_name("ModelExchange") || n.has_tag_name("ScheduledExecution"))
            .map(|n| n.tag_name().name())
            .collect();
        let found = if found.is_empty() { "no interface element".to_string() } else { found.join(", ") };
        return Err(FmiError::NotCoSimulation { archive: ctx.archive.to_path_buf(), found });
    };
    let cosim = CoSimulation {
        model_identifier: cs.attribute("modelIdentifier").ok_or_else(|| ctx.err("<CoSimulation> has no modelIdentifier"))?.to_string(),
        can_handle_variable_step_size: flag(cs, "canHandleVariableCommunicationStepSize"),
        can_get_and_set_state: flag(cs, "canGetAndSetFMUState"),
        can_serialize_state: flag(cs, "canSerializeFMUState"),
        can_return_early: flag(cs, "canReturnEarlyAfterIntermediateUpdate"),
        needs_execution_tool: flag(cs, "needsExecutionTool"),
        can_be_instantiated_only_once_per_process: flag(cs, "canBeInstantiatedOnlyOncePerProcess"),
        has_event_mode: flag(cs, "hasEventMode"),
    };
    let units = declared_units(root);
    let mut variables = Vec::new();
    let mut by_vr: HashMap<u32, usize> = HashMap::new();
    if let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) {
        for node in mv.children().filter(Node::is_element) {
            let Some(var) = variable(ctx, node, &units)? else { continue };
            if by_vr.insert(var.vr, variables.len()).is_some() {
                return Err(ctx.err(format!("variable '{}': value reference {} is used twice", var.name, var.vr)));
            }
            variables.push(var);
        }
    }
    resolve_dims(ctx, root, &mut variables, &by_vr)?;
    let mut deps = Vec::new();
    if let Some(ms) = root.children().find(|n| n.has_tag_name("ModelStructure")) {
        for out in ms.children().filter(|n| n.has_tag_name("Output")) {
            let vr = u32_attr(ctx, out, "valueReference")?;
            let Some(&i) = by_vr.get(&vr) else {
                return Err(ctx.err(format!("<ModelStructure><Output valueReference=\"{vr}\"> names no variable")));
            };
            let listed = match out.attribute("dependencies") {
                None => None,
                Some(list) => Some(
                    list.split_whitespace()
                        .map(|s| {
                            s.parse::<u32>()
                                .ok()
                                .and_then(|vr| by_vr.get(&vr).copied())
                                .ok_or_else(|| ctx.err(format!("output '{}': dependency \"{s}\" names no variable", variables[i].name)))
                        })
                        .collect::<Result<Vec<_>, _>>()?,
                ),
            };
            deps.push((i, listed));
        }
    }
    resolve_dependencies(&mut variables, deps);
    Ok(FmuModel {
        version: FmiVersion::V3,
        model_name: root.attribute("modelName").unwrap_or_default().to_string(),
        description: root.attribute("description").unwrap_or_default().to_string(),
        token: root.attribute("instantiationToken").ok_or_else(|| ctx.err("<fmiModelDescription> has no instantiationToken"))?.to_string(),
        generation_tool: root.attribute("generationTool").map(str::to_string),
        cosim,
        default_experiment: default_experiment(ctx, root)?,
        variables,
    })
}

pub(super) fn default_experiment(ctx: &Ctx, root: Node) -> Result<DefaultExperiment, FmiError> {
    let Some(de) = root.children().find(|n| n.has_tag_name("DefaultExperiment")) else {
        return Ok(DefaultExperiment::default());
    };
    Ok(DefaultExperiment {
        start: parse_f64_attr(ctx, de, "startTime")?,
        stop: parse_f64_attr(ctx, de, "stopTime")?,
        tolerance: parse_f64_attr(ctx, de, "tolerance")?,
        step: parse_f64_attr(ctx, de, "stepSize")?,
    })
}

/// `declaredType` name -> unit, from `<TypeDefinitions>`.
fn declared_units(root: Node) -> HashMap<String, String> {
    let mut out = HashMap::new();
    if let Some(td) = root.children().find(|n| n.has_tag_name("TypeDefinitions")) {
        for t in td.children().filter(Node::is_element) {
            if let (Some(name), Some(unit)) = (t.attribute("name"), t.attribute("unit")) {
                out.insert(name.to_string(), unit.to_string());
            }
        }
    }
    out
}

fn type_of(tag: &str) -> Option<FmiType> {
    use FmiType::*;
    Some(match tag {
        "Float32" => Float32,
        "Float64" => Float64,
        "Int8" => Int8,
        "UInt8" => UInt8,
        "Int16" => Int16,
        "UInt16" => UInt16,
        "Int32" => Int32,
        "UInt32" => UInt32,
        "Int64" => Int64,
        "UInt64" => UInt64,
        "Boolean" => Boolean,
        "String" => String,
        "Binary" => Binary,
        "Enumeration" => Enumeration,
        _ => return None,
    })
}

fn u32_attr(ctx: &Ctx, node: Node, name: &str) -> Result<u32, FmiError> {
    let text = node.attribute(name).ok_or_else(|| ctx.err(format!("<{}> has no {name}", node.tag_name().name())))?;
    text.trim().parse().map_err(|_| ctx.err(format!("<{}> {name}=\"{text}\" is not an unsigned integer", node.tag_name().name())))
}

fn variable(ctx: &Ctx, node: Node, units: &HashMap<String, String>) -> Result<Option<FmuVariable>, FmiError> {
    let tag = node.tag_name().name();
    let name = node.attribute("name").ok_or_else(|| ctx.err(format!("a <{tag}> variable has no name")))?.to_string();
    let Some(ty) = type_of(tag) else {
        // Clocks need event mode, which mimic does not use.
        tracing::debug!(target: "mimic::fmu", "{}: variable '{name}' of type {tag} left out", ctx.archive.display());
        return Ok(None);
    };
    let vr = u32_attr(ctx, node, "valueReference")?;
    let Some(causality) = causality(ctx, &name, node.attribute("causality"))? else { return Ok(None) };
    let variability = variability(ctx, &name, node.attribute("variability"), ty)?;
    let initial = initial(ctx, &name, node.attribute("initial"))?;
    let start_text: Option<String> = match node.attribute("start") {
        Some(s) => Some(s.to_string()),
        None => {
            let starts: Vec<&str> = node.children().filter(|c| c.has_tag_name("Start")).filter_map(|c| c.attribute("value")).collect();
            if starts.is_empty() { None } else { Some(starts.join("\u{0}")) }
        }
    };
    let start = match &start_text {
        None => None,
        Some(text) if ty == FmiType::String => Some(Value::Str(text.split('\u{0}').map(str::to_string).collect())),
        Some(text) if ty == FmiType::UInt64 && uint64_beyond_lane(text) => {
            // The FMU's own start stands; mimic shows it as text and refuses to read the
            // value into its i64 lane (an error naming the variable), never wrapping it.
            None
        }
        Some(text) => Some(parse_start(ctx, &name, ty, &text.replace('\u{0}', " "))?),
    };
    let unit = node.attribute("unit").map(str::to_string).or_else(|| node.attribute("declaredType").and_then(|t| units.get(t).cloned()));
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
        description: node.attribute("description").map(str::to_string),
        dims: Vec::new(),
        min: parse_f64_attr(ctx, node, "min")?,
        max: parse_f64_attr(ctx, node, "max")?,
        depends_on: Vec::new(),
    }))
}

/// Array sizes: `<Dimension start="n"/>` or `<Dimension valueReference="vr"/>` (the start
/// value of a structural parameter).
fn resolve_dims(ctx: &Ctx, root: Node, variables: &mut [FmuVariable], by_vr: &HashMap<u32, usize>) -> Result<(), FmiError> {
    let Some(mv) = root.children().find(|n| n.has_tag_name("ModelVariables")) else { return Ok(()) };
    let mut dims_of: Vec<(usize, Vec<usize>)> = Vec::new();
    for node in mv.children().filter(Node::is_element) {
        let Some(vr) = node.attribute("valueReference").and_then(|s| s.trim().parse::<u32>().ok()) else { continue };
        let Some(&i) = by_vr.get(&vr) else { continue };
        let mut dims = Vec::new();
        for d in node.children().filter(|c| c.has_tag_name("Dimension")) {
            let name = &variables[i].name;
            if let Some(s) = d.attribute("start") {
                dims.push(
                    s.trim()
                        .parse::<usize>()
                        .map_err(|_| ctx.err(format!("variable '{name}': <Dimension start=\"{s}\"> is not a size")))?,
                );
            } else if let Some(s) = d.attribute("valueReference") {
                let size = s
                    .trim()
                    .parse::<u32>()
                    .ok()
                    .and_then(|r| by_vr.get(&r))
                    .and_then(|&j| match &variables[j].start {
                        Some(Value::I64(v)) if v.len() == 1 && v[0] >= 0 => Some(v[0] as usize),
                        _ => None,
                    })
                    .ok_or_else(|| {
                        ctx.err(format!(
                            "variable '{name}': <Dimension valueReference=\"{s}\"> names no integer structural parameter with a start value"
                        ))
                    })?;
                dims.push(size);
            } else {
                return Err(ctx.err(format!("variable '{name}': <Dimension> has neither start nor valueReference")));
            }
        }
        if !dims.is_empty() {
            dims_of.push((i, dims));
        }
    }
    for (i, dims) in dims_of {
        let v = &mut variables[i];
        let n: usize = dims.iter().product();
        v.dims = dims;
        if let Some(start) = &v.start {
            let got = start.len();
            if got == 1 && n > 1 {
                // One start value for a whole array: every element starts there.
                v.start = Some(repeat(start, n));
            } else if got != n {
                return Err(ctx.err(format!("variable '{}': {got} start values for an array of {n} elements", v.name)));
            }
        }
    }
    Ok(())
}

/// Whether a UInt64 start text holds a valid value above `i64::MAX`.
fn uint64_beyond_lane(text: &str) -> bool {
    let items: Vec<&str> = text.split(|c: char| c.is_whitespace() || c == '\u{0}').filter(|s| !s.is_empty()).collect();
    items.iter().all(|s| s.parse::<u64>().is_ok()) && items.iter().any(|s| s.parse::<u64>().is_ok_and(|x| x > i64::MAX as u64))
}

fn repeat(v: &Value, n: usize) -> Value {
    match v {
        Value::F64(x) => Value::F64(vec![x[0]; n]),
        Value::I64(x) => Value::I64(vec![x[0]; n]),
        Value::Bool(x) => Value::Bool(vec![x[0]; n]),
        Value::Str(x) => Value::Str(vec![x[0].clone(); n]),
        Value::Bytes(x) => Value::Bytes(vec![x[0].clone(); n]),
    }
}
