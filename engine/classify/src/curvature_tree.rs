//! The curvature tree `C` (Sec. 3.8): one node per shape-tree node up to the maximum
//! depth, holding the Alg. 7 mid position `r_m` and the normalized values of
//! [`crate::subspace`]. Built once per trajectory and stored (serde), so that a comparison
//! ([`crate::similarity`]) only walks two flat arrays.

use crate::basis::{BasisMethod, extra_points};
use crate::error::{ClassifyError, Result};
use crate::path::PathView;
use crate::shape_tree::ShapeTree;
use crate::subspace::{feature_len, node_features};
use serde::{Deserialize, Serialize};

/// The deepest tree that can be asked for (`2^20` nodes would be needed to fill it).
pub const MAX_DEPTH: usize = 20;

/// How a curvature tree is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct TreeConfig {
    /// Deepest level stored, `1..=MAX_DEPTH`; comparisons may use any depth up to it.
    pub max_depth: usize,
    /// How the extra basis points of (3.39) are chosen.
    pub method: BasisMethod,
}

impl TreeConfig {
    /// `max_depth` levels with the given basis method.
    pub fn new(max_depth: usize, method: BasisMethod) -> Self {
        Self { max_depth, method }
    }
}

/// The stored curvature tree of one path.
///
/// Levels are stored breadth first; level `d` holds nodes `level_offsets[d-1] ..
/// level_offsets[d]`, sorted by `r_m`. Node `i` owns
/// `features[i * stride .. (i + 1) * stride]` with `stride = 3 dim - 2`.
///
/// Deserialization checks that the stored arrays are consistent (see
/// [`ClassifyError::CorruptTree`]), so a damaged file cannot make a comparison panic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "crate::tree_data::TreeData", into = "crate::tree_data::TreeData")]
pub struct CurvatureTree {
    pub(crate) dim: usize,
    pub(crate) n_points: usize,
    pub(crate) config: TreeConfig,
    pub(crate) level_offsets: Vec<usize>,
    pub(crate) r_mid: Vec<f64>,
    pub(crate) features: Vec<f64>,
    /// `(start, split, end)` point indices of every node, for inspection and plots.
    pub(crate) segments: Vec<[usize; 3]>,
}

impl CurvatureTree {
    /// Builds the shape tree of `path` and the curvature values of its nodes.
    ///
    /// Rules for short paths: the path needs at least 3 points (else
    /// [`ClassifyError::TooFewPoints`]); a level exists only where segments still hold 3
    /// points, so a path with fewer than `2^max_depth + 1` points may store fewer levels
    /// than `max_depth` (see [`Self::levels`]). Needs `dim >= 2` (a 1D path has no
    /// subspace to project on) and a path whose points do not all coincide
    /// ([`ClassifyError::ZeroExtent`]). Repeated points elsewhere are allowed.
    pub fn build(path: PathView<'_>, config: TreeConfig) -> Result<Self> {
        let d = path.dim();
        if d < 2 {
            return Err(ClassifyError::DimensionTooSmall { dim: d, min: 2 });
        }
        if config.max_depth == 0 || config.max_depth > MAX_DEPTH {
            return Err(ClassifyError::InvalidDepth { depth: config.max_depth, max: MAX_DEPTH });
        }
        let n = path.n_points();
        if n < 3 {
            return Err(ClassifyError::TooFewPoints { n_points: n, needed: 3 });
        }
        let first = path.point(0);
        if (1..n).all(|k| path.point(k) == first) {
            return Err(ClassifyError::ZeroExtent { n_points: n });
        }
        // Extra levels give the descendant fallback of `basis` its points.
        let shape = ShapeTree::build(path, config.max_depth + d.saturating_sub(2))?;
        let levels = shape.levels().min(config.max_depth);
        let n_nodes = shape.level_range(levels).end;
        let stride = feature_len(d);
        let mut features = vec![0.0; n_nodes * stride];
        let mut extra_idx = Vec::with_capacity(d);
        let data = path.as_slice();
        for (i, node) in shape.nodes()[..n_nodes].iter().enumerate() {
            extra_points(&shape, i, config.method, d - 2, &mut extra_idx);
            let extra: Vec<Option<&[f64]>> = (0..d - 2).map(|k| extra_idx.get(k).map(|&p| path.point(p))).collect();
            node_features(
                d,
                &data[node.start * d..(node.end + 1) * d],
                path.point(node.split),
                &extra,
                &mut features[i * stride..(i + 1) * stride],
            );
        }
        let level_offsets = (0..=levels).map(|l| if l == 0 { 0 } else { shape.level_range(l).end }).collect();
        Ok(Self {
            dim: d,
            n_points: n,
            config,
            level_offsets,
            r_mid: shape.nodes()[..n_nodes].iter().map(|s| s.r[1]).collect(),
            features,
            segments: shape.nodes()[..n_nodes].iter().map(|s| [s.start, s.split, s.end]).collect(),
        })
    }

    /// Dimension of the path the tree was built from.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of points of the path the tree was built from.
    pub fn n_points(&self) -> usize {
        self.n_points
    }

    /// The configuration the tree was built with.
    pub fn config(&self) -> TreeConfig {
        self.config
    }

    /// Number of stored levels, at most `config().max_depth`.
    pub fn levels(&self) -> usize {
        self.level_offsets.len() - 1
    }

    /// Total number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.r_mid.len()
    }

    /// Values stored per node, `3 dim - 2`.
    pub fn stride(&self) -> usize {
        feature_len(self.dim)
    }

    /// Node index range of level `depth` (1-based); empty past the deepest level.
    pub fn level_range(&self, depth: usize) -> std::ops::Range<usize> {
        if depth == 0 || depth > self.levels() {
            return 0..0;
        }
        self.level_offsets[depth - 1]..self.level_offsets[depth]
    }

    /// Alg. 7 mid position `r_m` of every node.
    pub fn r_mid(&self) -> &[f64] {
        &self.r_mid
    }

    /// The normalized values of node `i`:
    /// `[l'_2 .. l'_d, kappa'_2 .. kappa'_d, lambda'_1 .. lambda'_d]`.
    pub fn node_features(&self, i: usize) -> &[f64] {
        let s = self.stride();
        &self.features[i * s..(i + 1) * s]
    }

    /// `(start, split, end)` point indices of node `i`.
    pub fn segment(&self, i: usize) -> [usize; 3] {
        self.segments[i]
    }
}
