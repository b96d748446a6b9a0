//! `resources/mimic-unit.toml`: which unit kind an exported FMU instantiates, with which
//! parameters. Written by `mimic export`, read at `fmi3InstantiateCoSimulation`.

use mimic_cosim::ParamValue;
use std::collections::BTreeMap;
use std::path::Path;

/// The file name inside `resources/`.
pub const FILE: &str = "mimic-unit.toml";

/// One exported unit.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnitConfig {
    /// The registry kind (`mimic list`).
    pub kind: String,
    /// The parameters the factory gets (file parameters relative to `resources/`).
    #[serde(default)]
    pub parameters: BTreeMap<String, ParamValue>,
}

impl UnitConfig {
    /// Reads `dir/mimic-unit.toml`; the error names the file.
    pub fn read(dir: &Path) -> Result<UnitConfig, String> {
        let path = dir.join(FILE);
        let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }
    /// The file's text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a unit config serializes")
    }
}
