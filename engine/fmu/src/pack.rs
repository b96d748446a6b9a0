//! `mimic export`: a unit kind with its parameters packed as an FMI 3.0 Co-Simulation FMU.
//!
//! The archive holds `modelDescription.xml` (what `mimic describe` writes for the same
//! parameters), `binaries/x86_64-linux/<modelIdentifier>.so` (this crate's cdylib: one
//! library serves every kind), and `resources/mimic-unit.toml` (kind and parameters) with
//! every data file a parameter names, copied beside it and referred to by file name.

use crate::config::UnitConfig;
use crate::registry::{not_exportable, registry};
use mimic_cosim::{ParamValue, Params, UnitContext, xml};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// What to export.
#[derive(Clone, Debug)]
pub struct Export {
    pub kind: String,
    pub parameters: BTreeMap<String, ParamValue>,
    /// Where relative file parameters are found.
    pub base_dir: PathBuf,
    /// The FMU's library (`libmimic_fmu.so`).
    pub library: PathBuf,
    pub out: PathBuf,
}

/// What was written.
#[derive(Clone, Debug)]
pub struct Exported {
    pub model_identifier: String,
    pub data_files: Vec<String>,
    pub model_description: String,
}

/// The library next to the running executable (`target/release/libmimic_fmu.so` beside
/// `target/release/mimic`), or `$MIMIC_FMU_LIBRARY`.
pub fn default_library() -> PathBuf {
    if let Some(p) = std::env::var_os("MIMIC_FMU_LIBRARY") {
        return PathBuf::from(p);
    }
    let exe = std::env::current_exe().unwrap_or_default();
    exe.parent().unwrap_or(Path::new(".")).join("libmimic_fmu.so")
}

/// Writes the FMU; the error names what is wrong (kind, parameter, library, output).
pub fn export(e: &Export) -> Result<Exported, String> {
    if let Some(why) = not_exportable(&e.kind) {
        return Err(format!("unit kind '{}' is not exportable: {why}", e.kind));
    }
    let reg = registry();
    let kind = reg.get(&e.kind).ok_or_else(|| format!("unknown unit kind '{}'; exportable kinds: {}", e.kind, reg.names().join(", ")))?;
    // Data files: string parameters naming an existing file travel in resources/.
    let mut parameters = e.parameters.clone();
    let mut data = Vec::new();
    for (key, value) in parameters.iter_mut() {
        if let ParamValue::Str(s) = value {
            let path = e.base_dir.join(&*s);
            if path.is_file() {
                let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| key.clone());
                data.push((name.clone(), path));
                *s = name;
            }
        }
    }
    let params = Params::new(e.parameters.clone(), e.base_dir.clone());
    let ctx = UnitContext { system: "export".into(), name: e.kind.clone(), system_file: None };
    let unit = (kind.factory)(&ctx, &params).map_err(|err| format!("cannot instantiate '{}': {err}", e.kind))?;
    if let Some(key) = params.unread().first() {
        return Err(format!("unknown parameter '{key}' for '{}'; accepted: {}", e.kind, params.asked().join(", ")));
    }
    let desc = unit.description();
    let id = desc.model_name.clone();
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') || id.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(format!("model name '{id}' is not a C identifier, so it cannot be the modelIdentifier"));
    }
    // FMI 3.0 requires unique variable names ("time" is the independent variable the
    // description adds): an importer would resolve a duplicated name to one of them only.
    let mut seen: BTreeMap<&str, u32> = BTreeMap::from([("time", desc.variables.len() as u32)]);
    for v in &desc.variables {
        if let Some(first) = seen.insert(v.name.as_str(), v.vr.0) {
            return Err(format!(
                "'{}' has two variables named '{}' (value references {first} and {}); FMI 3.0 requires unique names, so it cannot be exported until the unit renames one",
                e.kind, v.name, v.vr.0
            ));
        }
    }
    let xml = xml::model_description_xml(desc);
    let library = std::fs::read(&e.library).map_err(|err| {
        format!(
            "{}: {err} (the FMU library; build it with `cargo build --release -p mimic-fmu`, or set MIMIC_FMU_LIBRARY)",
            e.library.display()
        )
    })?;
    let config = UnitConfig { kind: e.kind.clone(), parameters };
    let file = std::fs::File::create(&e.out).map_err(|err| format!("{}: {err}", e.out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(0o644);
    let mut put = |name: &str, bytes: &[u8], mode: u32| -> Result<(), String> {
        zip.start_file(name, opts.unix_permissions(mode)).map_err(|err| format!("{}: {err}", e.out.display()))?;
        zip.write_all(bytes).map_err(|err| format!("{}: {err}", e.out.display()))
    };
    put("modelDescription.xml", xml.as_bytes(), 0o644)?;
    put(&format!("binaries/x86_64-linux/{id}.so"), &library, 0o755)?;
    put(&format!("resources/{}", crate::config::FILE), config.to_toml().as_bytes(), 0o644)?;
    let mut names = Vec::new();
    for (name, path) in &data {
        let bytes = std::fs::read(path).map_err(|err| format!("{}: {err}", path.display()))?;
        put(&format!("resources/{name}"), &bytes, 0o644)?;
        names.push(name.clone());
    }
    zip.finish().map_err(|err| format!("{}: {err}", e.out.display()))?;
    Ok(Exported { model_identifier: id, data_files: names, model_description: xml })
}
