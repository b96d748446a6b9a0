//! `[report]`: after a successful run, a Python script turns the recordings into
//! `report.md`, `metrics.json` and figures in the output directory.

use mimic_cosim::system::file;
use std::path::Path;
use std::process::{Command, Stdio};

/// Why the report could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("report script '{script}' could not start ({python}): {source}")]
    Spawn { script: String, python: String, source: std::io::Error },
    #[error("report script '{script}' failed with {status}")]
    Failed { script: String, status: std::process::ExitStatus },
}

/// The `[report]` section of a system file, if it has one.
pub fn section(system: &Path) -> Option<file::ReportSection> {
    let text = std::fs::read_to_string(system).ok()?;
    file::parse(&text).ok()?.report
}

/// Runs the report script of `system` (the original file, whose directory anchors the script
/// path) on the recordings in `out`; its output goes to the terminal (to stderr when stdout is
/// reserved for the JSON summary).
pub fn run(system: &Path, effective: &Path, section: &file::ReportSection, out: &Path, json: bool) -> Result<(), ReportError> {
    let base = system.parent().unwrap_or(Path::new("."));
    let script = base.join(section.script.get_ref());
    let python = mimic_transport::python_for(system);
    let status = Command::new(&python)
        .arg(&script)
        .arg("--out")
        .arg(out)
        .arg("--system")
        .arg(effective)
        .args(&section.args)
        .stdout(if json { Stdio::from(std::io::stderr()) } else { Stdio::inherit() })
        .status()
        .map_err(|source| ReportError::Spawn { script: script.display().to_string(), python: python.display().to_string(), source })?;
    if status.success() { Ok(()) } else { Err(ReportError::Failed { script: script.display().to_string(), status }) }
}
