//! A prototype trajectory with its spatial variance from several demonstrations (thesis
//! Sec. 3.9.2): DTW aligns every demonstration to a reference one (the medoid: smallest sum
//! of DTW costs to the others), the aligned samples `(t_ref, x)` are encoded in a GMM, and
//! GMR at evenly spaced times gives the prototype `mean(t)` and `Sigma(t)`.

use super::dtw::{dtw, warp_onto};
use super::error::{DemoError, Result, check_finite, rows};
use super::gmr::{EmOptions, Gmm, fit};

/// One demonstration: sample times `(n)` and points `(n, m)` row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    pub times: Vec<f64>,
    pub points: Vec<f64>,
}

/// Settings of [`prototype`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrototypeOptions {
    /// Sampling points of the prototype (>= 2).
    pub samples: usize,
    pub em: EmOptions,
}

impl Default for PrototypeOptions {
    fn default() -> Self {
        PrototypeOptions { samples: 50, em: EmOptions::default() }
    }
}

/// The prototype trajectory and its covariance per sampling point.
#[derive(Debug, Clone, PartialEq)]
pub struct Prototype {
    pub m: usize,
    /// `(samples)`, spanning the reference demonstration's time.
    pub times: Vec<f64>,
    /// `(samples, m)`.
    pub points: Vec<f64>,
    /// `(samples, m, m)`, row-major blocks.
    pub covs: Vec<f64>,
    /// Index of the reference (medoid) demonstration.
    pub reference: usize,
    /// Every demonstration warped onto the reference's time axis, `(n_ref, m)` each.
    pub aligned: Vec<Vec<f64>>,
    pub gmm: Gmm,
}

fn validate(demos: &[Demonstration], m: usize) -> Result<()> {
    if demos.is_empty() {
        return Err(DemoError::NoDemonstrations);
    }
    for (k, d) in demos.iter().enumerate() {
        let n = rows("demonstration points", &d.points, m)?;
        if n != d.times.len() {
            return Err(DemoError::Length { what: "demonstration times", expected: n, got: d.times.len() });
        }
        if n < 2 {
            return Err(DemoError::TooShort { what: "demonstration", got: n, needed: 2 });
        }
        check_finite("demonstration points", &d.points)?;
        check_finite("demonstration times", &d.times)?;
        if let Some(i) = (1..n).find(|&i| d.times[i] <= d.times[i - 1]) {
            return Err(DemoError::NonIncreasingTime { demo: k, index: i });
        }
    }
    Ok(())
}

/// Builds the prototype of `demos` (dimension `m`).
///
/// Errors: no demonstrations, inconsistent sizes, too few samples, non-finite values,
/// non-increasing times, bad options (see [`fit`]).
pub fn prototype(demos: &[Demonstration], m: usize, o: &PrototypeOptions) -> Result<Prototype> {
    validate(demos, m)?;
    if o.samples < 2 {
        return Err(DemoError::Parameter { what: "samples", value: o.samples as f64, reason: "must be >= 2" });
    }
    let count = demos.len();
    let mut cost = vec![0.0; count];
    for a in 0..count {
        for b in a + 1..count {
            let c = dtw(&demos[a].points, &demos[b].points, m)?.cost;
            cost[a] += c;
            cost[b] += c;
        }
    }
    let reference = (0..count).min_by(|&a, &b| cost[a].total_cmp(&cost[b])).unwrap_or(0);
    let r = &demos[reference];
    let aligned = demos.iter().map(|d| warp_onto(&r.points, &d.points, m)).collect::<Result<Vec<_>>>()?;
    let dim = 1 + m;
    let mut samples = Vec::with_capacity(count * r.times.len() * dim);
    for a in &aligned {
        for (j, t) in r.times.iter().enumerate() {
            samples.push(*t);
            samples.extend_from_slice(&a[j * m..(j + 1) * m]);
        }
    }
    let gmm = fit(&samples, dim, &o.em)?;
    let (t0, t1) = (r.times[0], r.times[r.times.len() - 1]);
    let times: Vec<f64> = (0..o.samples).map(|i| t0 + (t1 - t0) * i as f64 / (o.samples - 1) as f64).collect();
    let (mut points, mut covs) = (Vec::with_capacity(o.samples * m), Vec::with_capacity(o.samples * m * m));
    for &t in &times {
        let (mean, cov) = gmm.regress(t);
        points.extend(mean.iter());
        for i in 0..m {
            for j in 0..m {
                covs.push(cov[(i, j)]);
            }
        }
    }
    Ok(Prototype { m, times, points, covs, reference, aligned, gmm })
}
