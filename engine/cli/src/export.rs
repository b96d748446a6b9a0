//! `mimic export KIND [--param k=v ...] [--set-file params.toml] -o NAME.fmu`.

use crate::describe::parse_params;
use anyhow::{Context, Result, anyhow};
use mimic_cosim::ParamValue;
use std::collections::BTreeMap;
use std::path::Path;

/// Writes the FMU and says what it holds.
pub fn export(kind: &str, pairs: &[String], set_file: Option<&Path>, out: &Path) -> Result<String> {
    let mut parameters: BTreeMap<String, ParamValue> = BTreeMap::new();
    let mut base_dir = std::env::current_dir().unwrap_or_default();
    if let Some(file) = set_file {
        let text = std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
        parameters = toml::from_str(&text).map_err(|e| anyhow!("{}: {e}", file.display()))?;
        if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
            base_dir = dir.to_path_buf();
        }
    }
    parameters.extend(parse_params(pairs)?);
    let done = mimic_fmu::export(&mimic_fmu::Export {
        kind: kind.to_string(),
        parameters,
        base_dir,
        library: mimic_fmu::default_library(),
        out: out.to_path_buf(),
    })
    .map_err(|e| anyhow!(e))?;
    let data = if done.data_files.is_empty() { String::new() } else { format!(", resources: {}", done.data_files.join(", ")) };
    Ok(format!("{}: FMI 3.0 Co-Simulation FMU, modelIdentifier {}{data}", out.display(), done.model_identifier))
}
