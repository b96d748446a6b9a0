//! Parameter values (`.ssv`, `ssv:ParameterSet`, inline or in a file) and parameter
//! mappings (`.ssm`, `ssm:ParameterMapping`), and the `Enumerations` both can carry.

use super::Report;
use super::xml::{self, Ns, Transform};
use roxmltree::Node;
use std::collections::BTreeMap;
use std::path::{Component, Path};

/// Enumeration name -> items (name, value).
pub(crate) type Enums = BTreeMap<String, Vec<(String, i64)>>;

/// A parameter set as read.
pub(crate) struct ParamSet {
    pub params: Vec<Param>,
    pub enums: Enums,
}

/// One `ssv:Parameter`.
#[derive(Clone, Debug)]
pub(crate) struct Param {
    pub name: String,
    /// The type element as written (`Real`, `Int32`, `Boolean`, ...).
    pub ty: String,
    pub values: Vals,
    /// Whether the parameter has `Dimension`s (an array, even of one element).
    pub array: bool,
    /// `ssv:Enumeration name="..."`.
    pub enum_type: Option<String>,
    /// Where it was written: the file inside the archive and the element.
    pub file: String,
    pub tag: String,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Vals {
    Real(Vec<f64>),
    Int(Vec<i64>),
    Bool(Vec<bool>),
    Str(Vec<String>),
    /// Enumeration item names, resolved to numbers when applied.
    Enum(Vec<String>),
    Binary(Vec<Vec<u8>>),
}

impl Vals {
    pub fn len(&self) -> usize {
        match self {
            Vals::Real(v) => v.len(),
            Vals::Int(v) => v.len(),
            Vals::Bool(v) => v.len(),
            Vals::Str(v) => v.len(),
            Vals::Enum(v) => v.len(),
            Vals::Binary(v) => v.len(),
        }
    }
}

/// A parameter mapping.
pub(crate) struct Mapping {
    pub entries: Vec<MapEntry>,
}

pub(crate) struct MapEntry {
    pub source: String,
    pub target: String,
    pub transform: Option<Transform>,
    pub file: String,
    pub tag: String,
}

const INTEGERS: [&str; 9] = ["Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64"];

/// Parses an `ssv:ParameterSet` element found in `file`.
pub(crate) fn parse_set(node: Node, file: &str, rep: &mut Report) -> Option<ParamSet> {
    let enums = enumerations(node, file, rep);
    let Some(ps) = xml::child(node, "Parameters") else {
        rep.err(file, &xml::tag(node, &["name"]), "the parameter set has no <ssv:Parameters>");
        return None;
    };
    let mut params = Vec::new();
    for p in xml::children(ps, "Parameter") {
        let tag = xml::tag(p, &["name"]);
        let Some(name) = p.attribute("name") else {
            rep.err(file, &tag, "the parameter has no name");
            continue;
        };
        let Some(t) = p.children().find(|c| {
            c.is_element() && xml::ns_of(*c).is_some() && c.tag_name().name() != "Dimension" && c.tag_name().name() != "Annotations"
        }) else {
            rep.err(
                file,
                &tag,
                "the parameter has no value element (<ssv:Real value=...>, <ssv:Integer>, <ssv:Boolean>, <ssv:String>, <ssv:Enumeration>)",
            );
            continue;
        };
        let ty = t.tag_name().name().to_string();
        let items = items(t);
        let bad = |rep: &mut Report, what: &str| rep.err(file, &tag, format!("<ssv:{ty}> value \"{}\" is not {what}", items.join(" ")));
        if items.is_empty() {
            rep.err(file, &tag, format!("<ssv:{ty}> has no value"));
            continue;
        }
        let values = match ty.as_str() {
            "Real" | "Float64" | "Float32" => match items.iter().map(|s| s.parse::<f64>()).collect::<Result<Vec<_>, _>>() {
                Ok(v) => Vals::Real(v),
                Err(_) => {
                    bad(rep, "a number");
                    continue;
                }
            },
            t if INTEGERS.contains(&t) => match items.iter().map(|s| s.parse::<i64>()).collect::<Result<Vec<_>, _>>() {
                Ok(v) => Vals::Int(v),
                Err(_) => {
                    bad(rep, "an integer (within -2^63 .. 2^63-1)");
                    continue;
                }
            },
            "Boolean" => match items.iter().map(|s| xml::parse_bool(s)).collect::<Option<Vec<_>>>() {
                Some(v) => Vals::Bool(v),
                None => {
                    bad(rep, "a boolean (true, false, 1, 0)");
                    continue;
                }
            },
            "String" => Vals::Str(items.clone()),
            "Enumeration" => Vals::Enum(items.clone()),
            "Binary" => match items.iter().map(|s| crate::model::parse_hex(s)).collect::<Option<Vec<_>>>() {
                Some(v) => Vals::Binary(v),
                None => {
                    bad(rep, "hex-encoded binary data");
                    continue;
                }
            },
            other => {
                rep.err(file, &tag, format!("<ssv:{other}> is not a parameter type"));
                continue;
            }
        };
        params.push(Param {
            name: name.to_string(),
            ty,
            values,
            array: xml::child(p, "Dimension").is_some(),
            enum_type: t.attribute("name").map(str::to_string),
            file: file.to_string(),
            tag,
        });
    }
    Some(ParamSet { params, enums })
}

/// The values of a type element: its `value` attribute (numbers and booleans
/// space-separated) or its `Value` children (strings, enumerations, binaries).
fn items(t: Node) -> Vec<String> {
    let kids: Vec<String> = xml::children(t, "Value")
        .map(|v| v.attribute("value").map(str::to_string).unwrap_or_else(|| v.text().unwrap_or("").to_string()))
        .collect();
    if !kids.is_empty() {
        return kids;
    }
    match (t.tag_name().name(), t.attribute("value")) {
        (_, None) => Vec::new(),
        ("String", Some(v)) => vec![v.to_string()],
        (_, Some(v)) => v.split_whitespace().map(str::to_string).collect(),
    }
}

/// Parses an `ssm:ParameterMapping` element found in `file`.
pub(crate) fn parse_mapping(node: Node, file: &str, rep: &mut Report) -> Option<Mapping> {
    let mut entries = Vec::new();
    for e in xml::children(node, "MappingEntry") {
        let tag = xml::tag(e, &["source", "target"]);
        let (Some(source), Some(target)) = (e.attribute("source"), e.attribute("target")) else {
            rep.err(file, &tag, "a mapping entry needs source and target");
            continue;
        };
        let transform = xml::transform(e, file, &tag, rep);
        entries.push(MapEntry { source: source.to_string(), target: target.to_string(), transform, file: file.to_string(), tag });
    }
    Some(Mapping { entries })
}

/// `Enumerations` of a root element (SSD, SSV).
pub(crate) fn enumerations(root: Node, file: &str, rep: &mut Report) -> Enums {
    let mut out = Enums::new();
    let Some(es) = xml::child(root, "Enumerations") else { return out };
    for e in xml::children(es, "Enumeration") {
        let tag = xml::tag(e, &["name"]);
        let mut items = Vec::new();
        for i in xml::children(e, "Item") {
            match (i.attribute("name"), i.attribute("value").and_then(|v| v.trim().parse::<i64>().ok())) {
                (Some(n), Some(v)) => items.push((n.to_string(), v)),
                _ => rep.err(file, &tag, format!("{}: an item needs a name and an integer value", xml::tag(i, &["name", "value"]))),
            }
        }
        out.insert(e.attribute("name").unwrap_or("").to_string(), items);
    }
    out
}

/// Reads (from `dir`: the archive, or an FMU for `sourceBase="component"`) a stand-alone `.ssv` (`ns` = Ssv, root `ParameterSet`) or `.ssm` (`ns` = Ssm, root
/// `ParameterMapping`) file named `rel` under `dir`; a missing file is reported against
/// the referencing element (`from_file`, `from_tag`), a malformed one against itself.
fn read_xml<T>(
    dir: &Path,
    rel: &str,
    what: &str,
    from: (&str, &str),
    rep: &mut Report,
    parse: impl FnOnce(roxmltree::Document, &mut Report) -> Option<T>,
) -> Option<T> {
    let rel = xml::percent_decode(rel);
    if Path::new(&rel).components().any(|c| !matches!(c, Component::Normal(_) | Component::CurDir)) {
        rep.err(from.0, from.1, format!("the {what} '{rel}' is not a relative path inside the archive"));
        return None;
    }
    let text = match std::fs::read_to_string(dir.join(&rel)) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            rep.err(from.0, from.1, format!("the {what} '{rel}' is not in the archive"));
            return None;
        }
        Err(e) => {
            rep.err(from.0, from.1, format!("the {what} '{rel}' cannot be read: {e}"));
            return None;
        }
    };
    match roxmltree::Document::parse(&text) {
        Ok(doc) => parse(doc, rep),
        Err(e) => {
            rep.err(&rel, "", format!("not well-formed XML: {e}"));
            None
        }
    }
}

/// Reads a `.ssv` file.
pub(crate) fn read_set(dir: &Path, rel: &str, from: (&str, &str), rep: &mut Report) -> Option<ParamSet> {
    let file = xml::percent_decode(rel);
    read_xml(dir, rel, "parameter file", from, rep, |doc, rep| {
        let root = doc.root_element();
        if !xml::check_root(root, Ns::Ssv, "ParameterSet", &file, rep) {
            return None;
        }
        xml::check_namespaces(root, &file, rep);
        parse_set(root, &file, rep)
    })
}

/// Reads a `.ssm` file.
pub(crate) fn read_mapping(dir: &Path, rel: &str, from: (&str, &str), rep: &mut Report) -> Option<Mapping> {
    let file = xml::percent_decode(rel);
    read_xml(dir, rel, "parameter mapping", from, rep, |doc, rep| {
        let root = doc.root_element();
        if !xml::check_root(root, Ns::Ssm, "ParameterMapping", &file, rep) {
            return None;
        }
        xml::check_namespaces(root, &file, rep);
        parse_mapping(root, &file, rep)
    })
}
