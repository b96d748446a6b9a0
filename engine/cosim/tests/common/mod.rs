//! Helpers shared by the master's integration tests.
#![allow(dead_code)]

use mimic_cosim::{Master, Registry, system};
use std::path::{Path, PathBuf};

/// Builds a master from system-file text (as if read from `<dir>/system.toml`).
pub fn master(text: &str) -> Master {
    match system::load_str(text, Path::new("test/system.toml"), &Registry::with_reference_units()) {
        Ok(m) => m,
        Err(e) => panic!("system should load:\n{e}"),
    }
}

/// The load error message for an invalid system file.
pub fn load_error(text: &str) -> String {
    match system::load_str(text, Path::new("bad.toml"), &Registry::with_reference_units()) {
        Ok(_) => panic!("system should be rejected:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// A fresh, empty directory under the system temp dir.
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mimic-test-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Reads a CSV written by the recorder: header and rows of numbers.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).expect("csv exists");
    let mut lines = text.lines();
    let header = lines.next().expect("header").split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().expect("number")).collect()).collect();
    (header, rows)
}

/// Runs the master to its stop time through the stepping API, calling `probe` at every
/// communication point (including the start).
pub fn step_through(m: &mut Master, mut probe: impl FnMut(&Master)) {
    m.initialize().expect("initialize");
    probe(m);
    while m.time() < m.stop_time() {
        m.step().expect("step");
        probe(m);
    }
    m.terminate().expect("terminate");
}
