//! SSP (System Structure and Parameterization 1.0, and the SSP 2.0 content that is the
//! same): an `.ssp` archive translated into the text of an equivalent mimic system file,
//! and the conversions `.ssp` -> `.toml` and `.toml` -> `.ssp`. See `docs/ssp.md`.
//!
//! ```no_run
//! use mimic_fmi::ssp::{self, SspOptions};
//! let opts = SspOptions { step: Some("1ms".into()), record_all: true, ..Default::default() };
//! let toml = ssp::load("plant.ssp".as_ref(), &opts)?;
//! # Ok::<(), mimic_fmi::FmiError>(())
//! ```
//!
//! Layout: [`xml`] (namespaces, lookup, tags), `ssd` (the SSD parsed), `ssv` (parameter
//! sets and mappings), `annotation` (mimic's annotations), `settings` (the `[system]` settings),
//! `resolve` (the hierarchy and each component's FMU), `validate` (connectors against the
//! FMUs), `params` (parameter bindings), `flatten` (connections), `emit` (the TOML),
//! `pack` (reading a system file for `.ssp` output), `write` (the SSD and SSV texts).

mod annotation;
mod emit;
mod flatten;
mod pack;
mod params;
mod resolve;
mod settings;
mod ssd;
mod ssv;
mod validate;
mod write;
pub mod xml;

pub use crate::error::{Problem, render_problems};
pub use pack::convert_to_ssp;

use crate::archive;
use crate::error::FmiError;
use resolve::Impl;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What the caller adds to an SSP: the command line's `--step`, `--algorithm`, `--stop`
/// (they take precedence over the SSD's annotation and default experiment), another system
/// name, and whether to record every output.
#[derive(Clone, Debug, Default)]
pub struct SspOptions {
    pub step: Option<String>,
    pub algorithm: Option<String>,
    pub stop: Option<String>,
    /// The system's name (default: the SSD's `name`).
    pub name: Option<String>,
    /// Adds `[[recorders]] file = "<name>.csv"` with `unit.*` for every component (unless
    /// the `org.mimic.system` annotation lists recorders: then those are the recorders).
    pub record_all: bool,
}

/// Problems and warnings, collected so that all of them are reported at once.
pub(crate) struct Report {
    archive: PathBuf,
    problems: Vec<Problem>,
    warnings: Vec<String>,
}

impl Report {
    fn new(archive: &Path) -> Self {
        Report { archive: archive.to_path_buf(), problems: Vec::new(), warnings: Vec::new() }
    }
    pub fn err(&mut self, file: &str, element: &str, message: impl Into<String>) {
        let p = Problem { file: file.to_string(), element: element.to_string(), message: message.into() };
        if !self.problems.contains(&p) {
            self.problems.push(p);
        }
    }
    pub fn warn(&mut self, file: &str, element: &str, message: impl Into<String>) {
        let p = Problem { file: file.to_string(), element: element.to_string(), message: message.into() };
        self.warnings.push(format!("{}: {p}", self.archive.display()));
    }
    fn into_error(self) -> FmiError {
        FmiError::Ssp { archive: self.archive, problems: self.problems }
    }
}

/// A translated SSP.
#[derive(Clone, Debug)]
pub struct Translation {
    /// The system file.
    pub toml: String,
    /// What is suspicious but not wrong (differing units, ...), one line each; also written
    /// as comments at the top of `toml`.
    pub warnings: Vec<String>,
    /// The system's name.
    pub name: String,
}

/// The mimic system file equivalent to the SSP at `ssp_path`, with absolute `fmu` paths
/// (into the extraction cache, or to FMUs beside the archive). Warnings go to the log; see
/// [`translate`] to get them.
pub fn load(ssp_path: &Path, opts: &SspOptions) -> Result<String, FmiError> {
    let t = translate(ssp_path, opts)?;
    for w in &t.warnings {
        tracing::warn!("{w}");
    }
    Ok(t.toml)
}

/// As [`load`], with the warnings.
pub fn translate(ssp_path: &Path, opts: &SspOptions) -> Result<Translation, FmiError> {
    translate_with(ssp_path, opts, Mode::Load)
}

/// Writes the system file of the SSP to `out`, with the FMUs copied into the folder
/// `<stem>_fmus/` beside it, relative `fmu` paths, and a comment header naming the SSP.
/// Warnings go to the log (and into the header).
pub fn convert_to_toml(ssp: &Path, out: &Path, opts: &SspOptions) -> Result<(), FmiError> {
    let stem = out.file_stem().and_then(|s| s.to_str()).unwrap_or("system").to_string();
    let rel = format!("{stem}_fmus");
    let dir = out.parent().unwrap_or(Path::new("")).join(&rel);
    let t = translate_with(ssp, opts, Mode::Convert { dir: &dir, rel })?;
    for w in &t.warnings {
        tracing::warn!("{w}");
    }
    std::fs::write(out, t.toml).map_err(|source| FmiError::Io { path: out.to_path_buf(), source })
}

enum Mode<'a> {
    Load,
    /// Copy FMUs into `dir`, written as `rel/<file>`.
    Convert {
        dir: &'a Path,
        rel: String,
    },
}

fn translate_with(ssp: &Path, opts: &SspOptions, mode: Mode) -> Result<Translation, FmiError> {
    let extracted = archive::extract(ssp)?;
    let mut rep = Report::new(ssp);
    let Some(ssd) = ssd::read(&extracted, &mut rep) else { return Err(rep.into_error()) };
    let tree = resolve::tree(&ssd, &extracted, &mut rep);
    validate::connectors(&tree, &mut rep);
    let mut bound = params::apply(&ssd, &tree, &extracted, &mut rep);
    let conns = flatten::connect(&tree, &mut bound, &mut rep);
    let settings = settings::settings(&ssd, opts, &mut rep);
    let settings = match settings {
        Some(s) if rep.problems.is_empty() => s,
        _ => return Err(rep.into_error()),
    };
    let mut header =
        vec![format!("Generated by mimic from {} ({}, SSP {}, system '{}').", ssp.display(), ssd::SSD_FILE, ssd.version, ssd.name)];
    let mut copied: BTreeMap<PathBuf, String> = BTreeMap::new();
    let mut fmus = Vec::new();
    for leaf in &tree.leaves {
        fmus.push(match &leaf.imp {
            Impl::Fmu { path, .. } => Some(match &mode {
                Mode::Load => std::path::absolute(path).unwrap_or_else(|_| path.clone()).display().to_string(),
                Mode::Convert { dir, rel } => copy_fmu(path, dir, rel, &mut copied)?,
            }),
            _ => None,
        });
    }
    match &mode {
        Mode::Load => header
            .push("It is regenerated on every run; to edit the system, convert it once with `mimic convert IN.ssp -o OUT.toml`.".into()),
        Mode::Convert { rel, .. } => {
            header.push(format!("Converted with `mimic convert`; the FMUs are in {rel}/, parameters are inlined."))
        }
    }
    let units: Vec<emit::UnitOut> = tree
        .leaves
        .iter()
        .zip(&fmus)
        .zip(&bound.leaf)
        .map(|((l, fmu), params)| emit::UnitOut {
            name: &l.name,
            kind: match &l.imp {
                Impl::Mimic { kind } => kind,
                _ => "fmu",
            },
            fmu: fmu.clone(),
            step: l.comp.mimic.step.as_ref(),
            settings: &l.comp.mimic.settings,
            params,
        })
        .collect();
    let conns: Vec<emit::ConnOut> = conns
        .iter()
        .map(|c| emit::ConnOut {
            from: format!("{}.{}", tree.leaves[c.from.0].name, c.from.1),
            to: format!("{}.{}", tree.leaves[c.to.0].name, c.to.1),
            gain: c.gain,
            offset: c.offset,
        })
        .collect();
    let record_all = opts
        .record_all
        .then(|| (format!("{}.csv", settings.name.replace(['/', '\\'], "_")), tree.leaves.iter().map(|l| l.name.clone()).collect()));
    let toml = emit::toml(&header, &rep.warnings, &settings, &units, &conns, record_all);
    Ok(Translation { toml, warnings: rep.warnings, name: settings.name })
}

/// Copies an FMU into `dir` once (a second FMU with the same file name gets `_2`, ...).
fn copy_fmu(path: &Path, dir: &Path, rel: &str, copied: &mut BTreeMap<PathBuf, String>) -> Result<String, FmiError> {
    if let Some(done) = copied.get(path) {
        return Ok(done.clone());
    }
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| FmiError::Io { path: p, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("unit");
    let mut name = format!("{stem}.fmu");
    let mut n = 1;
    while copied.values().any(|v| v == &format!("{rel}/{name}")) {
        n += 1;
        name = format!("{stem}_{n}.fmu");
    }
    let target = dir.join(&name);
    std::fs::copy(path, &target).map_err(io(&target))?;
    let written = format!("{rel}/{name}");
    copied.insert(path.to_path_buf(), written.clone());
    Ok(written)
}
