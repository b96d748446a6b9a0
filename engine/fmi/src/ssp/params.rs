//! Parameter bindings: which value reaches which variable.
//!
//! As the standard says: names are prefixed with the binding's `prefix`, then mapped by its
//! parameter mapping (only mapped names apply when there is one), then resolved against the
//! element the binding is on: a component's variable by its name, a system's connector by
//! its name or an element's variable by `element.name` (recursively; every match gets the
//! value). Bindings on a system override those on its elements; later bindings override
//! earlier ones on the same element. Unlike the standard, a name that matches nothing is an
//! error (it is nearly always a typo), as is a value of the wrong type.

use super::Report;
use super::resolve::{Child, Impl, Tree};
use super::ssd::{Binding, MappingRef, SSD_FILE, Ssd};
use super::ssv::{self, Enums, Param, ParamSet, Vals};
use super::validate;
use super::xml::Transform;
use crate::archive::{self, Extracted};
use mimic_cosim::{ParamValue, VarType};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// The values bound to component variables and to system connectors.
#[derive(Default)]
pub(crate) struct Bound {
    /// Per leaf: variable -> value.
    pub leaf: Vec<BTreeMap<String, ParamValue>>,
    /// (system, connector) -> value, passed on to what the connector is connected to.
    pub sys: BTreeMap<(usize, String), Param>,
}

#[derive(Clone, Copy)]
enum Target {
    Leaf(usize),
    Sys(usize),
}

struct Ctx<'a, 't> {
    ssd: &'a Ssd,
    tree: &'a Tree<'t>,
    ssp: &'a Extracted,
}

/// Applies every binding of the hierarchy.
pub(crate) fn apply(ssd: &Ssd, tree: &Tree, ssp: &Extracted, rep: &mut Report) -> Bound {
    let mut out = Bound { leaf: vec![BTreeMap::new(); tree.leaves.len()], sys: BTreeMap::new() };
    let cx = Ctx { ssd, tree, ssp };
    system(&cx, 0, &mut out, rep);
    out
}

fn system(cx: &Ctx, s: usize, out: &mut Bound, rep: &mut Report) {
    for child in &cx.tree.systems[s].children {
        match *child {
            Child::Leaf(l) => {
                for b in &cx.tree.leaves[l].comp.bindings {
                    binding(cx, b, Target::Leaf(l), out, rep);
                }
            }
            Child::Sys(i) => system(cx, i, out, rep),
        }
    }
    for b in &cx.tree.systems[s].sys.bindings {
        binding(cx, b, Target::Sys(s), out, rep);
    }
}

/// Where `sourceBase="component"` sources are: inside the component's FMU.
fn base_dir(cx: &Ctx, b: &Binding, target: Target, rep: &mut Report) -> Option<PathBuf> {
    if !b.component_base {
        return Some(cx.ssp.dir.clone());
    }
    let Target::Leaf(l) = target else {
        rep.err(SSD_FILE, &b.tag, "sourceBase=\"component\" is only meaningful on a component");
        return None;
    };
    match &cx.tree.leaves[l].imp {
        Impl::Fmu { path, .. } => match archive::extract(path) {
            Ok(x) => Some(x.dir),
            Err(e) => {
                rep.err(SSD_FILE, &b.tag, e.to_string());
                None
            }
        },
        _ => {
            rep.err(SSD_FILE, &b.tag, "sourceBase=\"component\" needs a component with an FMU");
            None
        }
    }
}

fn binding(cx: &Ctx, b: &Binding, target: Target, out: &mut Bound, rep: &mut Report) {
    let loaded;
    let set: &ParamSet = match (&b.inline, &b.source) {
        (Some(inline), _) => inline,
        (None, Some(src)) => {
            let Some(dir) = base_dir(cx, b, target, rep) else { return };
            let Some(s) = ssv::read_set(&dir, src, (SSD_FILE, &b.tag), rep) else { return };
            loaded = s;
            &loaded
        }
        (None, None) => return, // reported by the parser
    };
    let read_mapping;
    let mapping = match &b.mapping {
        None => None,
        Some(MappingRef::Inline(m)) => Some(m),
        Some(MappingRef::File { source, component_base, tag }) => {
            let dir = if *component_base { base_dir(cx, b, target, rep) } else { Some(cx.ssp.dir.clone()) };
            let Some(m) = dir.and_then(|d| ssv::read_mapping(&d, source, (SSD_FILE, tag), rep)) else { return };
            read_mapping = m;
            Some(&read_mapping)
        }
    };
    for p in &set.params {
        let name = format!("{}{}", b.prefix, p.name);
        let mut targets = Vec::new();
        match mapping {
            None => targets.push((name, p.clone())),
            Some(m) => {
                for e in m.entries.iter().filter(|e| e.source == name) {
                    match e.transform.as_ref().map(|t| transform(p, t)).unwrap_or_else(|| Ok(p.clone())) {
                        Ok(mapped) => targets.push((e.target.clone(), mapped)),
                        Err(msg) => rep.err(&e.file, &e.tag, format!("parameter '{name}': {msg}")),
                    }
                }
            }
        }
        for (name, mut value) in targets {
            if let Err(msg) = resolve_enums(&mut value, &set.enums, &cx.ssd.enums) {
                rep.err(&p.file, &p.tag, msg);
                continue;
            }
            assign(cx, target, &name, value, b, out, rep);
        }
    }
}

fn assign(cx: &Ctx, target: Target, name: &str, p: Param, b: &Binding, out: &mut Bound, rep: &mut Report) {
    let via = format!("(bound by {} in {SSD_FILE})", b.tag);
    match target {
        Target::Leaf(l) => match leaf_value(cx.tree, l, name, &p) {
            Ok(Some(v)) => {
                out.leaf[l].insert(name.to_string(), v);
            }
            Ok(None) => {}
            Err(msg) => rep.err(&p.file, &p.tag, format!("{msg} {via}")),
        },
        Target::Sys(s) => {
            let found = resolve(cx.tree, s, name);
            if found.is_empty() {
                rep.err(
                    &p.file,
                    &p.tag,
                    format!("parameter '{name}' names nothing in {}: {} {via}", cx.tree.sys_label(s), why_not(cx.tree, s, name)),
                );
            }
            for m in found {
                match m {
                    Found::Leaf(l, var) => match leaf_value(cx.tree, l, &var, &p) {
                        Ok(Some(v)) => {
                            out.leaf[l].insert(var, v);
                        }
                        Ok(None) => {}
                        Err(msg) => rep.err(&p.file, &p.tag, format!("{msg} {via}")),
                    },
                    Found::Sys(s2, c) => {
                        out.sys.insert((s2, c), p.clone());
                    }
                }
            }
        }
    }
}

enum Found {
    Leaf(usize, String),
    Sys(usize, String),
}

/// Every variable or connector the hierarchical `name` denotes inside system `s`.
fn resolve(tree: &Tree, s: usize, name: &str) -> Vec<Found> {
    let node = &tree.systems[s];
    let mut out = Vec::new();
    if node.sys.connectors.iter().any(|c| c.name == name) {
        out.push(Found::Sys(s, name.to_string()));
    }
    for (i, e) in node.sys.elements.iter().enumerate() {
        let Some(rest) = name.strip_prefix(e.name()).and_then(|r| r.strip_prefix('.')) else { continue };
        match node.children[i] {
            Child::Leaf(l) => {
                let has = tree.leaves[l].model().is_none_or(|m| m.by_name(rest).is_some());
                if has {
                    out.push(Found::Leaf(l, rest.to_string()));
                }
            }
            Child::Sys(j) => out.extend(resolve(tree, j, rest)),
        }
    }
    out
}

fn why_not(tree: &Tree, s: usize, name: &str) -> String {
    let Some((head, rest)) = name.split_once('.') else {
        return format!("it has no connector '{name}' (component variables are named 'component.variable')");
    };
    match tree.element(s, head) {
        Some(Child::Leaf(l)) => match &tree.leaves[l].imp {
            Impl::Fmu { source, .. } => format!("component '{head}' has no variable '{rest}' (its FMU is '{source}')"),
            _ => format!("component '{head}' has no variable '{rest}'"),
        },
        Some(Child::Sys(_)) => format!("system '{head}' has nothing called '{rest}'"),
        None => format!("there is no element '{head}'"),
    }
}

/// The value `p` as a start value of variable `var` of leaf `l`; `Ok(None)` for a leaf that
/// could not be resolved (reported already).
pub(crate) fn leaf_value(tree: &Tree, l: usize, var: &str, p: &Param) -> Result<Option<ParamValue>, String> {
    let leaf = &tree.leaves[l];
    let who = format!("component '{}'", leaf.comp.name);
    match &leaf.imp {
        Impl::Broken => Ok(None),
        Impl::Mimic { .. } => Ok(Some(shape(elements(p, None)?, p.array || p.values.len() != 1))),
        Impl::Fmu { model, source, .. } => {
            let Some(v) = model.by_name(var) else {
                return Err(format!("{who} has no variable '{var}' (its FMU is '{source}')"));
            };
            if !validate::settable(v) {
                return Err(format!(
                    "{who}: '{var}' is a {} {} variable; FMI allows start values only where initial is exact or approx",
                    v.variability.fmi_name(),
                    v.causality.fmi_name()
                ));
            }
            let items = elements(p, Some(v.ty.lane())).map_err(|e| format!("{who}: '{var}' is {}: {e}", v.ty.name()))?;
            if items.len() != v.len() {
                return Err(format!("{who}: '{var}' has {} element(s), <ssv:{}> gives {}", v.len(), p.ty, items.len()));
            }
            Ok(Some(shape(items, !v.dims.is_empty())))
        }
    }
}

fn shape(mut items: Vec<ParamValue>, array: bool) -> ParamValue {
    if !array && items.len() == 1 { items.remove(0) } else { ParamValue::Array(items) }
}

/// The values of `p` as TOML values, converted to `lane` where that is lossless.
fn elements(p: &Param, lane: Option<VarType>) -> Result<Vec<ParamValue>, String> {
    let wrong = || format!("the value is <ssv:{}>", p.ty);
    Ok(match (&p.values, lane) {
        (Vals::Real(v), None | Some(VarType::F64)) => v.iter().map(|x| ParamValue::Float(*x)).collect(),
        (Vals::Int(v), Some(VarType::F64)) => v.iter().map(|x| ParamValue::Float(*x as f64)).collect(),
        (Vals::Int(v), None | Some(VarType::I64)) => v.iter().map(|x| ParamValue::Int(*x)).collect(),
        (Vals::Bool(v), None | Some(VarType::Bool)) => v.iter().map(|x| ParamValue::Bool(*x)).collect(),
        (Vals::Str(v), None | Some(VarType::Str)) => v.iter().map(|x| ParamValue::Str(x.clone())).collect(),
        (Vals::Binary(v), None | Some(VarType::Bytes)) => {
            v.iter().map(|b| ParamValue::Str(b.iter().map(|c| format!("{c:02x}")).collect())).collect()
        }
        (Vals::Enum(_), _) => return Err("unresolved enumeration".into()),
        _ => return Err(wrong()),
    })
}

/// Item names of an `ssv:Enumeration` value to numbers: a number as is, else the item of
/// the enumeration named by `name` (or the only enumeration defining it) in the parameter
/// file or the SSD.
fn resolve_enums(p: &mut Param, local: &Enums, ssd: &Enums) -> Result<(), String> {
    let Vals::Enum(names) = &p.values else { return Ok(()) };
    let mut out = Vec::new();
    for n in names {
        if let Ok(i) = n.parse::<i64>() {
            out.push(i);
            continue;
        }
        let lookup = |enums: &Enums| -> Vec<i64> {
            enums
                .iter()
                .filter(|(ty, _)| p.enum_type.as_ref().is_none_or(|want| want == *ty))
                .flat_map(|(_, items)| items.iter().filter(|(item, _)| item == n).map(|(_, v)| *v))
                .collect()
        };
        let mut hits = lookup(local);
        if hits.is_empty() {
            hits = lookup(ssd);
        }
        match hits.as_slice() {
            [v] => out.push(*v),
            [] => return Err(format!("enumeration item '{n}' is not defined by an <ssc:Enumeration> of the parameter file or the SSD")),
            _ => return Err(format!("enumeration item '{n}' is ambiguous: give the enumeration with name=\"...\"")),
        }
    }
    p.values = Vals::Int(out);
    Ok(())
}

/// Applies a mapping entry's (or a connection's) transformation to a parameter value.
pub(crate) fn transform(p: &Param, t: &Transform) -> Result<Param, String> {
    let mut q = p.clone();
    match (t, &p.values) {
        (Transform::Linear { factor, offset }, Vals::Real(v)) => q.values = Vals::Real(v.iter().map(|x| factor * x + offset).collect()),
        (Transform::Linear { .. }, _) => return Err(format!("a LinearTransformation applies to Real values, not <ssv:{}>", p.ty)),
        (Transform::Map { element, entries }, vals) => {
            let find = |s: &str| entries.iter().find(|(from, _)| from.trim() == s).map(|(_, to)| to.trim().to_string());
            q.values = match (element.as_str(), vals) {
                ("ssc:BooleanMappingTransformation", Vals::Bool(v)) => Vals::Bool(
                    v.iter()
                        .map(|b| {
                            find(&b.to_string())
                                .map_or(Ok(*b), |t| crate::ssp::xml::parse_bool(&t).ok_or(format!("target \"{t}\" is not a boolean")))
                        })
                        .collect::<Result<_, _>>()?,
                ),
                ("ssc:IntegerMappingTransformation", Vals::Int(v)) => Vals::Int(
                    v.iter()
                        .map(|i| {
                            find(&i.to_string())
                                .map_or(Ok(*i), |t| t.parse::<i64>().map_err(|_| format!("target \"{t}\" is not an integer")))
                        })
                        .collect::<Result<_, _>>()?,
                ),
                ("ssc:EnumerationMappingTransformation", Vals::Enum(v)) => {
                    Vals::Enum(v.iter().map(|n| find(n).unwrap_or_else(|| n.clone())).collect())
                }
                (el, _) => return Err(format!("<{el}> does not apply to <ssv:{}> values", p.ty)),
            };
        }
    }
    Ok(q)
}
