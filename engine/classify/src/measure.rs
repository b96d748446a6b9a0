//! One calling convention for every dissimilarity, so the evaluation harness (and later
//! the Python bindings) can treat the curvature tree and the baselines alike:
//! `prepare` runs once per trajectory, `distance` once per pair and allocates nothing.

use crate::baselines::{Scratch, center_and_scale, discrete_frechet, dtw, lcss_distance};
use crate::curvature_tree::{CurvatureTree, TreeConfig};
use crate::error::Result;
use crate::path::{Path, PathView};
use crate::similarity::similarity;

/// A trajectory dissimilarity: smaller is more similar.
pub trait Measure {
    /// What is computed once per trajectory (a curvature tree, a normalized copy).
    type Prepared;

    /// A short label for tables, e.g. `"DTW (w = 0.1)"`.
    fn label(&self) -> String;

    /// Precomputes the per-trajectory representation.
    fn prepare(&self, path: PathView<'_>) -> Result<Self::Prepared>;

    /// The dissimilarity of `a` to `b`.
    fn distance(&self, a: &Self::Prepared, b: &Self::Prepared, scratch: &mut Scratch) -> Result<f64>;
}

/// `l_f` of Sec. 3.8 on trees built with `config`, compared down to `depth`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvatureTreeMeasure {
    /// How the trees are built (`max_depth >= depth`).
    pub config: TreeConfig,
    /// Depth down to which trees are compared.
    pub depth: usize,
}

impl Measure for CurvatureTreeMeasure {
    type Prepared = CurvatureTree;

    fn label(&self) -> String {
        format!("curvature tree ({:?}, d = {})", self.config.method, self.depth)
    }

    fn prepare(&self, path: PathView<'_>) -> Result<CurvatureTree> {
        CurvatureTree::build(path, self.config)
    }

    fn distance(&self, a: &CurvatureTree, b: &CurvatureTree, _: &mut Scratch) -> Result<f64> {
        similarity(a, b, self.depth)
    }
}

/// Windowed DTW ([`dtw`]) on centred, RMS-scaled paths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtwMeasure {
    /// Band half-width as a fraction of the longer path.
    pub window: f64,
}

impl Measure for DtwMeasure {
    type Prepared = Path;

    fn label(&self) -> String {
        format!("DTW (window {})", self.window)
    }

    fn prepare(&self, path: PathView<'_>) -> Result<Path> {
        center_and_scale(path)
    }

    fn distance(&self, a: &Path, b: &Path, scratch: &mut Scratch) -> Result<f64> {
        dtw(a.view(), b.view(), self.window, scratch)
    }
}

/// LCSS ([`lcss_distance`]) on centred, RMS-scaled paths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LcssMeasure {
    /// Matching threshold per coordinate, in RMS radii.
    pub epsilon: f64,
    /// Time window as a fraction of the longer path.
    pub time_window: f64,
}

impl Measure for LcssMeasure {
    type Prepared = Path;

    fn label(&self) -> String {
        format!("LCSS (eps {}, delta {})", self.epsilon, self.time_window)
    }

    fn prepare(&self, path: PathView<'_>) -> Result<Path> {
        center_and_scale(path)
    }

    fn distance(&self, a: &Path, b: &Path, scratch: &mut Scratch) -> Result<f64> {
        lcss_distance(a.view(), b.view(), self.epsilon, self.time_window, scratch)
    }
}

/// Discrete Fréchet ([`discrete_frechet`]) on centred, RMS-scaled paths.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FrechetMeasure;

impl Measure for FrechetMeasure {
    type Prepared = Path;

    fn label(&self) -> String {
        "discrete Frechet".to_string()
    }

    fn prepare(&self, path: PathView<'_>) -> Result<Path> {
        center_and_scale(path)
    }

    fn distance(&self, a: &Path, b: &Path, scratch: &mut Scratch) -> Result<f64> {
        discrete_frechet(a.view(), b.view(), scratch)
    }
}
