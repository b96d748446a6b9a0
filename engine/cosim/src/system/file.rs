//! The TOML system file, as written by users. See `docs/system-files.md`.
//!
//! ```toml
//! [system]
//! name = "msd"
//! stop = 10.0            # seconds, or "10s"
//! step = "1ms"           # base communication step
//! algorithm = "jacobi"   # jacobi | gauss-seidel | variable
//!
//! [[units]]
//! name = "mass"
//! kind = "msd_mass"
//! step = "2ms"           # optional: a multiple of the base step (multi-rate)
//! parameters = { m = 1.0, k = 10.0 }
//!
//! [[connections]]
//! from = "spring.F"
//! to = "mass.F"
//! gain = 1.0             # optional: to = gain * from + offset, element-wise
//!
//! [[recorders]]
//! file = "msd.csv"
//! variables = ["mass.x", "spring.*"]
//!
//! [[events]]
//! time = 0.5
//! set = "mass.F"
//! value = 1.0
//! ```

use crate::params::ParamValue;
use std::collections::BTreeMap;
use toml::Spanned;

/// A time as written: seconds (`0.001`, `1`) or text with a unit (`"1ms"`).
#[derive(Clone, Debug, PartialEq, serde::Deserialize)]
#[serde(untagged)]
pub enum TimeSpec {
    Int(i64),
    Secs(f64),
    Text(String),
}

impl TimeSpec {
    pub fn to_nanos(&self) -> Result<u64, crate::time::TimeParseError> {
        match self {
            TimeSpec::Int(i) => crate::time::nanos_from_secs(*i as f64),
            TimeSpec::Secs(s) => crate::time::nanos_from_secs(*s),
            TimeSpec::Text(t) => crate::time::nanos_from_text(t),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlgorithmName {
    Jacobi,
    GaussSeidel,
    Variable,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    pub system: SystemSection,
    #[serde(default)]
    pub units: Vec<UnitSection>,
    #[serde(default)]
    pub connections: Vec<ConnectionSection>,
    #[serde(default)]
    pub recorders: Vec<RecorderSection>,
    #[serde(default)]
    pub events: Vec<EventSection>,
    /// Transport settings (`mode`, `listen`, `connect`, `config` file); read by the transport.
    #[serde(default)]
    pub zenoh: Option<toml::Table>,
    /// The report script run after a successful run (read by the command line).
    #[serde(default)]
    pub report: Option<ReportSection>,
}

/// `[report]`: a script that turns a run's recordings into `report.md` + `metrics.json`.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSection {
    /// Python script, relative to the system file.
    pub script: Spanned<String>,
    /// Extra arguments passed after `--out DIR --system FILE`.
    #[serde(default)]
    pub args: Vec<String>,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSection {
    #[serde(default = "default_name")]
    pub name: String,
    #[serde(default)]
    pub start: Option<TimeSpec>,
    pub stop: TimeSpec,
    pub step: TimeSpec,
    #[serde(default)]
    pub algorithm: Option<AlgorithmName>,
    /// 0 runs as fast as possible; 1 paces simulation time to wall-clock time.
    #[serde(default)]
    pub real_time_factor: Option<f64>,
    /// Whether units may return early (FMI `earlyReturnAllowed`); default true.
    #[serde(default)]
    pub early_return: Option<bool>,
    /// Relative tolerance passed to the units (`fmi3EnterInitializationMode`).
    #[serde(default)]
    pub tolerance: Option<f64>,
    /// Explicit Gauss-Seidel order (unit names); default: from the connection graph.
    #[serde(default)]
    pub order: Option<Vec<String>>,
    /// Settings of the variable-step algorithm.
    #[serde(default)]
    pub variable: Option<VariableSection>,
}

fn default_name() -> String {
    "system".to_string()
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableSection {
    /// Relative tolerance on the coupling error estimate (default 1e-4).
    pub rtol: Option<f64>,
    /// Absolute tolerance (default 1e-8).
    pub atol: Option<f64>,
    pub min_step: Option<TimeSpec>,
    pub max_step: Option<TimeSpec>,
}

#[derive(Clone, Debug, serde::Deserialize)]
pub struct UnitSection {
    pub name: Spanned<String>,
    pub kind: Spanned<String>,
    #[serde(default)]
    pub step: Option<TimeSpec>,
    #[serde(default)]
    pub parameters: BTreeMap<String, ParamValue>,
    /// Other keys (`module = "pkg.mod:Class"` for Python units, ...) are parameters too.
    #[serde(flatten)]
    pub extra: BTreeMap<String, ParamValue>,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSection {
    pub from: Spanned<String>,
    pub to: Spanned<String>,
    pub gain: Option<f64>,
    pub offset: Option<f64>,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecorderSection {
    pub file: Spanned<String>,
    /// `unit.var`, `unit.var[i]`, or `unit.*` (all outputs of the unit).
    pub variables: Vec<Spanned<String>>,
    /// Record every n-th communication point (default 1).
    pub every: Option<u64>,
}

#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSection {
    pub time: TimeSpec,
    pub set: Spanned<String>,
    pub value: ParamValue,
}

/// Parses system-file text; the error carries TOML's own line/column message.
pub fn parse(text: &str) -> Result<SystemFile, toml::de::Error> {
    toml::from_str(text)
}

/// 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}
