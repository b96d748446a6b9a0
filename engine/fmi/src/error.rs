//! The one error type of this crate: why an FMU (or an SSP archive) could not be used.

use std::path::{Path, PathBuf};

/// Why an FMU or SSP archive could not be opened, read or loaded. Every variant names the
/// archive (and, where there is one, the element or file inside it).
#[derive(Debug, thiserror::Error)]
pub enum FmiError {
    /// The file could not be read or the cache could not be written.
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// Not a readable zip archive.
    #[error("{path}: not a valid FMU/SSP archive (zip): {source}")]
    Zip { path: PathBuf, source: zip::result::ZipError },
    /// A file every archive of its kind must contain is missing.
    #[error("{archive}: the archive has no '{file}'")]
    MissingFile { archive: PathBuf, file: String },
    /// `modelDescription.xml` (or an SSP file) is not well-formed XML.
    #[error("{archive}: {file} is not well-formed XML: {source}")]
    Xml { archive: PathBuf, file: String, source: roxmltree::Error },
    /// The XML is well-formed but says something mimic cannot use.
    #[error("{archive}: {file}: {message}")]
    Invalid { archive: PathBuf, file: String, message: String },
    /// The FMU has no Co-Simulation interface (only Model Exchange or Scheduled Execution).
    #[error("{archive}: the FMU has no Co-Simulation interface ({found}); mimic runs Co-Simulation FMUs only")]
    NotCoSimulation { archive: PathBuf, found: String },
    /// The FMU carries no binary for this platform.
    #[error("{archive}: no Linux x86_64 binary ('{expected}'); the archive has: {found}")]
    NoBinary { archive: PathBuf, expected: String, found: String },
    /// `dlopen` failed.
    #[error("{}{}: cannot load the FMU's shared library: {source}", archive_prefix(archive), library.display())]
    Load { archive: Option<PathBuf>, library: PathBuf, source: libloading::Error },
    /// The library expects a Python host (pythonfmu3) and none could be provided.
    #[error("{}{}: {reason}", archive_prefix(archive), library.display())]
    PythonHost { archive: Option<PathBuf>, library: PathBuf, reason: String },
    /// A function the FMI standard requires is not exported by the library.
    #[error("{}{}: the FMU's library does not export '{function}'", archive_prefix(archive), library.display())]
    MissingFunction { archive: Option<PathBuf>, library: PathBuf, function: String },
    /// An SSP archive that cannot be translated into a system: every problem found, one per
    /// line, each naming the archive, the file inside it and the element.
    #[error("{}", render_problems(.archive, .problems))]
    Ssp { archive: PathBuf, problems: Vec<Problem> },
    /// A system file that cannot be converted into an SSP archive.
    #[error("{path}: cannot convert to SSP: {message}")]
    SspConvert { path: PathBuf, message: String },
}

/// One problem of an SSP archive ([`FmiError::Ssp`], re-exported as `ssp::Problem`): the file
/// inside the archive, the element (its start tag) and what is wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    pub file: String,
    pub element: String,
    pub message: String,
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.file.is_empty(), self.element.is_empty()) {
            (false, false) => write!(f, "{}: {}: {}", self.file, self.element, self.message),
            (false, true) => write!(f, "{}: {}", self.file, self.message),
            (true, false) => write!(f, "{}: {}", self.element, self.message),
            (true, true) => f.write_str(&self.message),
        }
    }
}

/// The text of [`FmiError::Ssp`]: one line per problem, each starting with the archive.
pub fn render_problems(archive: &Path, problems: &[Problem]) -> String {
    problems.iter().map(|p| format!("{}: {p}", archive.display())).collect::<Vec<_>>().join("\n")
}

fn archive_prefix(archive: &Option<PathBuf>) -> String {
    archive.as_ref().map_or(String::new(), |a| format!("{}: ", a.display()))
}

impl FmiError {
    /// Names the archive in a library error and shows the library's path inside it:
    /// `archive` as the user named it, `dir` the folder it was extracted into.
    pub(crate) fn in_archive(self, archive: &Path, dir: &Path) -> Self {
        let rel = |p: PathBuf| p.strip_prefix(dir).map(|r| r.to_path_buf()).unwrap_or(p);
        let archive = Some(archive.to_path_buf());
        match self {
            FmiError::Load { library, source, .. } => FmiError::Load { archive, library: rel(library), source },
            FmiError::PythonHost { library, reason, .. } => FmiError::PythonHost { archive, library: rel(library), reason },
            FmiError::MissingFunction { library, function, .. } => FmiError::MissingFunction { archive, library: rel(library), function },
            other => other,
        }
    }

    pub(crate) fn invalid(archive: &Path, file: &str, message: impl Into<String>) -> Self {
        FmiError::Invalid { archive: archive.to_path_buf(), file: file.to_string(), message: message.into() }
    }
}
