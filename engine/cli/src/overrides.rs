//! `--set KEY=VALUE`: change a system file's settings from the command line.
//!
//! The keys are those of [`mimic_cosim::system::overrides`] (`system.KEY`, `UNIT.KEY`).
//! Values are TOML (`3`, `1.5`, `true`, `"text"`, `[1, 2]`);
//! anything that does not parse as TOML is taken as a string.
//!
//! The effective file is written next to the original (hidden, removed when the run ends) so
//! that relative paths and launched Python units see exactly what the master runs.

use std::path::{Path, PathBuf};

/// Why an override cannot be applied.
#[derive(Debug, thiserror::Error)]
pub enum OverrideError {
    #[error("--set '{0}': expected SECTION.KEY=VALUE (e.g. system.stop=2.0 or arm.substeps=5)")]
    Syntax(String),
    /// The key names no section (shown inline: it is the whole message, not a cause).
    #[error("--set {0}")]
    Key(mimic_cosim::system::overrides::OverrideError),
    #[error("{path}: cannot read or write the system file: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
}

/// A system file with overrides applied, deleted when dropped.
pub struct EffectiveFile {
    path: PathBuf,
    temporary: bool,
}

impl EffectiveFile {
    /// The file to load.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for EffectiveFile {
    fn drop(&mut self) {
        if self.temporary {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Applies `sets` to the file at `system`; without overrides the original is used as is.
pub fn apply(system: &Path, sets: &[String]) -> Result<EffectiveFile, OverrideError> {
    if sets.is_empty() {
        return Ok(EffectiveFile { path: system.to_path_buf(), temporary: false });
    }
    let io = |source| OverrideError::Io { path: system.to_path_buf(), source };
    let text = std::fs::read_to_string(system).map_err(io)?;
    let mut doc: toml::Table =
        toml::from_str(&text).map_err(|e| OverrideError::Parse { path: system.to_path_buf(), message: e.to_string() })?;
    for set in sets {
        apply_one(&mut doc, set)?;
    }
    let stem = system.file_stem().and_then(|s| s.to_str()).unwrap_or("system");
    let path = system.with_file_name(format!(".{stem}.set-{}.toml", std::process::id()));
    let out = toml::to_string(&doc).expect("a parsed TOML table serializes");
    std::fs::write(&path, out).map_err(|source| OverrideError::Io { path: path.clone(), source })?;
    Ok(EffectiveFile { path, temporary: true })
}

fn apply_one(doc: &mut toml::Table, set: &str) -> Result<(), OverrideError> {
    let (key, value) = set.split_once('=').ok_or_else(|| OverrideError::Syntax(set.into()))?;
    if !key.contains('.') {
        return Err(OverrideError::Syntax(set.into()));
    }
    mimic_cosim::system::overrides::apply(doc, key, parse_value(value.trim())).map_err(OverrideError::Key)
}

fn parse_value(text: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc() -> toml::Table {
        toml::from_str("[system]\nstop = 1.0\n[[units]]\nname = \"a\"\nkind = \"signal\"\n").unwrap()
    }

    /// Where the keys land is `mimic_cosim::system::overrides`' job (tested there); here,
    /// that the text after `=` becomes the TOML value a file would hold.
    #[test]
    fn values_are_toml_and_anything_else_is_a_string() {
        assert_eq!(parse_value("3"), toml::Value::Integer(3));
        assert_eq!(parse_value("2.5"), toml::Value::Float(2.5));
        assert_eq!(parse_value("true"), toml::Value::Boolean(true));
        assert_eq!(parse_value("[1, 2]"), toml::Value::Array(vec![toml::Value::Integer(1), toml::Value::Integer(2)]));
        assert_eq!(parse_value("step"), toml::Value::String("step".into()));
        let mut d = doc();
        apply_one(&mut d, "a.shape = step").unwrap();
        assert_eq!(d["units"].as_array().unwrap()[0]["parameters"]["shape"].as_str(), Some("step"));
    }

    #[test]
    fn names_the_culprit() {
        let mut d = doc();
        assert!(matches!(apply_one(&mut d, "nobody.x=1"), Err(OverrideError::Key(_))));
        assert!(matches!(apply_one(&mut d, "stop=1"), Err(OverrideError::Syntax(_))));
        assert!(matches!(apply_one(&mut d, "system.stop"), Err(OverrideError::Syntax(_))));
    }
}
