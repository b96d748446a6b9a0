//! FMU and SSP archives: unzipped once into a cache keyed by the archive's SHA-256, never
//! into the source tree.
//!
//! The cache lives in `$MIMIC_FMU_CACHE`, else `$XDG_CACHE_HOME/mimic/fmu`, else
//! `$HOME/.cache/mimic/fmu`. An archive is extracted into a temporary sibling directory and
//! renamed into place, so a concurrent or interrupted extraction never leaves a half tree
//! that a later run would trust. Entry names that would leave the directory (`..`,
//! absolute paths) are refused.

use crate::error::FmiError;
use sha2::{Digest, Sha256};
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};

/// An archive extracted into the cache.
#[derive(Clone, Debug)]
pub struct Extracted {
    /// The archive as the user named it.
    pub archive: PathBuf,
    /// The directory holding its contents.
    pub dir: PathBuf,
    /// Hex SHA-256 of the archive bytes.
    pub sha256: String,
}

impl Extracted {
    /// The path of `name` (a `/`-separated path inside the archive).
    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
    /// Reads `name` as text; a missing file is [`FmiError::MissingFile`].
    pub fn read_text(&self, name: &str) -> Result<String, FmiError> {
        let path = self.file(name);
        match fs::read_to_string(&path) {
            Ok(text) => Ok(text),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                Err(FmiError::MissingFile { archive: self.archive.clone(), file: name.to_string() })
            }
            Err(source) => Err(FmiError::Io { path, source }),
        }
    }
    /// The entries under `folder` (one level), for messages such as "the archive has: ...".
    pub fn list(&self, folder: &str) -> Vec<String> {
        let mut out = Vec::new();
        let root = self.file(folder);
        let mut stack = vec![root.clone()];
        while let Some(d) = stack.pop() {
            let Ok(rd) = fs::read_dir(&d) else { continue };
            for e in rd.flatten() {
                let p = e.path();
                if p.is_dir() {
                    stack.push(p);
                } else if let Ok(rel) = p.strip_prefix(&self.dir) {
                    out.push(rel.to_string_lossy().into_owned());
                }
            }
        }
        out.sort();
        out
    }
}

/// The cache root (see the module documentation).
pub fn cache_root() -> PathBuf {
    if let Some(dir) = std::env::var_os("MIMIC_FMU_CACHE") {
        return PathBuf::from(dir);
    }
    if let Some(dir) = std::env::var_os("XDG_CACHE_HOME") {
        return PathBuf::from(dir).join("mimic").join("fmu");
    }
    if let Some(home) = std::env::var_os("HOME") {
        return PathBuf::from(home).join(".cache").join("mimic").join("fmu");
    }
    std::env::temp_dir().join("mimic-fmu-cache")
}

/// Extracts `archive` into the cache (once per distinct content) and returns where.
pub fn extract(archive: &Path) -> Result<Extracted, FmiError> {
    let io = |source| FmiError::Io { path: archive.to_path_buf(), source };
    let bytes = fs::read(archive).map_err(io)?;
    let sha256 = hex(&Sha256::digest(&bytes));
    let root = cache_root();
    let dir = root.join(&sha256[..32]);
    if dir.join(".complete").is_file() {
        return Ok(Extracted { archive: archive.to_path_buf(), dir, sha256 });
    }
    fs::create_dir_all(&root).map_err(|source| FmiError::Io { path: root.clone(), source })?;
    let tmp = root.join(format!(".{}-{}-{}", &sha256[..16], std::process::id(), unique()));
    let result = unzip_into(archive, &bytes, &tmp);
    if let Err(e) = result {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    fs::write(tmp.join(".complete"), &sha256).map_err(|source| FmiError::Io { path: tmp.clone(), source })?;
    if fs::rename(&tmp, &dir).is_err() {
        // Another process extracted the same archive first: use its copy.
        let _ = fs::remove_dir_all(&tmp);
        if !dir.join(".complete").is_file() {
            return Err(FmiError::Io {
                path: dir.clone(),
                source: std::io::Error::other("cache directory exists but is incomplete; delete it"),
            });
        }
    }
    Ok(Extracted { archive: archive.to_path_buf(), dir, sha256 })
}

fn unzip_into(archive: &Path, bytes: &[u8], into: &Path) -> Result<(), FmiError> {
    let zip_err = |source| FmiError::Zip { path: archive.to_path_buf(), source };
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(bytes)).map_err(zip_err)?;
    fs::create_dir_all(into).map_err(|source| FmiError::Io { path: into.to_path_buf(), source })?;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(zip_err)?;
        let Some(rel) = entry.enclosed_name() else {
            return Err(FmiError::invalid(archive, entry.name(), "entry name leaves the archive's directory"));
        };
        let target = into.join(rel);
        let io = |source| FmiError::Io { path: target.clone(), source };
        if entry.is_dir() {
            fs::create_dir_all(&target).map_err(io)?;
            continue;
        }
        if let Some(parent) = target.parent() {
            fs::create_dir_all(parent).map_err(io)?;
        }
        let mut data = Vec::with_capacity(entry.size() as usize);
        entry.read_to_end(&mut data).map_err(|source| FmiError::Io { path: target.clone(), source })?;
        fs::write(&target, &data).map_err(io)?;
        #[cfg(unix)]
        if let Some(mode) = entry.unix_mode() {
            use std::os::unix::fs::PermissionsExt;
            let _ = fs::set_permissions(&target, fs::Permissions::from_mode(mode & 0o755 | 0o600));
        }
    }
    Ok(())
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn unique() -> u64 {
    use std::sync::atomic::{AtomicU64, Ordering};
    static N: AtomicU64 = AtomicU64::new(0);
    let t = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_nanos() as u64).unwrap_or(0);
    t ^ N.fetch_add(1, Ordering::Relaxed)
}
