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

/// Parameters of the two-mass oscillator (see `msd.rs` in the reference units).
#[derive(Clone, Copy)]
pub struct Msd {
    pub m1: f64,
    pub k1: f64,
    pub c1: f64,
    pub m2: f64,
    pub k2: f64,
    pub c2: f64,
    pub kc: f64,
    pub cc: f64,
}

impl Msd {
    /// z' = A z for z = (x1, v1, x2, v2), the monolithic coupled system.
    pub fn matrix(&self) -> nalgebra::Matrix4<f64> {
        let Msd { m1, k1, c1, m2, k2, c2, kc, cc } = *self;
        nalgebra::Matrix4::new(
            0.0,
            1.0,
            0.0,
            0.0,
            (-k1 - kc) / m1,
            (-c1 - cc) / m1,
            kc / m1,
            cc / m1,
            0.0,
            0.0,
            0.0,
            1.0,
            kc / m2,
            cc / m2,
            (-k2 - kc) / m2,
            (-c2 - cc) / m2,
        )
    }
    /// The exact state at time t from z0.
    pub fn exact(&self, t: f64, z0: nalgebra::Vector4<f64>) -> nalgebra::Vector4<f64> {
        expm(self.matrix() * t) * z0
    }
}

/// exp(A) by scaling and squaring of a 20-term Taylor series: an independent reference.
pub fn expm(a: nalgebra::Matrix4<f64>) -> nalgebra::Matrix4<f64> {
    let norm = a.abs().row_sum().max();
    let s = (norm.log2().ceil().max(0.0) as i32) + 4;
    let scaled = a / 2f64.powi(s);
    let mut term = nalgebra::Matrix4::identity();
    let mut sum = nalgebra::Matrix4::identity();
    for k in 1..=20 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..s {
        sum = sum * sum;
    }
    sum
}
