//! Helpers of the planner tests: a reference CSV and a master built from system-file text.
#![allow(dead_code)]

use mimic_cosim::{Master, Registry, system};
use std::path::PathBuf;

/// Reference rows `(t, x, y)`.
pub type Rows = Vec<(f64, f64, f64)>;

/// `n` samples over `[0, duration]` of `x = t`, `y = sin(pi t / duration)`.
pub fn reference(n: usize, duration: f64) -> Rows {
    (0..n)
        .map(|i| {
            let t = duration * i as f64 / (n - 1) as f64;
            (t, t, (std::f64::consts::PI * t / duration).sin())
        })
        .collect()
}

/// A fresh directory holding `ref.csv` with the reference.
pub fn dir_with_reference(tag: &str, rows: &[(f64, f64, f64)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mimic-units-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut csv = String::from("t,x,y\n");
    for (t, x, y) in rows {
        csv.push_str(&format!("{t:.17e},{x:.17e},{y:.17e}\n"));
    }
    std::fs::write(dir.join("ref.csv"), csv).unwrap();
    dir
}

pub fn registry() -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_units::register(&mut r);
    r
}

/// The master of `text`, as if read from `<dir>/system.toml`.
pub fn master(dir: &std::path::Path, text: &str) -> Master {
    match system::load_str(text, &dir.join("system.toml"), &registry()) {
        Ok(m) => m,
        Err(e) => panic!("system should load:\n{e}"),
    }
}

/// The reference linearly interpolated at `t`.
pub fn interp(rows: &[(f64, f64, f64)], t: f64) -> [f64; 2] {
    let k = rows.iter().position(|r| r.0 > t).unwrap_or(rows.len());
    if k == 0 {
        return [rows[0].1, rows[0].2];
    }
    if k == rows.len() {
        let r = rows[rows.len() - 1];
        return [r.1, r.2];
    }
    let (a, b) = (rows[k - 1], rows[k]);
    let s = (t - a.0) / (b.0 - a.0);
    [a.1 + s * (b.1 - a.1), a.2 + s * (b.2 - a.2)]
}
