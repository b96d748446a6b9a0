//! Everything that can be wrong with a system before the first step.

use crate::params::ParamError;
use crate::time::TimeParseError;
use std::fmt;
use std::path::PathBuf;

/// One problem found while loading and validating a system file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValidationError {
    #[error("unit '{unit}': unknown kind '{kind}'; known kinds: {known}")]
    UnknownKind { unit: String, kind: String, known: String },
    #[error("unit name '{unit}' is used twice")]
    DuplicateUnit { unit: String },
    #[error("unit name '{unit}' must be non-empty and must not contain '.', '[' or ']'")]
    BadUnitName { unit: String },
    #[error("unit '{unit}': {error}")]
    Param { unit: String, error: ParamError },
    #[error("'{reference}': no unit named '{unit}'; units: {known}")]
    UnknownUnit { reference: String, unit: String, known: String },
    #[error("'{reference}': unit '{unit}' has no variable '{variable}'; its variables: {known}")]
    UnknownVariable { reference: String, unit: String, variable: String, known: String },
    #[error("'{reference}' is not a variable reference: {reason}")]
    BadReference { reference: String, reason: &'static str },
    #[error("'{reference}': index {index} is out of range for '{variable}' with {len} elements")]
    IndexOutOfRange { reference: String, variable: String, index: usize, len: usize },
    #[error("connection '{from}' -> '{to}': type mismatch, {from_ty} into {to_ty}")]
    TypeMismatch { from: String, to: String, from_ty: String, to_ty: String },
    #[error("connection '{from}' -> '{to}': dimension mismatch, {from_shape} into {to_shape}")]
    DimensionMismatch { from: String, to: String, from_shape: String, to_shape: String },
    #[error("connection '{from}' -> '{to}': the source '{from}' is {causality}; a connection must start at an output")]
    SourceNotOutput { from: String, to: String, causality: &'static str },
    #[error("connection '{from}' -> '{to}': the target '{to}' is {causality}; a connection must end at an input")]
    TargetNotInput { from: String, to: String, causality: &'static str },
    #[error("input '{to}' is connected twice: from '{first}' and from '{second}'")]
    ConnectedTwice { to: String, first: String, second: String },
    #[error("input '{input}' has no start value and is not connected (connect it, or give the unit a start value for it)")]
    Unconnected { input: String },
    #[error("connection '{from}' -> '{to}': gain and offset apply to f64 and i64 only, not {ty}")]
    GainOnNonNumeric { from: String, to: String, ty: String },
    #[error("connection '{from}' -> '{to}': gain and offset must be finite numbers")]
    NotFiniteGain { from: String, to: String },
    #[error("algebraic loop through direct feedthrough: {cycle}")]
    AlgebraicLoop { cycle: String },
    #[error("unit '{unit}': step {step} is not a whole multiple of the base step {base}")]
    StepNotMultiple { unit: String, step: String, base: String },
    #[error("[system] stop ({stop}) is before start ({start})")]
    StopBeforeStart { start: String, stop: String },
    #[error("[system] the run from {start} to {stop} is not a whole number of base steps of {step}")]
    StopNotOnGrid { start: String, stop: String, step: String },
    #[error("{field}: {error}")]
    BadTime { field: String, error: TimeParseError },
    #[error("{field} must be greater than zero")]
    ZeroTime { field: String },
    #[error("[system] real_time_factor must be a finite number >= 0, got {value}")]
    BadRealTimeFactor { value: f64 },
    #[error("[system] {field} must be a finite number > 0, got {value}")]
    BadTolerance { field: &'static str, value: f64 },
    #[error("unit '{unit}' cannot {needed}, which the {algorithm} algorithm needs")]
    MissingCapability { unit: String, needed: &'static str, algorithm: &'static str },
    #[error("unit '{unit}' can return early, which needs {reason}; set `early_return = false` in [system] or {fix}")]
    EarlyReturnUnsupported { unit: String, reason: String, fix: &'static str },
    #[error("unit '{unit}' sets its own step, which the {algorithm} algorithm does not support (remove `step` from the unit)")]
    MultiRateUnsupported { unit: String, algorithm: &'static str },
    #[error("[system] order: {reason}")]
    BadOrder { reason: String },
    #[error("event at {time} sets '{target}': {reason}")]
    BadEvent { time: String, target: String, reason: String },
    #[error("recorder '{file}': {reason}")]
    BadRecorder { file: String, reason: String },
    #[error("unit '{unit}' failed during setup: {message}")]
    Setup { unit: String, message: String },
    #[error("[report] script '{script}' does not exist (paths are relative to the system file)")]
    MissingReportScript { script: String },
}

/// A problem with the line of the system file it comes from, where known.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    pub line: Option<usize>,
    pub error: ValidationError,
}

/// Why a system could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("{path}: cannot read the system file: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {message}")]
    Parse { path: PathBuf, message: String },
    #[error("{}", render_problems(path, problems))]
    Invalid { path: PathBuf, problems: Vec<Problem> },
}

impl LoadError {
    /// The validation problems, if this is a validation failure.
    pub fn problems(&self) -> &[Problem] {
        match self {
            LoadError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}

fn render_problems(path: &std::path::Path, problems: &[Problem]) -> String {
    let mut out = String::new();
    for (i, p) in problems.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        match p.line {
            Some(l) => out.push_str(&format!("{}:{l}: {}", path.display(), p.error)),
            None => out.push_str(&format!("{}: {}", path.display(), p.error)),
        }
    }
    out
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "line {l}: {}", self.error),
            None => write!(f, "{}", self.error),
        }
    }
}
