//! Shared by the FMU import tests: the test FMUs of `tests/fmus` (built once per test
//! binary with `tests/fmus/build.py`, which skips what is up to date) and systems written
//! into temporary directories.

#![allow(dead_code)]

use mimic_cosim::{Master, Registry, Summary, system};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// The directory holding every test FMU.
pub fn fmus() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("test-fmus");
        let status = std::process::Command::new("python3")
            .arg(repo().join("tests/fmus/build.py"))
            .arg(&out)
            .status()
            .expect("python3 runs tests/fmus/build.py");
        assert!(status.success(), "tests/fmus/build.py failed");
        out
    })
}

pub fn fmu(name: &str) -> String {
    fmus().join(format!("{name}.fmu")).display().to_string()
}

/// Built-in units plus `fmu`.
pub fn registry() -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_fmi::register(&mut r);
    r
}

/// Writes `text` as a system file in a fresh temporary directory.
pub fn system_file(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("system.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

pub fn load(path: &Path) -> Result<Master, String> {
    system::load(path, &registry()).map_err(|e| e.to_string())
}

/// Loads and runs; the CSV of `file` and the summary (or the error and the rows so far).
pub fn run(text: &str, file: &str) -> (Result<Summary, String>, String) {
    let (dir, path) = system_file(text);
    let mut m = load(&path).unwrap_or_else(|e| panic!("{e}"));
    let out = dir.path().join("out");
    let r = m.run(&out, false).map_err(|e| e.to_string());
    let csv = std::fs::read_to_string(out.join(file)).unwrap_or_default();
    (r, csv)
}

/// The column `name` of a CSV as floats.
pub fn column(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"));
    lines.map(|l| l.split(',').nth(i).unwrap().parse().unwrap()).collect()
}
