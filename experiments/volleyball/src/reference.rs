//! The precomputed reference hitting motion (`scenarios/data/volleyball_reference.csv`, written
//! by `scripts/volleyball/make_reference.py`): task poses `(x, y, psi)` of the plate site on a
//! uniform time grid, rest -> hit -> rest. Velocities and accelerations are central
//! differences. For the convex-hull bounds (2.28) the motion is cut into segments of about
//! `segment` seconds of reference time (thesis: 50 ms), split at the hit sample; each segment
//! keeps the axis-aligned bounding box of its samples and of the straight chords between them
//! (four points in 2D: a convex superset of the reference path on the segment, as in the
//! thesis' "four sampling points" per segment hull).

use crate::error::{Result, VolleyError};
use crate::spline::DIM;
use mimic_cosim::csv::Layout;
use std::path::Path;

/// Most segments of the reference.
pub const MAX_SEGMENTS: usize = 32;

/// One reference segment: sample range and the bounding box `[xmin, xmax, ymin, ymax]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub tau0: f64,
    pub tau1: f64,
    pub bbox: [f64; 4],
}

#[derive(Debug, Clone)]
pub struct Reference {
    dt: f64,
    p: Vec<[f64; DIM]>,
    v: Vec<[f64; DIM]>,
    a: Vec<[f64; DIM]>,
    hit: usize,
    segments: Vec<Segment>,
}

impl Reference {
    /// Reads `t,x,y,psi` rows (header first) from `path`, through the engine's data-file
    /// reader ([`mimic_cosim::csv`]: blank lines and `#` comments skipped, errors with the line).
    pub fn read_csv(path: &Path, hit_time: f64, segment: f64) -> Result<Self> {
        const LAYOUT: Layout = Layout { header: "t,x,y,psi", leading: "t", min_columns: 1 + DIM };
        let table = mimic_cosim::csv::read(path, "reference", &LAYOUT).map_err(|e| VolleyError::Reference(e.to_string()))?;
        if table.columns() != 1 + DIM {
            return Err(VolleyError::Reference(format!("{}: {} columns; expected 4: t,x,y,psi", path.display(), table.columns())));
        }
        let mut t = Vec::with_capacity(table.len());
        let mut p = Vec::with_capacity(table.len());
        for (line, v) in table.rows() {
            if v.iter().any(|x| !x.is_finite()) {
                return Err(VolleyError::Reference(format!("{} line {line}: expected 4 finite columns t,x,y,psi", path.display())));
            }
            t.push(v[0]);
            p.push([v[1], v[2], v[3]]);
        }
        Self::from_samples(&t, p, hit_time, segment)
    }

    /// Builds the reference from uniform samples `t` (strictly increasing, equal spacing).
    pub fn from_samples(t: &[f64], p: Vec<[f64; DIM]>, hit_time: f64, segment: f64) -> Result<Self> {
        let n = p.len();
        if n < 5 || t.len() != n {
            return Err(VolleyError::Reference(format!("needs at least 5 samples with times, got {n}")));
        }
        let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
        if !(dt > 0.0) || t.windows(2).any(|w| ((w[1] - w[0]) - dt).abs() > 1e-6 * dt.max(1e-3)) {
            return Err(VolleyError::Reference("the samples must be equally spaced in time".into()));
        }
        let hit = ((hit_time - t[0]) / dt).round();
        if !(hit >= 1.0 && hit <= (n - 2) as f64) {
            return Err(VolleyError::OutOfRange { what: "hit_time", expected: "inside the reference", value: hit_time });
        }
        if !(segment >= 2.0 * dt) {
            return Err(VolleyError::OutOfRange { what: "segment", expected: ">= two reference samples", value: segment });
        }
        let hit = hit as usize;
        let mut v = vec![[0.0; DIM]; n];
        let mut a = vec![[0.0; DIM]; n];
        for k in 0..n {
            let (l, r) = (k.saturating_sub(1), (k + 1).min(n - 1));
            for d in 0..DIM {
                v[k][d] = (p[r][d] - p[l][d]) / ((r - l) as f64 * dt);
                if k > 0 && k < n - 1 {
                    a[k][d] = (p[k + 1][d] - 2.0 * p[k][d] + p[k - 1][d]) / (dt * dt);
                }
            }
        }
        let mut segments = Vec::new();
        for (lo, hi) in [(0, hit), (hit, n - 1)] {
            let count = (((hi - lo) as f64 * dt) / segment).round().max(1.0) as usize;
            for s in 0..count {
                let (i0, i1) = (lo + (hi - lo) * s / count, lo + (hi - lo) * (s + 1) / count);
                let mut bbox = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
                for q in &p[i0..=i1] {
                    bbox = [bbox[0].min(q[0]), bbox[1].max(q[0]), bbox[2].min(q[1]), bbox[3].max(q[1])];
                }
                segments.push(Segment { tau0: i0 as f64 * dt, tau1: i1 as f64 * dt, bbox });
            }
        }
        if segments.len() > MAX_SEGMENTS {
            return Err(VolleyError::OutOfRange { what: "segment", expected: "at most 32 segments over the reference", value: segment });
        }
        Ok(Reference { dt, p, v, a, hit, segments })
    }

    /// Reference time of the hit.
    pub fn hit_time(&self) -> f64 {
        self.hit as f64 * self.dt
    }

    /// Reference duration.
    pub fn duration(&self) -> f64 {
        (self.p.len() - 1) as f64 * self.dt
    }

    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    pub fn start(&self) -> [f64; DIM] {
        self.p[0]
    }

    /// Pose, velocity and acceleration at reference time `tau` (linear interpolation,
    /// clamped to the ends).
    pub fn sample(&self, tau: f64, p: &mut [f64; DIM], v: &mut [f64; DIM], a: &mut [f64; DIM]) {
        let x = (tau / self.dt).clamp(0.0, (self.p.len() - 1) as f64);
        let i = (x.floor() as usize).min(self.p.len() - 2);
        let s = x - i as f64;
        for d in 0..DIM {
            p[d] = self.p[i][d] + s * (self.p[i + 1][d] - self.p[i][d]);
            v[d] = self.v[i][d] + s * (self.v[i + 1][d] - self.v[i][d]);
            a[d] = self.a[i][d] + s * (self.a[i + 1][d] - self.a[i][d]);
        }
    }
}
