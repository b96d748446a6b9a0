//! Sampling of the data sets of Sec. 3.9.3 from the base shapes.
//!
//! Each sample of a class draws, from one ChaCha8 stream seeded by [`DatasetConfig::seed`]:
//!
//! * a smooth wobble of the shape (two low-frequency sinusoids per coordinate, amplitude
//!   `wobble` of the shape extent): no two demonstrations of a gesture are the same path;
//! * a speed profile `phi(t) = t + a sin(2 pi t) / (2 pi)`, `|a| <= speed_warp < 1`
//!   (monotone), and a number of points `n = n_class * u`, `u` in `[0.6, 1.6]`, clamped to
//!   `[min_points, max_points]`;
//! * a uniform scale in `scale_range`, a rotation by up to `max_rotation_deg` about a
//!   uniformly random axis, and a translation in a 0.5 m box.
//!
//! Paused classes follow a base shape but stop at a class-specific fraction of the path
//! for a class-specific share of the samples while "recording" continues: the paused
//! point is repeated exactly.

use super::shapes::{N_BASE_SHAPES, base_shape};
use crate::error::{ClassifyError, Result};
use crate::path::Path;
use nalgebra::{Rotation3, Unit, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// Base classes that get a paused variant (classes 32..40 of the 40-class set).
pub const PAUSED_BASES: [usize; 8] = [0, 3, 6, 11, 17, 21, 25, 30];

/// Parameters of the generator; [`Default`] gives the set used in docs/classify.md.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DatasetConfig {
    /// Seed of the ChaCha8 stream.
    pub seed: u64,
    /// Samples per class (5 in the thesis).
    pub samples_per_class: usize,
    /// Fewest points of a sample (62 in the thesis).
    pub min_points: usize,
    /// Most points of a sample (564 in the thesis).
    pub max_points: usize,
    /// Largest rotation of a sample, degrees.
    pub max_rotation_deg: f64,
    /// Range of the uniform scale factor.
    pub scale_range: (f64, f64),
    /// Speed-profile amplitude `a`, `< 1`.
    pub speed_warp: f64,
    /// Wobble amplitude relative to the shape extent.
    pub wobble: f64,
    /// Metres per shape unit (shapes span about 2 units).
    pub size_m: f64,
}

impl Default for DatasetConfig {
    fn default() -> Self {
        Self {
            seed: 2012,
            samples_per_class: 5,
            min_points: 62,
            max_points: 564,
            max_rotation_deg: 30.0,
            scale_range: (0.7, 1.4),
            speed_warp: 0.6,
            wobble: 0.03,
            size_m: 0.2,
        }
    }
}

/// A labelled set of paths.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    /// The paths, `samples_per_class` consecutive ones per class.
    pub paths: Vec<Path>,
    /// Class of every path.
    pub labels: Vec<usize>,
    /// Number of classes.
    pub n_classes: usize,
}

struct Sampler {
    rng: ChaCha8Rng,
    cfg: DatasetConfig,
}

impl Sampler {
    fn new(cfg: DatasetConfig, stream: u64) -> Result<Self> {
        let bad = |name, value, expected| Err(ClassifyError::InvalidParameter { name, value, expected });
        if cfg.samples_per_class == 0 {
            return bad("samples_per_class", 0.0, "at least 1");
        }
        if cfg.min_points < 3 || cfg.max_points < cfg.min_points {
            return bad("min_points", cfg.min_points as f64, "3 <= min_points <= max_points");
        }
        if !(0.0..1.0).contains(&cfg.speed_warp) {
            return bad("speed_warp", cfg.speed_warp, "a value in [0, 1)");
        }
        if !(cfg.scale_range.0 > 0.0 && cfg.scale_range.1 >= cfg.scale_range.0) {
            return bad("scale_range", cfg.scale_range.0, "0 < low <= high");
        }
        let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
        rng.set_stream(stream);
        Ok(Self { rng, cfg })
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.rng.random::<f64>()
    }

    /// Standard normal by Box-Muller.
    fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.rng.random::<f64>();
        let u2 = self.rng.random::<f64>();
        (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
    }

    fn class_points(&mut self) -> f64 {
        self.uniform(100.0, 350.0)
    }

    /// One sample of base shape `class`; `pause = Some((at, share))` stops the motion at
    /// path parameter `at` for `share` of the samples.
    fn sample(&mut self, class: usize, n_class: f64, pause: Option<(f64, f64)>) -> Vec<f64> {
        let cfg = self.cfg;
        let n = ((n_class * self.uniform(0.6, 1.6)).round() as usize).clamp(cfg.min_points, cfg.max_points);
        let warp = self.uniform(-cfg.speed_warp, cfg.speed_warp);
        let wob: Vec<[f64; 3]> =
            (0..6).map(|_| [self.uniform(-1.0, 1.0) * cfg.wobble * 2.0, self.uniform(1.0, 2.5), self.uniform(0.0, TAU)]).collect();
        let scale = cfg.size_m * self.uniform(cfg.scale_range.0, cfg.scale_range.1);
        let axis = Vector3::new(self.normal(), self.normal(), self.normal());
        let angle = self.uniform(0.0, cfg.max_rotation_deg.to_radians());
        let rot = Unit::try_new(axis, 1e-12).map(|a| Rotation3::from_axis_angle(&a, angle)).unwrap_or_else(Rotation3::identity);
        let shift = Vector3::new(self.uniform(-0.25, 0.25), self.uniform(-0.25, 0.25), 2.0 + self.uniform(-0.25, 0.25));

        let (n_pause, pause_at) = match pause {
            Some((at, share)) => (((n as f64) * share).round() as usize, at + self.uniform(-0.03, 0.03)),
            None => (0, 0.0),
        };
        let n_move = n - n_pause;
        let point = |t: f64| -> [f64; 3] {
            let s = t + warp * (TAU * t).sin() / TAU;
            let mut p = base_shape(class, s);
            for (k, c) in p.iter_mut().enumerate() {
                for w in &wob[2 * k..2 * k + 2] {
                    *c += w[0] * (TAU * w[1] * s + w[2]).sin();
                }
            }
            let v = rot * Vector3::new(p[0], p[1], p[2]) * scale + shift;
            [v.x, v.y, v.z]
        };
        let mut data = Vec::with_capacity(3 * n);
        let mut paused = n_pause == 0;
        for k in 0..n_move {
            let t = k as f64 / (n_move - 1) as f64;
            if !paused && t >= pause_at {
                let p = data[data.len() - 3..].to_vec();
                (0..n_pause).for_each(|_| data.extend_from_slice(&p));
                paused = true;
            }
            data.extend_from_slice(&point(t));
        }
        data
    }
}

fn collect(paths: Vec<Vec<f64>>, dim: usize, per_class: usize, n_classes: usize) -> Result<Dataset> {
    let labels = (0..paths.len()).map(|i| i / per_class).collect();
    let paths = paths.into_iter().map(|p| Path::new(p, dim)).collect::<Result<_>>()?;
    Ok(Dataset { paths, labels, n_classes })
}

impl Dataset {
    /// Experiment 1 (Table 3.6): 32 base classes of 3D paths.
    pub fn base_3d(cfg: DatasetConfig) -> Result<Self> {
        let mut s = Sampler::new(cfg, 1)?;
        let mut paths = Vec::new();
        for class in 0..N_BASE_SHAPES {
            let n_class = s.class_points();
            for _ in 0..cfg.samples_per_class {
                paths.push(s.sample(class, n_class, None));
            }
        }
        collect(paths, 3, cfg.samples_per_class, N_BASE_SHAPES)
    }

    /// Experiment 2 (Table 3.7): the 32 base classes plus 8 classes that follow
    /// [`PAUSED_BASES`] but pause part-way (40 classes).
    pub fn with_pauses(cfg: DatasetConfig) -> Result<Self> {
        let base = Self::base_3d(cfg)?;
        let mut s = Sampler::new(cfg, 2)?;
        let mut paths: Vec<Vec<f64>> = base.paths.iter().map(|p| p.as_slice().to_vec()).collect();
        for &class in &PAUSED_BASES {
            let n_class = s.class_points();
            let at = s.uniform(0.3, 0.7);
            let share = s.uniform(0.25, 0.4);
            for _ in 0..cfg.samples_per_class {
                paths.push(s.sample(class, n_class, Some((at, share))));
            }
        }
        collect(paths, 3, cfg.samples_per_class, N_BASE_SHAPES + PAUSED_BASES.len())
    }

    /// Experiment 3 (Table 3.8): 32 classes of 6D paths; class `c` concatenates a sample
    /// of base class `c` with one of base class `(c + 7) mod 32`, the second resampled
    /// (linear interpolation over the index) to the length of the first.
    pub fn six_d(cfg: DatasetConfig) -> Result<Self> {
        let mut s = Sampler::new(cfg, 3)?;
        let n_class: Vec<f64> = (0..N_BASE_SHAPES).map(|_| s.class_points()).collect();
        let mut paths = Vec::new();
        for class in 0..N_BASE_SHAPES {
            let partner = (class + 7) % N_BASE_SHAPES;
            for _ in 0..cfg.samples_per_class {
                let first = s.sample(class, n_class[class], None);
                let second = s.sample(partner, n_class[partner], None);
                let (n1, n2) = (first.len() / 3, second.len() / 3);
                let mut data = Vec::with_capacity(6 * n1);
                for k in 0..n1 {
                    let x = k as f64 * (n2 - 1) as f64 / (n1 - 1) as f64;
                    let (i, u) = ((x.floor() as usize).min(n2 - 2), x - (x.floor() as usize).min(n2 - 2) as f64);
                    data.extend_from_slice(&first[3 * k..3 * k + 3]);
                    (0..3).for_each(|c| data.push((1.0 - u) * second[3 * i + c] + u * second[3 * (i + 1) + c]));
                }
                paths.push(data);
            }
        }
        collect(paths, 6, cfg.samples_per_class, N_BASE_SHAPES)
    }

    /// Experiment 4 (Table 3.9): the 32 base classes with independent Gaussian noise of
    /// standard deviation `sigma_m` (metres) on every coordinate.
    pub fn noisy(cfg: DatasetConfig, sigma_m: f64) -> Result<Self> {
        if !(sigma_m >= 0.0 && sigma_m.is_finite()) {
            return Err(ClassifyError::InvalidParameter { name: "sigma_m", value: sigma_m, expected: "a finite value >= 0" });
        }
        let mut set = Self::base_3d(cfg)?;
        let mut s = Sampler::new(cfg, 4)?;
        for p in &mut set.paths {
            let data = p.as_slice().iter().map(|x| x + sigma_m * s.normal()).collect();
            *p = Path::new(data, 3)?;
        }
        Ok(set)
    }

    /// Number of paths.
    pub fn len(&self) -> usize {
        self.paths.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.paths.is_empty()
    }
}
