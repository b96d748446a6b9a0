//! Connections, flattened: every connection of every (sub)system becomes a directed edge
//! between connectors; chains through the connectors of nested systems are followed
//! (composing their linear transformations) until they reach a component output, which
//! gives one mimic connection, or a system connector that only a parameter drives, which
//! gives the component a start value.

use super::Report;
use super::params::{self, Bound};
use super::resolve::{Child, Tree};
use super::ssd::{Connection, SSD_FILE};
use super::ssv::Param;
use super::validate::{self, End, Role};
use super::xml::Transform;
use mimic_cosim::VarType;
use std::collections::BTreeMap;

/// One mimic connection: `to = gain * from + offset`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Conn {
    pub from: (usize, String),
    pub to: (usize, String),
    pub gain: f64,
    pub offset: f64,
}

#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Ep {
    Leaf(usize, String),
    Sys(usize, String),
}

struct Edge<'a> {
    src: Ep,
    factor: f64,
    offset: f64,
    conn: &'a Connection,
}

/// Builds the mimic connections, and passes values bound to system connectors on to the
/// component variables they are connected to (into `bound`).
pub(crate) fn connect(tree: &Tree, bound: &mut Bound, rep: &mut Report) -> Vec<Conn> {
    let mut incoming: BTreeMap<Ep, Edge> = BTreeMap::new();
    let mut info: BTreeMap<Ep, End> = BTreeMap::new();
    for (s, node) in tree.systems.iter().enumerate() {
        for c in &node.sys.connections {
            let a = end(tree, s, &c.start_element, &c.start_connector, &c.start_tag, rep);
            let b = end(tree, s, &c.end_element, &c.end_connector, &c.end_tag, rep);
            let (Some((ea, ia)), Some((eb, ib))) = (a, b) else { continue };
            let forward = match (ia.role, ib.role) {
                (Role::Source, Role::Source) | (Role::Dest, Role::Dest) => {
                    rep.err(
                        SSD_FILE,
                        &c.tag,
                        format!(
                            "'{}' ({}) and '{}' ({}) cannot be connected: one end must feed the other (an output to an input)",
                            ia.label,
                            ia.kind.as_deref().unwrap_or("?"),
                            ib.label,
                            ib.kind.as_deref().unwrap_or("?")
                        ),
                    );
                    continue;
                }
                (Role::Dest, _) | (Role::Unknown, Role::Source) => false,
                _ => true,
            };
            let ((src, si), (dst, di)) = if forward { ((ea, ia), (eb, ib)) } else { ((eb, ib), (ea, ia)) };
            if !check(c, &si, &di, rep) {
                continue;
            }
            let (factor, offset) = match &c.transform {
                Some(Transform::Linear { factor, offset }) => (*factor, *offset),
                _ => (1.0, 0.0),
            };
            if let Some(prev) = incoming.get(&dst) {
                rep.err(SSD_FILE, &c.tag, format!("'{}' is connected twice: also by {}", di.label, prev.conn.tag));
                continue;
            }
            info.insert(src.clone(), si);
            info.insert(dst.clone(), di);
            incoming.insert(dst, Edge { src, factor, offset, conn: c });
        }
    }
    let mut out = Vec::new();
    for (dst, first) in &incoming {
        let Ep::Leaf(l, var) = dst else { continue };
        let (mut f, mut o) = (1.0, 0.0);
        let mut cur = dst.clone();
        let mut value: Option<(Param, f64, f64)> = None;
        let mut hops = 0;
        while let Some(e) = incoming.get(&cur) {
            o += f * e.offset;
            f *= e.factor;
            cur = e.src.clone();
            if let Ep::Sys(s, c) = &cur
                && let Some(p) = bound.sys.get(&(*s, c.clone()))
            {
                value = Some((p.clone(), f, o));
            }
            hops += 1;
            if matches!(cur, Ep::Leaf(..)) || hops > incoming.len() {
                break;
            }
        }
        let dlabel = &info[dst].label;
        match &cur {
            Ep::Leaf(sl, svar) if hops <= incoming.len() => {
                let (si, di) = (&info[&cur], &info[dst]);
                if let Some(k) = si.kind.as_deref().filter(|k| *k != "output") {
                    rep.err(SSD_FILE, &first.conn.tag, format!("'{}' is {}; mimic connections start at outputs", si.label, article(k)));
                } else if let Some(k) = di.kind.as_deref().filter(|k| *k != "input") {
                    rep.err(
                        SSD_FILE,
                        &first.conn.tag,
                        format!(
                            "'{}' is {}; mimic connections end at inputs (parameters take values from parameter bindings)",
                            di.label,
                            article(k)
                        ),
                    );
                } else {
                    out.push(Conn { from: (*sl, svar.clone()), to: (*l, var.clone()), gain: f, offset: o });
                }
            }
            Ep::Leaf(..) => rep.err(SSD_FILE, &first.conn.tag, format!("'{dlabel}' is fed by a cycle of system connectors")),
            Ep::Sys(..) => match value {
                Some((p, f, o)) => {
                    let p = if f == 1.0 && o == 0.0 { Ok(p) } else { params::transform(&p, &Transform::Linear { factor: f, offset: o }) };
                    match p.and_then(|p| params::leaf_value(tree, *l, var, &p)) {
                        Ok(Some(v)) => {
                            bound.leaf[*l].insert(var.clone(), v);
                        }
                        Ok(None) => {}
                        Err(msg) => rep.err(SSD_FILE, &first.conn.tag, format!("the value bound to the system connector: {msg}")),
                    }
                }
                None => rep.warn(
                    SSD_FILE,
                    &first.conn.tag,
                    format!("'{dlabel}' is connected only to system connectors that nothing drives; it keeps its start value"),
                ),
            },
        }
    }
    out
}

fn article(kind: &str) -> String {
    let vowel = kind.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {kind}", if vowel { "an" } else { "a" })
}

/// Resolves one end of a connection in system `s`.
fn end(tree: &Tree, s: usize, element: &Option<String>, connector: &str, tag: &str, rep: &mut Report) -> Option<(Ep, End)> {
    let node = &tree.systems[s];
    let Some(name) = element else {
        let Some(c) = node.sys.connectors.iter().find(|c| c.name == connector) else {
            rep.err(
                SSD_FILE,
                tag,
                format!(
                    "{} has no connector '{connector}' (without startElement/endElement the connector is the system's own)",
                    tree.sys_label(s)
                ),
            );
            return None;
        };
        return Some((Ep::Sys(s, connector.to_string()), validate::system_end(format!("{}.{connector}", tree.sys_name(s)), c, true)));
    };
    match tree.element(s, name) {
        None => {
            let names: Vec<&str> = node.sys.elements.iter().map(|e| e.name()).collect();
            rep.err(
                SSD_FILE,
                tag,
                format!("there is no component or system '{name}' in {} (it has: {})", tree.sys_label(s), names.join(", ")),
            );
            None
        }
        Some(Child::Leaf(l)) => match validate::leaf_end(&tree.leaves[l], connector) {
            Ok(e) => Some((Ep::Leaf(l, connector.to_string()), e)),
            Err(Some(msg)) => {
                rep.err(SSD_FILE, tag, msg);
                None
            }
            Err(None) => None,
        },
        Some(Child::Sys(j)) => {
            let Some(c) = tree.systems[j].sys.connectors.iter().find(|c| c.name == connector) else {
                rep.err(SSD_FILE, tag, format!("{} has no connector '{connector}'", tree.sys_label(j)));
                return None;
            };
            Some((Ep::Sys(j, connector.to_string()), validate::system_end(format!("{}.{connector}", tree.sys_name(j)), c, false)))
        }
    }
}

/// Types, transformation and units of one directed connection; `false` when it is refused.
fn check(c: &Connection, src: &End, dst: &End, rep: &mut Report) -> bool {
    let mut ok = true;
    if let (Some(a), Some(b)) = (src.lane, dst.lane)
        && a != b
    {
        rep.err(
            SSD_FILE,
            &c.tag,
            format!(
                "type mismatch: '{}' is {} but '{}' is {}",
                src.label,
                src.ty.as_deref().unwrap_or("?"),
                dst.label,
                dst.ty.as_deref().unwrap_or("?")
            ),
        );
        ok = false;
    }
    match &c.transform {
        Some(t @ Transform::Linear { .. }) if !t.is_identity() => {
            let lanes = [src.lane, dst.lane];
            if lanes.iter().any(|l| l.is_some_and(|l| l != VarType::F64)) {
                rep.err(SSD_FILE, &c.tag, "a LinearTransformation is valid only between Real (Float32/Float64) connectors");
                ok = false;
            }
        }
        Some(t @ Transform::Map { element, .. }) if !t.is_identity() => {
            rep.err(
                SSD_FILE,
                &c.tag,
                format!("<{element}> on a connection is not supported: mimic connections carry only a linear factor and offset (mapping tables apply to parameter mappings only)"),
            );
            ok = false;
        }
        _ => {}
    }
    if let (Some(a), Some(b)) = (&src.unit, &dst.unit)
        && a != b
        && !c.suppress_unit_conversion
    {
        rep.warn(
            SSD_FILE,
            &c.tag,
            format!("units differ: '{}' is [{a}] and '{}' is [{b}]; mimic converts no units (give a LinearTransformation, or suppressUnitConversion=\"true\" to silence this)", src.label, dst.label),
        );
    }
    ok
}
