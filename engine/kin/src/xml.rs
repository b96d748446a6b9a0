//! An owned MJCF element tree with `<include>` resolved, each element keeping its location.
//!
//! roxmltree borrows the text it parses, so each file is parsed, copied into [`Element`]s and
//! dropped. `<include file="..."/>` is replaced by the children of the included file's
//! `<mujoco>` root, recursively. As in MuJoCo, the file name is taken relative to the directory
//! of the main model file, also inside included files (MuJoCo 4.0.1 does so; `tests/include.rs`).

use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::error::{KinError, Location, Result};

/// One XML element: its tag, attributes in document order, children and where it was written.
#[derive(Debug, Clone)]
pub(crate) struct Element {
    pub tag: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Element>,
    pub file: Rc<PathBuf>,
    pub line: u32,
    pub col: u32,
}

impl Element {
    /// The attribute's value, if the element itself sets it.
    pub fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_str())
    }

    /// The element's location for error messages.
    pub fn at(&self) -> Location {
        Location { file: (*self.file).clone(), line: self.line, col: self.col }
    }
}

/// Reads `path`, checks that the root is `<mujoco>` and resolves all `<include>`s.
pub(crate) fn load_mjcf(path: &Path) -> Result<Element> {
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut stack = Vec::new();
    load_file(path, &base_dir, &mut stack, None)
}

/// Parses `text` (as if read from `path`) and resolves includes relative to `path`'s folder.
pub(crate) fn parse_mjcf_str(text: &str, path: &Path) -> Result<Element> {
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut stack = vec![path.to_path_buf()];
    parse_text(text, path, &base_dir, &mut stack)
}

fn load_file(path: &Path, base_dir: &Path, stack: &mut Vec<PathBuf>, included_at: Option<Location>) -> Result<Element> {
    let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    if stack.contains(&canonical) {
        // `included_at` is always set here: the main file is never on the stack before itself.
        let at = included_at.unwrap_or(Location { file: path.to_path_buf(), line: 1, col: 1 });
        return Err(KinError::IncludeCycle { at, path: path.to_path_buf() });
    }
    let text = std::fs::read_to_string(path).map_err(|source| KinError::Io { path: path.to_path_buf(), source })?;
    stack.push(canonical);
    let root = parse_text(&text, path, base_dir, stack)?;
    stack.pop();
    Ok(root)
}

fn parse_text(text: &str, path: &Path, base_dir: &Path, stack: &mut Vec<PathBuf>) -> Result<Element> {
    let doc = roxmltree::Document::parse(text).map_err(|source| KinError::Xml { path: path.to_path_buf(), source })?;
    let file = Rc::new(path.to_path_buf());
    let root = doc.root_element();
    let mut out = convert(&doc, root, &file);
    if out.tag != "mujoco" {
        return Err(KinError::NotMjcf { at: out.at(), found: out.tag });
    }
    out.children = expand_includes(std::mem::take(&mut out.children), base_dir, stack)?;
    Ok(out)
}

fn convert(doc: &roxmltree::Document, node: roxmltree::Node, file: &Rc<PathBuf>) -> Element {
    let pos = doc.text_pos_at(node.range().start);
    Element {
        tag: node.tag_name().name().to_string(),
        attrs: node.attributes().map(|a| (a.name().to_string(), a.value().to_string())).collect(),
        children: node.children().filter(|c| c.is_element()).map(|c| convert(doc, c, file)).collect(),
        file: Rc::clone(file),
        line: pos.row,
        col: pos.col,
    }
}

fn expand_includes(children: Vec<Element>, base_dir: &Path, stack: &mut Vec<PathBuf>) -> Result<Vec<Element>> {
    let mut out = Vec::with_capacity(children.len());
    for mut child in children {
        if child.tag == "include" {
            let Some(file) = child.attr("file") else {
                return Err(KinError::MissingAttribute { at: child.at(), element: child.tag, attribute: "file" });
            };
            let included = load_file(&base_dir.join(file), base_dir, stack, Some(child.at()))?;
            out.extend(included.children);
        } else {
            child.children = expand_includes(std::mem::take(&mut child.children), base_dir, stack)?;
            out.push(child);
        }
    }
    Ok(out)
}
