//! The system hierarchy as a flat tree: every system and every component ("leaf") gets an
//! index; each component's source is found (in the archive, or beside the `.ssp`) and its
//! FMU's model description read, without loading code.

use super::Report;
use super::ssd::{Component, Element, SSD_FILE, Ssd, System};
use super::xml;
use crate::archive::Extracted;
use crate::fmu::Fmu;
use crate::model::FmuModel;
use std::collections::BTreeMap;
use std::path::{Component as PathPart, Path, PathBuf};

pub const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";
pub const MIMIC_TYPE: &str = "application/x-mimic-unit";

pub(crate) struct Tree<'a> {
    /// Index 0 is the root system.
    pub systems: Vec<SysNode<'a>>,
    pub leaves: Vec<Leaf<'a>>,
}

pub(crate) struct SysNode<'a> {
    pub sys: &'a System,
    /// Element names from the root (empty for the root), for messages and unit names.
    pub path: Vec<String>,
    /// Per element of `sys`, in order.
    pub children: Vec<Child>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Child {
    Leaf(usize),
    Sys(usize),
}

pub(crate) struct Leaf<'a> {
    pub comp: &'a Component,
    /// The mimic unit name (element path joined with `_`, characters mimic refuses replaced).
    pub name: String,
    pub imp: Impl,
}

pub(crate) enum Impl {
    Fmu {
        /// Where the FMU file is (inside the extracted archive, or outside it).
        path: PathBuf,
        /// The source as written.
        source: String,
        model: Box<FmuModel>,
    },
    Mimic {
        kind: String,
    },
    /// Could not be resolved (reported).
    Broken,
}

impl Leaf<'_> {
    pub fn model(&self) -> Option<&FmuModel> {
        match &self.imp {
            Impl::Fmu { model, .. } => Some(model),
            _ => None,
        }
    }
}

impl<'a> Tree<'a> {
    /// A system or component by its name inside system `sys`.
    pub fn element(&self, sys: usize, name: &str) -> Option<Child> {
        let node = &self.systems[sys];
        node.sys.elements.iter().position(|e| e.name() == name).map(|i| node.children[i])
    }
    /// The system's name (the root's own name, else its element path `sub.inner`).
    pub fn sys_name(&self, sys: usize) -> String {
        let n = &self.systems[sys];
        if n.path.is_empty() { n.sys.name.clone() } else { n.path.join(".") }
    }
    /// `system 'sub.inner'`, for messages.
    pub fn sys_label(&self, sys: usize) -> String {
        format!("system '{}'", self.sys_name(sys))
    }
}

/// Builds the tree and resolves every component.
pub(crate) fn tree<'a>(ssd: &'a Ssd, ssp: &Extracted, rep: &mut Report) -> Tree<'a> {
    let mut t = Tree { systems: Vec::new(), leaves: Vec::new() };
    let ssp_dir = ssp.archive.parent().map(Path::to_path_buf).unwrap_or_default();
    walk(&ssd.root, Vec::new(), &mut t, ssp, &ssp_dir, rep);
    let mut seen: BTreeMap<String, &str> = BTreeMap::new();
    for l in &t.leaves {
        if let Some(other) = seen.insert(l.name.clone(), &l.comp.name) {
            rep.err(
                SSD_FILE,
                &l.comp.tag,
                format!("its mimic unit name '{}' is also that of component '{other}'; rename one of them", l.name),
            );
        }
    }
    t
}

fn walk<'a>(sys: &'a System, path: Vec<String>, t: &mut Tree<'a>, ssp: &Extracted, ssp_dir: &Path, rep: &mut Report) -> usize {
    let me = t.systems.len();
    t.systems.push(SysNode { sys, path: path.clone(), children: Vec::new() });
    let mut children = Vec::new();
    for e in &sys.elements {
        let mut p = path.clone();
        p.push(e.name().to_string());
        match e {
            Element::Component(c) => {
                let imp = implementation(c, ssp, ssp_dir, rep);
                t.leaves.push(Leaf { comp: c, name: unit_name(&p), imp });
                children.push(Child::Leaf(t.leaves.len() - 1));
            }
            Element::System(s) => children.push(Child::Sys(walk(s, p, t, ssp, ssp_dir, rep))),
        }
    }
    t.systems[me].children = children;
    me
}

/// A name mimic accepts: the element path joined with `_`, and `.`, `[`, `]` replaced.
fn unit_name(path: &[String]) -> String {
    path.join("_").chars().map(|c| if matches!(c, '.' | '[' | ']') || c.is_whitespace() { '_' } else { c }).collect()
}

fn implementation(c: &Component, ssp: &Extracted, ssp_dir: &Path, rep: &mut Report) -> Impl {
    if c.name.is_empty() {
        rep.err(SSD_FILE, &c.tag, "the component has no name");
        return Impl::Broken;
    }
    let Some(source) = &c.source else {
        rep.err(SSD_FILE, &c.tag, "the component has no source: mimic cannot run a component without an implementation");
        return Impl::Broken;
    };
    match c.mime.as_str() {
        FMU_TYPE => {}
        MIMIC_TYPE => {
            return match source.strip_prefix("mimic:") {
                Some(kind) if !kind.is_empty() => Impl::Mimic { kind: kind.to_string() },
                _ => {
                    rep.err(SSD_FILE, &c.tag, format!("a component of type {MIMIC_TYPE} has source=\"mimic:<kind>\", not \"{source}\""));
                    Impl::Broken
                }
            };
        }
        other => {
            rep.err(
                SSD_FILE,
                &c.tag,
                format!("component type '{other}' is not supported: mimic runs FMUs ({FMU_TYPE}) and its own units ({MIMIC_TYPE})"),
            );
            return Impl::Broken;
        }
    }
    if let Some(i) = c.implementation.as_deref()
        && !matches!(i, "any" | "CoSimulation")
    {
        rep.err(SSD_FILE, &c.tag, format!("implementation=\"{i}\": mimic runs the Co-Simulation interface of FMUs only"));
        return Impl::Broken;
    }
    let Some(path) = locate(source, ssp, ssp_dir, &c.tag, rep) else { return Impl::Broken };
    match Fmu::inspect(&path) {
        Ok((model, _)) => Impl::Fmu { path, source: source.clone(), model: Box::new(model) },
        Err(e) => {
            rep.err(SSD_FILE, &c.tag, format!("the FMU cannot be read: {e}"));
            Impl::Broken
        }
    }
}

/// Finds the file a component's `source` names: a relative URI inside the archive, else
/// relative to the `.ssp`'s directory; `file:` URIs name absolute paths.
fn locate(source: &str, ssp: &Extracted, ssp_dir: &Path, tag: &str, rep: &mut Report) -> Option<PathBuf> {
    if source.contains('#') {
        rep.err(SSD_FILE, tag, "fragment identifiers ('#...') in a component source are not supported");
        return None;
    }
    if let Some(abs) = source.strip_prefix("file://").or_else(|| source.strip_prefix("file:")) {
        let p = PathBuf::from(xml::percent_decode(abs));
        if p.is_file() {
            return Some(p);
        }
        rep.err(SSD_FILE, tag, format!("the FMU '{}' does not exist", p.display()));
        return None;
    }
    if source
        .split_once(':')
        .is_some_and(|(scheme, _)| scheme.len() > 1 && scheme.chars().all(|c| c.is_ascii_alphanumeric() || "+-.".contains(c)))
    {
        rep.err(
            SSD_FILE,
            tag,
            format!("the source '{source}' is not a relative path or a file: URI (other URI schemes are not supported)"),
        );
        return None;
    }
    let rel = PathBuf::from(xml::percent_decode(source));
    let inside = rel.components().all(|c| matches!(c, PathPart::Normal(_) | PathPart::CurDir));
    if inside && ssp.file(&rel.to_string_lossy()).is_file() {
        return Some(ssp.file(&rel.to_string_lossy()));
    }
    let beside = ssp_dir.join(&rel);
    if beside.is_file() {
        return Some(beside);
    }
    let found: Vec<String> = ssp.list("").into_iter().filter(|f| f.ends_with(".fmu")).collect();
    rep.err(
        SSD_FILE,
        tag,
        format!(
            "the FMU '{source}' is not in the archive (it has: {}) nor beside it ({})",
            if found.is_empty() { "no .fmu files".to_string() } else { found.join(", ") },
            beside.display()
        ),
    );
    None
}
