//! `SystemStructure.ssd`: parsed into plain structs (systems, components, connectors,
//! connections, parameter bindings, the default experiment, mimic's annotations). Nothing
//! here looks at the FMUs; see `resolve` and `validate` for that.

use super::Report;
use super::annotation::{self, MimicSystem, MimicUnit};
use super::ssv::{self, Enums, Mapping, ParamSet};
use super::xml::{self, Ns, Transform};
use crate::archive::Extracted;
use roxmltree::Node;

/// The file every SSP holds.
pub const SSD_FILE: &str = "SystemStructure.ssd";

/// The connector type elements (`ssc:GTypeChoice`, SSP 1.0 and 2.0).
pub const TYPES: [&str; 17] = [
    "Real",
    "Float64",
    "Float32",
    "Integer",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Enumeration",
    "Binary",
    "Clock",
];

pub(crate) struct Ssd {
    pub name: String,
    pub version: String,
    pub root: System,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub mimic: Option<MimicSystem>,
    /// `ssd:Enumerations` (for enumeration parameter values given by item name).
    pub enums: Enums,
}

pub(crate) struct System {
    pub name: String,
    pub connectors: Vec<Connector>,
    pub bindings: Vec<Binding>,
    pub elements: Vec<Element>,
    pub connections: Vec<Connection>,
}

pub(crate) enum Element {
    Component(Component),
    System(System),
}

impl Element {
    pub fn name(&self) -> &str {
        match self {
            Element::Component(c) => &c.name,
            Element::System(s) => &s.name,
        }
    }
}

pub(crate) struct Component {
    pub name: String,
    pub tag: String,
    /// The MIME type (default `application/x-fmu-sharedlibrary`).
    pub mime: String,
    pub source: Option<String>,
    pub implementation: Option<String>,
    pub connectors: Vec<Connector>,
    pub bindings: Vec<Binding>,
    pub mimic: MimicUnit,
}

#[derive(Clone, Debug)]
pub(crate) struct Connector {
    pub name: String,
    pub kind: String,
    /// The type element's name (`Real`, `Int32`, ...), when one is given.
    pub ty: Option<String>,
    pub unit: Option<String>,
    pub tag: String,
}

pub(crate) struct Connection {
    pub start_element: Option<String>,
    pub start_connector: String,
    pub end_element: Option<String>,
    pub end_connector: String,
    pub transform: Option<Transform>,
    pub suppress_unit_conversion: bool,
    /// The whole tag, and the tag with only the start or only the end attributes.
    pub tag: String,
    pub start_tag: String,
    pub end_tag: String,
}

pub(crate) struct Binding {
    pub tag: String,
    pub source: Option<String>,
    /// `sourceBase="component"`: `source` is inside the component's FMU.
    pub component_base: bool,
    pub prefix: String,
    pub inline: Option<ParamSet>,
    pub mapping: Option<MappingRef>,
}

pub(crate) enum MappingRef {
    Inline(Mapping),
    File { source: String, component_base: bool, tag: String },
}

/// Reads and parses the SSD of an extracted archive; `None` when it cannot be read at all
/// (the problem is in `rep`).
pub(crate) fn read(ssp: &Extracted, rep: &mut Report) -> Option<Ssd> {
    let text = match ssp.read_text(SSD_FILE) {
        Ok(t) => t,
        Err(_) => {
            let found: Vec<String> = ssp.list("").into_iter().filter(|f| !f.starts_with('.')).collect();
            rep.err(SSD_FILE, "", format!("the archive has no {SSD_FILE} at its root (it has: {})", shown(&found)));
            return None;
        }
    };
    let doc = match roxmltree::Document::parse(&text) {
        Ok(d) => d,
        Err(e) => {
            rep.err(SSD_FILE, "", format!("not well-formed XML: {e}"));
            return None;
        }
    };
    let root = doc.root_element();
    if !xml::check_root(root, Ns::Ssd, "SystemStructureDescription", SSD_FILE, rep) {
        return None;
    }
    xml::check_namespaces(root, SSD_FILE, rep);
    let version = root.attribute("version").unwrap_or("").to_string();
    if !matches!(version.as_str(), "1.0" | "2.0") {
        rep.warn(
            SSD_FILE,
            &xml::tag(root, &["name", "version"]),
            format!("version \"{version}\" is not 1.0 or 2.0; reading it as SSP 1.0"),
        );
    }
    let Some(sys) = xml::child(root, "System") else {
        rep.err(SSD_FILE, &xml::tag(root, &["name"]), "there is no <ssd:System>");
        return None;
    };
    let enums = ssv::enumerations(root, SSD_FILE, rep);
    let mut ssd = Ssd {
        name: root.attribute("name").unwrap_or("system").to_string(),
        version,
        root: system(sys, rep),
        start: None,
        stop: None,
        mimic: None,
        enums,
    };
    if let Some(de) = xml::child(root, "DefaultExperiment") {
        let t = xml::tag(de, &["startTime", "stopTime"]);
        ssd.start = xml::f64_attr(de, "startTime", SSD_FILE, &t, rep);
        ssd.stop = xml::f64_attr(de, "stopTime", SSD_FILE, &t, rep);
    }
    // The annotation may sit on the root element or on its system.
    for holder in [root, sys] {
        if ssd.mimic.is_none() {
            ssd.mimic = annotation::system(holder, SSD_FILE, rep);
        }
    }
    Some(ssd)
}

fn shown(list: &[String]) -> String {
    if list.is_empty() { "nothing".into() } else { list.join(", ") }
}

fn system(node: Node, rep: &mut Report) -> System {
    let mut elements = Vec::new();
    if let Some(els) = xml::child(node, "Elements") {
        for e in els.children().filter(|c| c.is_element() && xml::ns_of(*c).is_some()) {
            match e.tag_name().name() {
                "Component" => elements.push(Element::Component(component(e, rep))),
                "System" => elements.push(Element::System(system(e, rep))),
                other => rep.err(
                    SSD_FILE,
                    &xml::tag(e, &["name", "dictionary"]),
                    format!(
                        "<ssd:{other}> is not supported (mimic reads components and nested systems; signal dictionaries are not supported)"
                    ),
                ),
            }
        }
    }
    let mut connections = Vec::new();
    if let Some(cs) = xml::child(node, "Connections") {
        for c in xml::children(cs, "Connection") {
            if let Some(conn) = connection(c, rep) {
                connections.push(conn);
            }
        }
    }
    System {
        name: node.attribute("name").unwrap_or("").to_string(),
        connectors: connectors(node, rep),
        bindings: bindings(node, rep),
        elements,
        connections,
    }
}

fn component(node: Node, rep: &mut Report) -> Component {
    let tag = xml::tag(node, &["name", "source"]);
    Component {
        name: node.attribute("name").unwrap_or("").to_string(),
        mime: node.attribute("type").unwrap_or("application/x-fmu-sharedlibrary").trim().to_string(),
        source: node.attribute("source").map(str::to_string),
        implementation: node.attribute("implementation").map(str::to_string),
        connectors: connectors(node, rep),
        bindings: bindings(node, rep),
        mimic: annotation::unit(node, SSD_FILE, &tag, rep),
        tag,
    }
}

fn connectors(node: Node, rep: &mut Report) -> Vec<Connector> {
    let Some(cs) = xml::child(node, "Connectors") else { return Vec::new() };
    xml::children(cs, "Connector")
        .map(|c| {
            let tag = xml::tag(c, &["name", "kind"]);
            let ty = c.children().find(|t| t.is_element() && xml::ns_of(*t).is_some() && TYPES.contains(&t.tag_name().name()));
            if xml::child(c, "Dimension").is_some() {
                rep.warn(
                    SSD_FILE,
                    &tag,
                    "array connectors (<ssc:Dimension>) are taken as given by the FMU; the declared dimensions are not checked",
                );
            }
            Connector {
                name: c.attribute("name").unwrap_or("").to_string(),
                kind: c.attribute("kind").unwrap_or("").to_string(),
                ty: ty.map(|t| t.tag_name().name().to_string()),
                unit: ty.and_then(|t| t.attribute("unit")).map(str::to_string),
                tag,
            }
        })
        .collect()
}

fn connection(node: Node, rep: &mut Report) -> Option<Connection> {
    let tag = xml::tag(node, &["startElement", "startConnector", "endElement", "endConnector"]);
    for a in ["startIndices", "endIndices"] {
        if node.attribute(a).is_some() {
            rep.err(SSD_FILE, &tag, format!("{a} is not supported: mimic connects whole connectors (arrays element-wise)"));
        }
    }
    let (Some(sc), Some(ec)) = (node.attribute("startConnector"), node.attribute("endConnector")) else {
        rep.err(SSD_FILE, &tag, "startConnector and endConnector are required");
        return None;
    };
    let suppress = node.attribute("suppressUnitConversion").and_then(xml::parse_bool).unwrap_or(false);
    Some(Connection {
        start_element: node.attribute("startElement").map(str::to_string),
        start_connector: sc.to_string(),
        end_element: node.attribute("endElement").map(str::to_string),
        end_connector: ec.to_string(),
        transform: xml::transform(node, SSD_FILE, &tag, rep),
        suppress_unit_conversion: suppress,
        start_tag: xml::tag(node, &["startElement", "startConnector"]),
        end_tag: xml::tag(node, &["endElement", "endConnector"]),
        tag,
    })
}

fn bindings(node: Node, rep: &mut Report) -> Vec<Binding> {
    let Some(bs) = xml::child(node, "ParameterBindings") else { return Vec::new() };
    let mut out = Vec::new();
    for b in xml::children(bs, "ParameterBinding") {
        let tag = xml::tag(b, &["source", "prefix"]);
        let mime = b.attribute("type").unwrap_or("application/x-ssp-parameter-set");
        if mime != "application/x-ssp-parameter-set" {
            rep.err(SSD_FILE, &tag, format!("parameter source type '{mime}' is not supported (only application/x-ssp-parameter-set)"));
            continue;
        }
        let component_base = match b.attribute("sourceBase").unwrap_or("SSD") {
            "SSD" => false,
            "component" => true,
            other => {
                rep.err(SSD_FILE, &tag, format!("sourceBase=\"{other}\" is neither SSD nor component"));
                continue;
            }
        };
        let inline = xml::child(b, "ParameterValues").and_then(|pv| match xml::child(pv, "ParameterSet") {
            Some(set) => ssv::parse_set(set, SSD_FILE, rep),
            None => {
                rep.err(SSD_FILE, &tag, "<ssd:ParameterValues> holds no <ssv:ParameterSet>");
                None
            }
        });
        let source = b.attribute("source").map(str::to_string);
        if source.is_some() && xml::child(b, "ParameterValues").is_some() {
            rep.err(SSD_FILE, &tag, "a binding has either a source or inline <ssd:ParameterValues>, not both");
        }
        if source.is_none() && xml::child(b, "ParameterValues").is_none() {
            rep.err(SSD_FILE, &tag, "the binding has neither a source nor <ssd:ParameterValues>");
        }
        let mapping = xml::child(b, "ParameterMapping").and_then(|m| {
            let mtag = xml::tag(m, &["source"]);
            if let Some(src) = m.attribute("source") {
                let component_base = m.attribute("sourceBase") == Some("component");
                return Some(MappingRef::File { source: src.to_string(), component_base, tag: mtag });
            }
            match xml::child(m, "ParameterMapping") {
                Some(inner) => ssv::parse_mapping(inner, SSD_FILE, rep).map(MappingRef::Inline),
                None => {
                    rep.err(SSD_FILE, &mtag, "<ssd:ParameterMapping> has neither a source nor an inline <ssm:ParameterMapping>");
                    None
                }
            }
        });
        out.push(Binding { tag, source, component_base, prefix: b.attribute("prefix").unwrap_or("").to_string(), inline, mapping });
    }
    out
}
