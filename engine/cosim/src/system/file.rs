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
    /// Whole seconds (`stop = 10`).
    Int(i64),
    /// Seconds (`step = 0.001`).
    Secs(f64),
    /// A number with a unit (`"1ms"`, `"250us"`, `"2s"`, `"10ns"`) or a bare number as text.
    Text(String),
}

impl TimeSpec {
    /// The time in whole nanoseconds; negative, non-finite, unparsable or sub-nanosecond
    /// times are a [`crate::time::TimeParseError`].
    pub fn to_nanos(&self) -> Result<u64, crate::time::TimeParseError> {
        match self {
            TimeSpec::Int(i) => crate::time::nanos_from_secs(*i as f64),
            TimeSpec::Secs(s) => crate::time::nanos_from_secs(*s),
            TimeSpec::Text(t) => crate::time::nanos_from_text(t),
        }
    }
}

/// `[system] algorithm`: which [`crate::Algorithm`] runs the system.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlgorithmName {
    /// `"jacobi"` (the default).
    Jacobi,
    /// `"gauss-seidel"`.
    GaussSeidel,
    /// `"variable"`: variable step with rollback (`[system.variable]` settings).
    Variable,
}

/// A whole system file, as parsed (before validation; unknown keys are refused).
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemFile {
    /// `[system]`.
    pub system: SystemSection,
    /// `[[units]]`, in declaration order (the Jacobi order and the index of each unit).
    #[serde(default)]
    pub units: Vec<UnitSection>,
    /// `[[connections]]`.
    #[serde(default)]
    pub connections: Vec<ConnectionSection>,
    /// `[[recorders]]`.
    #[serde(default)]
    pub recorders: Vec<RecorderSection>,
    /// `[[events]]`.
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

/// `[system]`: the run's time frame and algorithm.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemSection {
    /// The system's name (default `"system"`).
    #[serde(default = "default_name")]
    pub name: String,
    /// Start time (default 0).
    #[serde(default)]
    pub start: Option<TimeSpec>,
    /// Stop time; for a fixed-step run, `stop - start` is a whole number of base steps.
    pub stop: TimeSpec,
    /// The base communication step (> 0).
    pub step: TimeSpec,
    /// The algorithm (default Jacobi).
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

/// `[system.variable]`: the tolerances and step bounds of the variable-step algorithm.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableSection {
    /// Relative tolerance on the coupling error estimate (default 1e-4).
    pub rtol: Option<f64>,
    /// Absolute tolerance (default 1e-8).
    pub atol: Option<f64>,
    /// The smallest step (default the base step / 100 000, at least 2 ns).
    pub min_step: Option<TimeSpec>,
    /// The largest step (default 100 base steps).
    pub max_step: Option<TimeSpec>,
}

/// `[[units]]`: one unit instance.
#[derive(Clone, Debug, serde::Deserialize)]
pub struct UnitSection {
    /// The instance name (non-empty, without `.`, `[`, `]`), with its place in the file.
    pub name: Spanned<String>,
    /// The registered kind, with its place in the file.
    pub kind: Spanned<String>,
    /// The unit's own communication step, a multiple of the base step (multi-rate).
    #[serde(default)]
    pub step: Option<TimeSpec>,
    /// The parameters its factory reads.
    #[serde(default)]
    pub parameters: BTreeMap<String, ParamValue>,
    /// Other keys (`module = "pkg.mod:Class"` for Python units, ...) are parameters too.
    #[serde(flatten)]
    pub extra: BTreeMap<String, ParamValue>,
}

/// `[[connections]]`: an output feeding an input, element-wise.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionSection {
    /// The output, `unit.var` or `unit.var[i]`.
    pub from: Spanned<String>,
    /// The input, of the same type and element count.
    pub to: Spanned<String>,
    /// `to = gain * from + offset` (f64 and i64 only; default 1).
    pub gain: Option<f64>,
    /// See `gain` (default 0).
    pub offset: Option<f64>,
}

/// `[[recorders]]`: a CSV file of chosen variables.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecorderSection {
    /// The file, relative to the output directory.
    pub file: Spanned<String>,
    /// `unit.var`, `unit.var[i]`, or `unit.*` (all outputs of the unit).
    pub variables: Vec<Spanned<String>>,
    /// Record every n-th communication point (default 1).
    pub every: Option<u64>,
}

/// `[[events]]`: at the first communication point at or after `time`, set an input or a
/// tunable parameter.
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EventSection {
    /// When.
    pub time: TimeSpec,
    /// The variable, `unit.var` or `unit.var[i]`, not connected.
    pub set: Spanned<String>,
    /// The value: of the variable's type, one element per element set.
    pub value: ParamValue,
}

/// Parses system-file text; the error carries TOML's own line/column message.
pub fn parse(text: &str) -> Result<SystemFile, toml::de::Error> {
    toml::from_str(text)
}

/// Where `[system] name` is written in `text` (`None` when it is not, or the text does not
/// parse): a second, lenient read of the file for messages about the name, which
/// [`SystemSection`] keeps as a plain string.
pub fn system_name_span(text: &str) -> Option<std::ops::Range<usize>> {
    #[derive(serde::Deserialize)]
    struct File {
        system: Section,
    }
    #[derive(serde::Deserialize)]
    struct Section {
        name: Option<Spanned<String>>,
    }
    toml::from_str::<File>(text).ok()?.system.name.map(|n| n.span())
}

/// 1-based line of a byte offset.
pub fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}
