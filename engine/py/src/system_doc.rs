//! A system as a TOML document that Python code builds or changes, loaded by the same
//! loader as a file (one validation, one set of messages).
//!
//! Each `[system]`, `[[units]]`, `[[connections]]`, `[[recorders]]` and `[[events]]` entry
//! remembers the Python call that made it. The document is written to a hidden file beside
//! the paths it refers to (so relative paths, child-process units and the `[zenoh]` section
//! see exactly what the master runs), loaded, and every problem the loader reports on a
//! line of that file is reported with the call instead.

use mimic_cosim::system::{LoadError, overrides};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static FILES: AtomicU64 = AtomicU64::new(0);

/// The Python call that made one entry of the document.
#[derive(Clone, Debug)]
pub struct Call {
    /// `system`, `units`, `connections`, `recorders` or `events`.
    pub section: &'static str,
    /// Index in the section's array (0 for `system`).
    pub index: usize,
    pub text: String,
}

/// A system document and where its entries come from.
#[derive(Clone, Debug)]
pub struct Doc {
    pub table: toml::Table,
    /// Relative paths in the document are relative to this directory.
    pub base_dir: PathBuf,
    pub calls: Vec<Call>,
    /// The file it was read from, if any (named in messages).
    pub origin: Option<PathBuf>,
}

/// A hidden file holding a document, removed when dropped.
#[derive(Debug)]
pub struct DocFile {
    pub path: PathBuf,
}

impl Drop for DocFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

impl Doc {
    pub fn new(base_dir: PathBuf) -> Self {
        Doc { table: toml::Table::new(), base_dir, calls: Vec::new(), origin: None }
    }

    /// The entries of one array section (created empty).
    pub fn array(&mut self, section: &str) -> &mut Vec<toml::Value> {
        let v = self.table.entry(section).or_insert_with(|| toml::Value::Array(Vec::new()));
        if !v.is_array() {
            *v = toml::Value::Array(Vec::new());
        }
        v.as_array_mut().expect("made an array")
    }

    /// Appends an entry to an array section, remembering the call.
    pub fn push(&mut self, section: &'static str, entry: toml::Table, call: String) {
        let arr = self.array(section);
        arr.push(toml::Value::Table(entry));
        let index = arr.len() - 1;
        self.calls.push(Call { section, index, text: call });
    }

    /// `[system]` (created empty).
    pub fn system(&mut self) -> &mut toml::Table {
        let v = self.table.entry("system").or_insert_with(|| toml::Value::Table(toml::Table::new()));
        v.as_table_mut().expect("[system] is a table")
    }

    /// Applies one `set` override (`system.KEY` or `UNIT.KEY`).
    pub fn set(&mut self, key: &str, value: toml::Value, call: String) -> Result<(), overrides::OverrideError> {
        overrides::apply(&mut self.table, key, value)?;
        let (section, index) = match key.split_once('.') {
            Some(("system", _)) => ("system", 0),
            Some((unit, _)) => ("units", self.unit_index(unit).unwrap_or(0)),
            None => ("system", 0),
        };
        self.calls.push(Call { section, index, text: call });
        Ok(())
    }

    pub fn unit_index(&self, name: &str) -> Option<usize> {
        let units = self.table.get("units").and_then(|u| u.as_array())?;
        units.iter().position(|u| u.get("name").and_then(|n| n.as_str()) == Some(name))
    }

    /// The system's name, for file names and messages.
    pub fn name(&self) -> String {
        self.table.get("system").and_then(|s| s.get("name")).and_then(|n| n.as_str()).unwrap_or("system").to_string()
    }

    /// The document as a system file, sections in the order a person writes them:
    /// `[system]`, units, connections, recorders, events, then the rest.
    pub fn to_toml(&self) -> String {
        const ORDER: [&str; 5] = ["system", "units", "connections", "recorders", "events"];
        let mut keys: Vec<&String> = self.table.keys().collect();
        keys.sort_by_key(|k| ORDER.iter().position(|o| o == k).unwrap_or(ORDER.len()));
        let mut out = String::new();
        for k in keys {
            let mut one = toml::Table::new();
            one.insert(k.clone(), self.table[k.as_str()].clone());
            if !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&toml::to_string(&one).expect("a TOML table serializes"));
        }
        out
    }

    /// Writes the document to a hidden file in `base_dir`, for the loader and child units.
    pub fn write(&self) -> std::io::Result<(DocFile, String)> {
        let text = self.to_toml();
        std::fs::create_dir_all(&self.base_dir)?;
        let n = FILES.fetch_add(1, Ordering::Relaxed);
        let path = self.base_dir.join(format!(".{}.mimic-{}-{n}.toml", self.name(), std::process::id()));
        std::fs::write(&path, &text)?;
        Ok((DocFile { path }, text))
    }

    /// How messages name this system: the file it came from, or the code that built it.
    pub fn label(&self) -> String {
        match &self.origin {
            Some(p) => format!("{} (with the changes made from Python)", p.display()),
            None => format!("system '{}' built in Python", self.name()),
        }
    }

    /// The call behind line `line` of `text` (the written document), if one made it.
    fn call_at(&self, text: &str, line: usize) -> Option<&str> {
        let (section, index) = entry_at(text, line)?;
        self.calls.iter().rev().find(|c| c.section == section && c.index == index).map(|c| c.text.as_str())
    }

    /// A loader error on the written file, retold with the calls and this system's label.
    pub fn explain(&self, err: &LoadError, file: &Path, text: &str) -> String {
        let label = self.label();
        match err {
            LoadError::Invalid { problems, .. } => {
                let lines: Vec<String> = problems
                    .iter()
                    .map(|p| match p.line.and_then(|l| self.call_at(text, l)) {
                        Some(call) => format!("{label}: {call}: {}", p.error),
                        None => format!("{label}: {}", p.error),
                    })
                    .collect();
                lines.join("\n")
            }
            other => other.to_string().replace(&file.display().to_string(), &label),
        }
    }
}

/// Which entry (`section`, index) line `line` (1-based) of a written document belongs to.
fn entry_at(text: &str, line: usize) -> Option<(&'static str, usize)> {
    const SECTIONS: [&str; 5] = ["system", "units", "connections", "recorders", "events"];
    let mut counts = [0usize; 5];
    let mut current: Option<(&'static str, usize)> = None;
    for (i, l) in text.lines().enumerate() {
        let t = l.trim();
        if let Some(name) = t.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            current = SECTIONS.iter().position(|s| *s == name.trim()).map(|k| {
                counts[k] += 1;
                (SECTIONS[k], counts[k] - 1)
            });
        } else if let Some(name) = t.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            let head = name.split('.').next().unwrap_or("").trim();
            if head == "system" {
                current = Some(("system", 0));
            } else if !SECTIONS.contains(&head) {
                current = None;
            }
            // `[units.parameters]` and the like stay with the entry above them.
        }
        if i + 1 == line {
            return current;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_map_to_entries() {
        let mut d = Doc::new(PathBuf::from("."));
        d.system().insert("stop".into(), toml::Value::Float(1.0));
        d.calls.push(Call { section: "system", index: 0, text: "System(stop=1.0)".into() });
        for n in ["a", "b"] {
            let mut t = toml::Table::new();
            t.insert("name".into(), toml::Value::String(n.into()));
            let mut p = toml::Table::new();
            p.insert("k".into(), toml::Value::Float(2.0));
            t.insert("parameters".into(), toml::Value::Table(p));
            d.push("units", t, format!("add_unit('{n}')"));
        }
        let text = d.to_toml();
        let line_of = |needle: &str, nth: usize| text.lines().enumerate().filter(|(_, l)| l.contains(needle)).nth(nth).unwrap().0 + 1;
        assert_eq!(d.call_at(&text, line_of("stop", 0)), Some("System(stop=1.0)"));
        assert_eq!(d.call_at(&text, line_of("name = \"b\"", 0)), Some("add_unit('b')"));
        assert_eq!(d.call_at(&text, line_of("k = 2.0", 1)), Some("add_unit('b')"));
        assert_eq!(d.call_at(&text, line_of("k = 2.0", 0)), Some("add_unit('a')"));
    }
}
