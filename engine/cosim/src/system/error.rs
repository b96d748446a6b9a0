//! Everything that can be wrong with a system before the first step.
//!
//! Loading fails with a [`LoadError`]: the file cannot be read, is not TOML of the right
//! shape, or describes an invalid system. In the last case every [`ValidationError`] found is
//! listed, each with the line of the file it comes from where known ([`Problem`]).

use crate::params::ParamError;
use crate::time::TimeParseError;
use std::fmt;
use std::path::PathBuf;

/// One problem found while loading and validating a system file. The loader collects every
/// problem it finds (one mistake gives one message) and reports them together in
/// [`LoadError::Invalid`]. Text fields hold references and times as the file writes them.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ValidationError {
    /// A unit's `kind` is not in the registry.
    #[error("unit '{unit}': unknown kind '{kind}'; known kinds: {known}")]
    UnknownKind {
        /// The unit's name.
        unit: String,
        /// The kind as written.
        kind: String,
        /// The registered kinds, comma-separated.
        known: String,
    },
    /// Two `[[units]]` share a name.
    #[error("unit name '{unit}' is used twice")]
    DuplicateUnit {
        /// The repeated name.
        unit: String,
    },
    /// A unit name is empty or contains a character that references use (`.`, `[`, `]`).
    #[error("unit name '{unit}' must be non-empty and must not contain '.', '[' or ']'")]
    BadUnitName {
        /// The name as written.
        unit: String,
    },
    /// `[system] name` is not a plain file name: it names the run's default output
    /// directory (`out/<name>`), so it must not be empty, `.` or `..`, nor contain a path
    /// separator or a NUL (which would also make it absolute).
    #[error(
        "[system] name '{name}': {reason}; the name is the default output directory out/<name>, so it must be a plain file name (give --out to write elsewhere)"
    )]
    BadSystemName {
        /// The name as written.
        name: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The unit's factory refused its parameters (missing, of the wrong type, out of range,
    /// or unknown to the kind).
    #[error("unit '{unit}': {error}")]
    Param {
        /// The unit's name.
        unit: String,
        /// The factory's reason.
        error: ParamError,
    },
    /// A reference names a unit that the system does not have.
    #[error("'{reference}': no unit named '{unit}'; units: {known}")]
    UnknownUnit {
        /// The reference as written.
        reference: String,
        /// The unit part of it.
        unit: String,
        /// The system's units, comma-separated.
        known: String,
    },
    /// A reference names a variable that its unit does not have.
    #[error("'{reference}': unit '{unit}' has no variable '{variable}'; its variables: {known}")]
    UnknownVariable {
        /// The reference as written.
        reference: String,
        /// The unit.
        unit: String,
        /// The variable part of the reference.
        variable: String,
        /// The unit's variables, comma-separated.
        known: String,
    },
    /// Text that is not of the form `unit.var`, `unit.var[i]` (or `unit.*` in a recorder).
    #[error("'{reference}' is not a variable reference: {reason}")]
    BadReference {
        /// The text as written.
        reference: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// `unit.var[i]` with `i` past the end of the array, or an index on a scalar.
    #[error("'{reference}': index {index} is out of range for '{variable}' with {len} elements")]
    IndexOutOfRange {
        /// The reference as written.
        reference: String,
        /// The variable's name.
        variable: String,
        /// The index given.
        index: usize,
        /// The variable's element count.
        len: usize,
    },
    /// A connection between variables of different types.
    #[error("connection '{from}' -> '{to}': type mismatch, {from_ty} into {to_ty}")]
    TypeMismatch {
        /// The source as written.
        from: String,
        /// The target as written.
        to: String,
        /// The source's type.
        from_ty: String,
        /// The target's type.
        to_ty: String,
    },
    /// A connection between references of different element counts.
    #[error("connection '{from}' -> '{to}': dimension mismatch, {from_shape} into {to_shape}")]
    DimensionMismatch {
        /// The source as written.
        from: String,
        /// The target as written.
        to: String,
        /// The source's shape (`f64[3]`, ...).
        from_shape: String,
        /// The target's shape.
        to_shape: String,
    },
    /// A connection that starts at something other than an output.
    #[error("connection '{from}' -> '{to}': the source '{from}' is {causality}; a connection must start at an output")]
    SourceNotOutput {
        /// The source as written.
        from: String,
        /// The target as written.
        to: String,
        /// The source's causality with its article (`"an input"`).
        causality: &'static str,
    },
    /// A connection that ends at something other than an input.
    #[error("connection '{from}' -> '{to}': the target '{to}' is {causality}; a connection must end at an input")]
    TargetNotInput {
        /// The source as written.
        from: String,
        /// The target as written.
        to: String,
        /// The target's causality with its article (`"an output"`).
        causality: &'static str,
    },
    /// Two connections feed the same input (or overlapping elements of it).
    #[error("input '{to}' is connected twice: from '{first}' and from '{second}'")]
    ConnectedTwice {
        /// The input as written in the second connection.
        to: String,
        /// The source of the first connection.
        first: String,
        /// The source of the second.
        second: String,
    },
    /// An input without a start value that no connection or event feeds.
    #[error("input '{input}' has no start value and is not connected (connect it, or give the unit a start value for it)")]
    Unconnected {
        /// The input, `unit.var`.
        input: String,
    },
    /// A connection with `gain` or `offset` between variables that are not f64 or i64.
    #[error("connection '{from}' -> '{to}': gain and offset apply to f64 and i64 only, not {ty}")]
    GainOnNonNumeric {
        /// The source as written.
        from: String,
        /// The target as written.
        to: String,
        /// Their type.
        ty: String,
    },
    /// A connection whose `gain` or `offset` is NaN or infinite.
    #[error("connection '{from}' -> '{to}': gain and offset must be finite numbers")]
    NotFiniteGain {
        /// The source as written.
        from: String,
        /// The target as written.
        to: String,
    },
    /// Connections and direct feedthrough (`depends_on`) form a cycle, which no sweep order
    /// can resolve within one step.
    #[error("algebraic loop through direct feedthrough: {cycle}")]
    AlgebraicLoop {
        /// The variables of the cycle, `a.y -> b.u -> b.y -> a.u`.
        cycle: String,
    },
    /// A unit's own `step` is not a positive whole multiple of the base step.
    #[error("unit '{unit}': step {step} is not a whole multiple of the base step {base}")]
    StepNotMultiple {
        /// The unit's name.
        unit: String,
        /// Its step, seconds.
        step: String,
        /// The base step, seconds.
        base: String,
    },
    /// `[system] stop` lies before `start`.
    #[error("[system] stop ({stop}) is before start ({start})")]
    StopBeforeStart {
        /// The start, seconds.
        start: String,
        /// The stop, seconds.
        stop: String,
    },
    /// A fixed-step run whose length is not a whole number of base steps.
    #[error("[system] the run from {start} to {stop} is not a whole number of base steps of {step}")]
    StopNotOnGrid {
        /// The start, seconds.
        start: String,
        /// The stop, seconds.
        stop: String,
        /// The base step, seconds.
        step: String,
    },
    /// A time that is not a valid number of seconds or time text.
    #[error("{field}: {error}")]
    BadTime {
        /// Where the time is (`"[system] stop"`, `"unit 'a': step"`, ...).
        field: String,
        /// Why it is not a time.
        error: TimeParseError,
    },
    /// A time that must be positive is zero (the base step).
    #[error("{field} must be greater than zero")]
    ZeroTime {
        /// Where the time is.
        field: String,
    },
    /// `[system] real_time_factor` is negative, NaN or infinite.
    #[error("[system] real_time_factor must be a finite number >= 0, got {value}")]
    BadRealTimeFactor {
        /// The value given.
        value: f64,
    },
    /// A tolerance (`tolerance`, `variable.rtol`, `variable.atol`) that is not a finite
    /// positive number.
    #[error("[system] {field} must be a finite number > 0, got {value}")]
    BadTolerance {
        /// The key.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A unit lacks a capability the algorithm needs (the variable-step algorithm needs
    /// get/set state and variable step sizes on every unit).
    #[error("unit '{unit}' cannot {needed}, which the {algorithm} algorithm needs")]
    MissingCapability {
        /// The unit's name.
        unit: String,
        /// What it cannot do, as a verb phrase.
        needed: &'static str,
        /// The algorithm's name.
        algorithm: &'static str,
    },
    /// A unit can return early, but the rest of the system cannot follow a shortened step
    /// (multi-rate units, a unit with fixed step sizes, or a unit that cannot roll back).
    #[error("unit '{unit}' can return early, which needs {reason}; set `early_return = false` in [system] or {fix}")]
    EarlyReturnUnsupported {
        /// The first unit that can return early.
        unit: String,
        /// What early return needs and which unit lacks it.
        reason: String,
        /// The other way out.
        fix: &'static str,
    },
    /// A unit sets its own `step` under an algorithm without multi-rate (variable step).
    #[error("unit '{unit}' sets its own step, which the {algorithm} algorithm does not support (remove `step` from the unit)")]
    MultiRateUnsupported {
        /// The unit's name.
        unit: String,
        /// The algorithm's name.
        algorithm: &'static str,
    },
    /// `[system] order` names a unit twice, an unknown unit, or misses one.
    #[error("[system] order: {reason}")]
    BadOrder {
        /// What is wrong.
        reason: String,
    },
    /// An event that cannot apply: its target is not an input or tunable parameter, is
    /// connected, or its value has the wrong type or length.
    #[error("event at {time} sets '{target}': {reason}")]
    BadEvent {
        /// The event's time, `"0.5 s"`.
        time: String,
        /// The target as written.
        target: String,
        /// What is wrong.
        reason: String,
    },
    /// A recorder with an empty file name, no variables, or `every = 0`.
    #[error("recorder '{file}': {reason}")]
    BadRecorder {
        /// The file as written.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// The parameters are fine but the unit could not be set up (a process that did not
    /// start, a remote unit that did not answer, no transport in this build).
    #[error("unit '{unit}' failed during setup: {message}")]
    Setup {
        /// The unit's name.
        unit: String,
        /// The cause, with its chain.
        message: String,
    },
    /// `[report] script` names a file that does not exist.
    #[error("[report] script '{script}' does not exist (paths are relative to the system file)")]
    MissingReportScript {
        /// The script as written.
        script: String,
    },
}

/// A problem with the line of the system file it comes from, where known.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// The 1-based line, when the problem can be placed.
    pub line: Option<usize>,
    /// The problem.
    pub error: ValidationError,
}

/// Why a system could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{path}: cannot read the system file: {source}")]
    Io {
        /// The system file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not valid TOML or does not have the shape of a system file.
    #[error("{path}: {message}")]
    Parse {
        /// The system file.
        path: PathBuf,
        /// TOML's message, with line and column.
        message: String,
    },
    /// The file parses, but the system is not valid: every problem found, one per line.
    #[error("{}", render_problems(path, problems))]
    Invalid {
        /// The system file.
        path: PathBuf,
        /// Every problem, in the order found.
        problems: Vec<Problem>,
    },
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
