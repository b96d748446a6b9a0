//! SSP archives on the command line: `mimic run x.ssp` / `mimic validate x.ssp` translate
//! the archive into a temporary system file (outside the source tree) and go on as for any
//! system file; `mimic convert` turns `.ssp` into `.toml` and back.

use mimic_fmi::ssp::{self, SspOptions};
use std::path::{Path, PathBuf};

/// Whether `path` names an SSP archive.
pub fn is_ssp(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("ssp"))
}

/// The options of `--step`, `--algorithm`, `--stop` (every component recorded, as a run of
/// a system file records what its recorders say).
pub fn options(step: Option<String>, algorithm: Option<String>, stop: Option<String>) -> SspOptions {
    SspOptions { step, algorithm, stop, name: None, record_all: true }
}

/// For a system file, `--step` and friends are overrides of `[system]`.
pub fn as_overrides(opts: &SspOptions) -> Vec<String> {
    let mut out = Vec::new();
    for (key, v) in [("step", &opts.step), ("algorithm", &opts.algorithm), ("stop", &opts.stop)] {
        if let Some(v) = v {
            out.push(format!("system.{key}={v}"));
        }
    }
    out
}

/// A system file generated from an SSP archive, removed when dropped unless kept.
pub struct Generated {
    path: PathBuf,
    keep: bool,
}

impl Generated {
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// Keeps the file (so that a message naming its lines stays useful) and says where.
    pub fn keep(&mut self, archive: &Path) -> String {
        self.keep = true;
        format!("(the system file generated from {} is kept at {})", archive.display(), self.path.display())
    }
}

impl Drop for Generated {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Translates the archive into a system file in the temporary directory; warnings go to
/// stderr.
pub fn generate(archive: &Path, opts: &SspOptions) -> Result<Generated, String> {
    let t = ssp::translate(archive, opts).map_err(|e| e.to_string())?;
    for w in &t.warnings {
        eprintln!("warning: {w}");
    }
    let stem = archive.file_stem().and_then(|s| s.to_str()).unwrap_or("system");
    let path = std::env::temp_dir().join(format!("mimic-ssp-{stem}-{}.toml", std::process::id()));
    std::fs::write(&path, t.toml).map_err(|e| format!("{}: cannot write the generated system file: {e}", path.display()))?;
    Ok(Generated { path, keep: false })
}

/// `mimic convert IN -o OUT`: `.ssp` -> `.toml` or `.toml` -> `.ssp`, by extension.
pub fn convert(input: &Path, output: &Path, opts: &SspOptions) -> Result<(), String> {
    let ext = |p: &Path| p.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match (ext(input).as_deref(), ext(output).as_deref()) {
        (Some("ssp"), Some("toml")) => ssp::convert_to_toml(input, output, opts).map_err(|e| e.to_string()),
        (Some("toml"), Some("ssp")) => ssp::convert_to_ssp(input, output).map_err(|e| e.to_string()),
        _ => Err(format!("cannot convert {} to {}: convert .ssp to .toml or .toml to .ssp", input.display(), output.display())),
    }
}
