//! The one error type of this crate: why an FMU (or an SSP archive) could not be used.

use std::path::PathBuf;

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
    #[error("{}", crate::ssp::render_problems(.archive, .problems))]
    Ssp { archive: PathBuf, problems: Vec<crate::ssp::Problem> },
    /// A system file that cannot be converted into an SSP archive.
    #[error("{path}: cannot convert to SSP: {message}")]
    SspConvert { path: PathBuf, message: String },
}

fn archive_prefix(archive: &Option<PathBuf>) -> String {
    archive.as_ref().map_or(String::new(), |a| format!("{}: ", a.display()))
}

impl FmiError {
    /// Names the archive in a library error and shows the library's path inside it.
    pub(crate) fn in_archive(self, fmu: &crate::archive::Extracted) -> Self {
        let rel = |p: PathBuf| p.strip_prefix(&fmu.dir).map(|r| r.to_path_buf()).unwrap_or(p);
        let archive = Some(fmu.archive.clone());
        match self {
            FmiError::Load { library, source, .. } => FmiError::Load { archive, library: rel(library), source },
            FmiError::PythonHost { library, reason, .. } => FmiError::PythonHost { archive, library: rel(library), reason },
            FmiError::MissingFunction { library, function, .. } => FmiError::MissingFunction { archive, library: rel(library), function },
            other => other,
        }
    }

    pub(crate) fn invalid(archive: &std::path::Path, file: &str, message: impl Into<String>) -> Self {
        FmiError::Invalid { archive: archive.to_path_buf(), file: file.to_string(), message: message.into() }
    }
}
