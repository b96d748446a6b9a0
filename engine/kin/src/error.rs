//! The one error type of `mimic-kin` and its `Result` alias.

use std::path::PathBuf;

/// Where in which MJCF file an element sits (1-based line and column, as roxmltree reports).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file the element was read from (an `<include>`d file names itself, not the includer).
    pub file: PathBuf,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub col: u32,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.col)
    }
}

/// Everything that can go wrong when loading a model or querying it.
#[derive(Debug, thiserror::Error)]
pub enum KinError {
    /// A model file (the main one or an `<include>`d one) could not be read.
    #[error("cannot read MJCF file {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The file is not well-formed XML.
    #[error("{path} is not well-formed XML: {source}")]
    Xml {
        path: PathBuf,
        #[source]
        source: roxmltree::Error,
    },
    /// The root element is not `<mujoco>`.
    #[error("{at}: root element is <{found}>, expected <mujoco>")]
    NotMjcf { at: Location, found: String },
    /// An MJCF element that mimic-kin does not implement.
    #[error("{at}: <{element}> is not supported by mimic-kin ({hint})")]
    UnsupportedElement { at: Location, element: String, hint: &'static str },
    /// An attribute value mimic-kin does not implement (for example `type="mesh"`).
    #[error("{at}: <{element} {attribute}=\"{value}\"> is not supported (supported: {supported})")]
    UnsupportedValue { at: Location, element: String, attribute: &'static str, value: String, supported: &'static str },
    /// An attribute that could not be parsed (wrong number of values, not a number, ...).
    #[error("{at}: <{element} {attribute}=\"{value}\">: {expected}")]
    BadAttribute { at: Location, element: String, attribute: &'static str, value: String, expected: &'static str },
    /// A required attribute is missing.
    #[error("{at}: <{element}> needs attribute `{attribute}`")]
    MissingAttribute { at: Location, element: String, attribute: &'static str },
    /// A `class="..."` that no `<default>` defines.
    #[error("{at}: <{element}> refers to default class `{class}`, which is not defined")]
    UnknownClass { at: Location, element: String, class: String },
    /// An `<include>` that includes itself, directly or through other files.
    #[error("{at}: include cycle through {path}")]
    IncludeCycle { at: Location, path: PathBuf },
    /// No body of that name.
    #[error("no body named `{name}` (bodies: {available})")]
    UnknownBody { name: String, available: String },
    /// No joint of that name.
    #[error("no joint named `{name}` (joints: {available})")]
    UnknownJoint { name: String, available: String },
    /// No site of that name.
    #[error("no site named `{name}` (sites: {available})")]
    UnknownSite { name: String, available: String },
    /// No geom of that name.
    #[error("no geom named `{name}` (geoms: {available})")]
    UnknownGeom { name: String, available: String },
    /// A configuration or output buffer of the wrong size.
    #[error("{what} has length {found}, expected {expected}")]
    WrongSize { what: &'static str, expected: usize, found: usize },
    /// A geom whose shape has no distance query here (planes).
    #[error("geom `{name}` is a {shape}; distance queries support sphere, capsule, cylinder, box")]
    NoDistanceShape { name: String, shape: &'static str },
}

/// `Result` with [`KinError`].
pub type Result<T> = std::result::Result<T, KinError>;
