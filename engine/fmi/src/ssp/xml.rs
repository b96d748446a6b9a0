//! Reading SSP XML: the namespaces, element lookup by local name, the start tags that
//! messages quote, numbers, and the transformation elements shared by SSD connections and
//! SSM mapping entries.

use super::Report;
use roxmltree::Node;

/// The SSP namespaces. SSP 2.0 kept the SSP 1.0 URIs; the `SSP2` spelling is accepted too.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Ns {
    Ssd,
    Ssc,
    Ssv,
    Ssm,
    Ssb,
}

impl Ns {
    /// The schema name in the URI (`http://ssp-standard.org/SSP1/<name>`).
    pub fn schema(self) -> &'static str {
        match self {
            Ns::Ssd => "SystemStructureDescription",
            Ns::Ssc => "SystemStructureCommon",
            Ns::Ssv => "SystemStructureParameterValues",
            Ns::Ssm => "SystemStructureParameterMapping",
            Ns::Ssb => "SystemStructureSignalDictionary",
        }
    }
    /// The prefix messages use.
    pub fn prefix(self) -> &'static str {
        match self {
            Ns::Ssd => "ssd",
            Ns::Ssc => "ssc",
            Ns::Ssv => "ssv",
            Ns::Ssm => "ssm",
            Ns::Ssb => "ssb",
        }
    }
    /// The SSP 1.0 URI (what mimic writes).
    pub fn uri(self) -> String {
        format!("http://ssp-standard.org/SSP1/{}", self.schema())
    }
    fn from_uri(uri: &str) -> Option<Ns> {
        let rest = uri.strip_prefix("http://ssp-standard.org/SSP1/").or_else(|| uri.strip_prefix("http://ssp-standard.org/SSP2/"))?;
        [Ns::Ssd, Ns::Ssc, Ns::Ssv, Ns::Ssm, Ns::Ssb].into_iter().find(|n| n.schema() == rest)
    }
}

/// The namespace of mimic's own annotations.
pub const MIMIC_NS: &str = "https://mimic.invalid/ssp/1";

/// The SSP namespace of an element, if it is in one.
pub(crate) fn ns_of(node: Node) -> Option<Ns> {
    node.tag_name().namespace().and_then(Ns::from_uri)
}

/// Whether `node` is the SSP element `local` (in any SSP namespace).
pub(crate) fn is(node: Node, local: &str) -> bool {
    node.is_element() && node.tag_name().name() == local && ns_of(node).is_some()
}

/// The SSP child elements called `local`.
pub(crate) fn children<'a, 'i>(node: Node<'a, 'i>, local: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    node.children().filter(move |c| is(*c, local))
}

/// The first SSP child element called `local`.
pub(crate) fn child<'a, 'i>(node: Node<'a, 'i>, local: &str) -> Option<Node<'a, 'i>> {
    node.children().find(|c| is(*c, local))
}

/// The start tag of `node` with the listed attributes that it has, for messages:
/// `<ssd:Connection startElement="osc" startConnector="y">`.
pub(crate) fn tag(node: Node, attrs: &[&str]) -> String {
    let prefix = ns_of(node).map(|n| format!("{}:", n.prefix())).unwrap_or_default();
    let mut s = format!("<{prefix}{}", node.tag_name().name());
    for a in attrs {
        if let Some(v) = node.attribute(*a) {
            s.push_str(&format!(" {a}=\"{v}\""));
        }
    }
    s.push('>');
    s
}

/// Reports every element outside annotations that has no namespace at all (a file that
/// forgot its `xmlns:ssd=...` declarations reads as nothing otherwise).
pub(crate) fn check_namespaces(root: Node, file: &str, rep: &mut Report) {
    let mut stack = vec![root];
    while let Some(n) = stack.pop() {
        if n.tag_name().namespace().is_none() {
            rep.err(
                file,
                &tag(n, &["name"]),
                format!("the element is in no namespace; SSP elements belong to {} and its sibling namespaces", Ns::Ssd.uri()),
            );
            continue;
        }
        if ns_of(n).is_none() || n.tag_name().name() == "Annotation" {
            continue; // vendor content or annotation payload: not ours to check
        }
        stack.extend(n.children().filter(|c| c.is_element()));
    }
}

/// Checks that the root element is `<prefix:local>` in namespace `ns`.
pub(crate) fn check_root(root: Node, ns: Ns, local: &str, file: &str, rep: &mut Report) -> bool {
    let found_ns = root.tag_name().namespace();
    if root.tag_name().name() != local || ns_of(root) != Some(ns) {
        rep.err(
            file,
            "",
            format!(
                "the root element is <{}> in namespace '{}', expected <{}:{local}> in namespace '{}'",
                root.tag_name().name(),
                found_ns.unwrap_or("(none)"),
                ns.prefix(),
                ns.uri()
            ),
        );
        return false;
    }
    true
}

/// An optional floating-point attribute; a malformed one is reported and read as `None`.
pub(crate) fn f64_attr(node: Node, name: &str, file: &str, element: &str, rep: &mut Report) -> Option<f64> {
    let text = node.attribute(name)?;
    match text.trim().parse::<f64>() {
        Ok(v) => Some(v),
        Err(_) => {
            rep.err(file, element, format!("{name}=\"{text}\" is not a number"));
            None
        }
    }
}

/// `true`/`1` or `false`/`0` (xs:boolean).
pub(crate) fn parse_bool(text: &str) -> Option<bool> {
    match text.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// A transformation (`ssc:GTransformationChoice`) on a connection or parameter mapping entry.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Transform {
    /// `target = factor * source + offset`.
    Linear { factor: f64, offset: f64 },
    /// A `BooleanMappingTransformation`, `IntegerMappingTransformation` or
    /// `EnumerationMappingTransformation`: `(source, target)` pairs as written.
    Map { element: String, entries: Vec<(String, String)> },
}

impl Transform {
    /// Whether every mapping entry maps a value onto itself (a mapping that changes nothing).
    pub fn is_identity(&self) -> bool {
        match self {
            Transform::Linear { factor, offset } => *factor == 1.0 && *offset == 0.0,
            Transform::Map { entries, .. } => entries.iter().all(|(s, t)| s.trim() == t.trim()),
        }
    }
}

/// Reads the transformation child of `node`, if any.
pub(crate) fn transform(node: Node, file: &str, element: &str, rep: &mut Report) -> Option<Transform> {
    for c in node.children().filter(|c| c.is_element() && ns_of(*c).is_some()) {
        let local = c.tag_name().name();
        match local {
            "LinearTransformation" => {
                let factor = f64_attr(c, "factor", file, element, rep).unwrap_or(1.0);
                let offset = f64_attr(c, "offset", file, element, rep).unwrap_or(0.0);
                return Some(Transform::Linear { factor, offset });
            }
            "BooleanMappingTransformation" | "IntegerMappingTransformation" | "EnumerationMappingTransformation" => {
                let entries = children(c, "MapEntry")
                    .map(|e| (e.attribute("source").unwrap_or("").to_string(), e.attribute("target").unwrap_or("").to_string()))
                    .collect();
                return Some(Transform::Map { element: format!("ssc:{local}"), entries });
            }
            _ => {}
        }
    }
    None
}

/// Decodes `%XX` escapes of a URI reference.
pub(crate) fn percent_decode(s: &str) -> String {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%'
            && i + 2 < bytes.len()
            && let Ok(b) = u8::from_str_radix(std::str::from_utf8(&bytes[i + 1..i + 3]).unwrap_or("zz"), 16)
        {
            out.push(b);
            i += 3;
            continue;
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Escapes text for an XML attribute value (in double quotes).
pub(crate) fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}
