//! The demonstration of both hands: a CSV file `t, lx, ly, lz, rx, ry, rz, phase` (one
//! header line, `#` comments), equitemporal, phase 0 = hands free, 1 = the left hand carries
//! the bin, 2 = both hands hold the bag.

use super::BinLitterError;
use mimic_cosim::csv::Layout;
use std::path::Path;

/// The demonstration: both hands' samples and the instants where the phase changes.
#[derive(Debug, Clone)]
pub struct Demo {
    /// Sample times from 0 (s).
    pub times: Vec<f64>,
    /// Row-major `(n, 3)` per hand: `[left, right]`.
    pub hands: [Vec<f64>; 2],
    pub phase: Vec<i64>,
    pub keys: Keys,
}

/// Sample indices of the grasp and release instants (first sample of each new phase).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Keys {
    pub grasp_bin: usize,
    pub release_bin: usize,
    pub grasp_bag: usize,
    pub release_bag: usize,
}

fn format(path: &str, reason: impl Into<String>) -> BinLitterError {
    BinLitterError::Demo { path: path.into(), reason: reason.into() }
}

/// Reads and checks the demonstration file.
pub fn read(path: &Path) -> Result<Demo, BinLitterError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format(&shown, e.to_string()))?;
    parse(&text).map_err(|r| format(&shown, r))
}

/// The demonstration's columns, in order.
const LAYOUT: Layout = Layout { header: "t,lx,ly,lz,rx,ry,rz,phase", leading: "t", min_columns: 8 };

/// Parses the text of a demonstration file (through the engine's data-file reader,
/// [`mimic_cosim::csv`]), then checks the columns' meaning.
pub fn parse(text: &str) -> Result<Demo, String> {
    let table = mimic_cosim::csv::parse(text, &LAYOUT)?;
    let cols: Vec<&str> = table.header().split(',').map(str::trim).collect();
    if cols != ["t", "lx", "ly", "lz", "rx", "ry", "rz", "phase"] {
        return Err(format!("header '{}' should be '{}'", table.header(), LAYOUT.header));
    }
    let (mut times, mut l, mut r, mut phase) = (vec![], vec![], vec![], vec![]);
    for (line, v) in table.rows() {
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(format!("line {line}: value {x} is not finite"));
        }
        if !matches!(v[7], 0.0 | 1.0 | 2.0) {
            return Err(format!("line {line}: phase {} is not 0, 1 or 2", v[7]));
        }
        times.push(v[0]);
        l.extend_from_slice(&v[1..4]);
        r.extend_from_slice(&v[4..7]);
        phase.push(v[7] as i64);
    }
    let n = times.len();
    if n < 10 {
        return Err(format!("{n} samples; expected at least 10"));
    }
    let dt = times[1] - times[0];
    if times[0] != 0.0 || !(dt > 0.0) || times.windows(2).any(|w| ((w[1] - w[0]) - dt).abs() > 1e-6) {
        return Err("times must start at 0 and be equally spaced".into());
    }
    let first = |ph: i64, from: usize| (from..n).find(|&i| phase[i] == ph);
    let grasp_bin = first(1, 0).ok_or("no phase 1 (bin carried)")?;
    let release_bin = (grasp_bin..n).find(|&i| phase[i] != 1).ok_or("phase 1 never ends")?;
    let grasp_bag = first(2, release_bin).ok_or("no phase 2 (bag held) after the bin phase")?;
    let release_bag = (grasp_bag..n).find(|&i| phase[i] != 2).ok_or("phase 2 never ends")?;
    if release_bag + 1 >= n {
        return Err("the bag must be released before the last sample".into());
    }
    Ok(Demo { times, hands: [l, r], phase, keys: Keys { grasp_bin, release_bin, grasp_bag, release_bag } })
}
