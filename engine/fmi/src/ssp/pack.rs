//! `.toml` -> `.ssp`: a mimic system file packed as an SSP archive. FMU units become
//! components of type `application/x-fmu-sharedlibrary` with their FMUs in `resources/`;
//! built-in units become components of type `application/x-mimic-unit` with source
//! `mimic:<kind>`; every parameter goes into `resources/parameters.ssv` (bound at the
//! system, named `unit.parameter`); gain/offset become `ssc:LinearTransformation`; the
//! `[system]` section, recorders and events go into the `org.mimic.system` annotation.

use super::write::{self, CompOut, ParamOut};
use crate::error::FmiError;
use crate::fmu::Fmu;
use crate::model::FmuModel;
use mimic_cosim::system::file::{self, SystemFile};
use mimic_cosim::{ParamValue, VarType};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Section keys of an FMU unit that are settings, not FMU variables.
const FMU_SETTINGS: [&str; 4] = ["instance", "debug_logging", "remote", "fmu"];

/// Writes the SSP archive `out` for the system file `toml`.
pub fn convert_to_ssp(toml: &Path, out: &Path) -> Result<(), FmiError> {
    let fail = |message: String| FmiError::SspConvert { path: toml.to_path_buf(), message };
    let text = std::fs::read_to_string(toml).map_err(|source| FmiError::Io { path: toml.to_path_buf(), source })?;
    let sys = file::parse(&text).map_err(|e| fail(e.to_string()))?;
    let base = toml.parent().unwrap_or(Path::new(""));
    if sys.report.is_some() {
        tracing::warn!("{}: the [report] section has no SSP form and is left out", toml.display());
    }
    if sys.zenoh.is_some() {
        tracing::warn!("{}: the [zenoh] section has no SSP form and is left out", toml.display());
    }
    let mut packed: BTreeMap<PathBuf, String> = BTreeMap::new();
    let mut comps = Vec::new();
    let mut params = Vec::new();
    for u in &sys.units {
        let name = u.name.get_ref().clone();
        let kind = u.kind.get_ref().as_str();
        let mut all: BTreeMap<String, ParamValue> = u.extra.clone();
        all.extend(u.parameters.clone());
        let (mut settings, mut model) = (Vec::new(), None);
        let (mime, source) = if kind == "fmu" {
            let Some(ParamValue::Str(rel)) = all.get("fmu") else {
                return Err(fail(format!("unit '{name}' has no fmu = \"path.fmu\"")));
            };
            let path = base.join(rel);
            let (m, _) = Fmu::inspect(&path)?;
            model = Some(m);
            let entry = resource_name(&path, &mut packed);
            ("application/x-fmu-sharedlibrary", entry)
        } else {
            ("application/x-mimic-unit", format!("mimic:{kind}"))
        };
        for (key, value) in all {
            let is_setting = if model.is_some() { FMU_SETTINGS.contains(&key.as_str()) } else { key == "remote" };
            if key == "fmu" && model.is_some() {
                continue;
            }
            if is_setting {
                settings.push((key, value));
                continue;
            }
            let var = model.as_ref().and_then(|m: &FmuModel| m.by_name(&key));
            let p = param(&format!("{name}.{key}"), &value, var.map(|v| (v.ty.lane(), !v.dims.is_empty())))
                .map_err(|e| fail(format!("unit '{name}': parameter '{key}': {e}")))?;
            params.push(p);
        }
        let connectors = match &model {
            Some(m) => m
                .variables
                .iter()
                .filter(|v| matches!(v.causality, mimic_cosim::Causality::Input | mimic_cosim::Causality::Output))
                .map(|v| (v.name.clone(), v.causality.fmi_name().to_string(), Some(write::type_element(v.ty.lane()))))
                .collect(),
            None => connected(&sys, &name),
        };
        comps.push(CompOut { name, mime, source, connectors, step: u.step.clone(), settings });
    }
    let mut conns = Vec::new();
    for c in &sys.connections {
        let split = |s: &str| -> Result<(String, String), FmiError> {
            match s.split_once('.') {
                Some((u, v)) if !v.contains('[') => Ok((u.to_string(), v.to_string())),
                _ => Err(fail(format!(
                    "connection '{}' -> '{}': element addressing (x[i]) and malformed references have no SSP 1.0 form",
                    c.from.get_ref(),
                    c.to.get_ref()
                ))),
            }
        };
        conns.push((split(c.from.get_ref())?, split(c.to.get_ref())?, c.gain, c.offset));
    }
    let v2 = params.iter().any(|p| p.needs_v2);
    let ssd = write::ssd(&sys, &comps, &conns, !params.is_empty());
    let mut files: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), ssd.into_bytes())];
    if !params.is_empty() {
        files.push(("resources/parameters.ssv".into(), write::ssv(&params, v2).into_bytes()));
    }
    for (path, entry) in &packed {
        let bytes = std::fs::read(path).map_err(|source| FmiError::Io { path: path.clone(), source })?;
        files.push((entry.clone(), bytes));
    }
    zip_files(out, &files)
}

/// The `resources/` entry of an FMU (once per file; a second FMU with the same name gets `_2`).
fn resource_name(path: &Path, packed: &mut BTreeMap<PathBuf, String>) -> String {
    let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    if let Some(e) = packed.get(&key) {
        return e.clone();
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("unit");
    let mut entry = format!("resources/{stem}.fmu");
    let mut n = 1;
    while packed.values().any(|v| v == &entry) {
        n += 1;
        entry = format!("resources/{stem}_{n}.fmu");
    }
    packed.insert(key, entry.clone());
    entry
}

/// Connectors of a built-in unit: those its connections use (kinds from the direction).
fn connected(sys: &SystemFile, unit: &str) -> Vec<(String, String, Option<&'static str>)> {
    let mut out: Vec<(String, String, Option<&'static str>)> = Vec::new();
    for c in &sys.connections {
        for (r, kind) in [(c.from.get_ref(), "output"), (c.to.get_ref(), "input")] {
            if let Some((u, v)) = r.split_once('.')
                && u == unit
                && !out.iter().any(|(n, _, _)| n == v)
            {
                out.push((v.to_string(), kind.to_string(), None));
            }
        }
    }
    out
}

/// A parameter as an `ssv:Parameter`; `var` is the FMU variable's lane and whether it is an
/// array, where known.
fn param(name: &str, value: &ParamValue, var: Option<(VarType, bool)>) -> Result<ParamOut, String> {
    let (items, array) = match value {
        ParamValue::Array(a) => (a.iter().collect::<Vec<_>>(), true),
        one => (vec![one], var.is_some_and(|(_, arr)| arr)),
    };
    if items.is_empty() {
        return Err("an empty array has no SSV form".into());
    }
    if items.iter().any(|i| matches!(i, ParamValue::Array(_))) {
        return Err("nested arrays have no SSV form".into());
    }
    let all = |f: fn(&ParamValue) -> bool| items.iter().all(|i| f(i));
    let lane = match var {
        Some((lane, _)) => lane,
        None if all(|i| matches!(i, ParamValue::Int(_))) => VarType::I64,
        None if all(|i| matches!(i, ParamValue::Int(_) | ParamValue::Float(_))) => VarType::F64,
        None if all(|i| matches!(i, ParamValue::Bool(_))) => VarType::Bool,
        None if all(|i| matches!(i, ParamValue::Str(_))) => VarType::Str,
        None => return Err("an array mixing types has no SSV form".into()),
    };
    let mut values = Vec::new();
    let mut wide = false;
    for i in &items {
        values.push(match (lane, i) {
            (VarType::F64, ParamValue::Float(f)) => format!("{f:?}"),
            (VarType::F64, ParamValue::Int(n)) => format!("{:?}", *n as f64),
            (VarType::I64, ParamValue::Int(n)) => {
                wide |= i32::try_from(*n).is_err();
                n.to_string()
            }
            (VarType::Bool, ParamValue::Bool(b)) => b.to_string(),
            (VarType::Str | VarType::Bytes, ParamValue::Str(s)) => s.clone(),
            (_, other) => return Err(format!("{other:?} does not fit the variable's type ({lane:?})")),
        });
    }
    let ty = match lane {
        VarType::F64 => "Real",
        VarType::I64 if wide => "Int64",
        VarType::I64 => "Integer",
        VarType::Bool => "Boolean",
        VarType::Str => "String",
        VarType::Bytes => "Binary",
    };
    Ok(ParamOut { name: name.to_string(), ty, values, array, needs_v2: array || wide })
}

fn zip_files(out: &Path, files: &[(String, Vec<u8>)]) -> Result<(), FmiError> {
    let io = |source| FmiError::Io { path: out.to_path_buf(), source };
    let zerr = |source| FmiError::Zip { path: out.to_path_buf(), source };
    let f = std::fs::File::create(out).map_err(io)?;
    let mut z = zip::ZipWriter::new(f);
    for (name, bytes) in files {
        let method = if name.ends_with(".fmu") { zip::CompressionMethod::Stored } else { zip::CompressionMethod::Deflated };
        z.start_file(name.as_str(), zip::write::SimpleFileOptions::default().compression_method(method)).map_err(zerr)?;
        z.write_all(bytes).map_err(io)?;
    }
    z.finish().map_err(zerr)?;
    Ok(())
}
