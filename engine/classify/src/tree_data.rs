//! The serialized form of [`CurvatureTree`] and the consistency check applied when one is
//! read back: the comparison indexes the arrays without bounds checks on their relations,
//! so a damaged or hand-edited file must be rejected here, not panic there.

use crate::curvature_tree::{CurvatureTree, MAX_DEPTH, TreeConfig};
use crate::error::ClassifyError;
use crate::subspace::feature_len;
use serde::{Deserialize, Serialize};

/// Field-for-field mirror of [`CurvatureTree`] for serde.
#[derive(Serialize, Deserialize)]
pub(crate) struct TreeData {
    dim: usize,
    n_points: usize,
    config: TreeConfig,
    level_offsets: Vec<usize>,
    r_mid: Vec<f64>,
    features: Vec<f64>,
    segments: Vec<[usize; 3]>,
}

impl From<CurvatureTree> for TreeData {
    fn from(t: CurvatureTree) -> Self {
        Self {
            dim: t.dim,
            n_points: t.n_points,
            config: t.config,
            level_offsets: t.level_offsets,
            r_mid: t.r_mid,
            features: t.features,
            segments: t.segments,
        }
    }
}

impl TryFrom<TreeData> for CurvatureTree {
    type Error = ClassifyError;

    fn try_from(t: TreeData) -> Result<Self, ClassifyError> {
        let corrupt = |reason| Err(ClassifyError::CorruptTree { reason });
        if t.dim < 2 {
            return corrupt("dimension below 2");
        }
        if t.config.max_depth == 0 || t.config.max_depth > MAX_DEPTH {
            return corrupt("max_depth outside 1..=20");
        }
        let n_nodes = t.r_mid.len();
        let levels = t.level_offsets.len().saturating_sub(1);
        if t.level_offsets.first() != Some(&0) || t.level_offsets.last() != Some(&n_nodes) {
            return corrupt("level offsets do not start at 0 and end at the node count");
        }
        if levels == 0 || levels > t.config.max_depth {
            return corrupt("level count outside 1..=max_depth");
        }
        if t.level_offsets.windows(2).any(|w| w[1] <= w[0]) {
            return corrupt("empty or reversed level");
        }
        if t.features.len() != n_nodes * feature_len(t.dim) || t.segments.len() != n_nodes {
            return corrupt("feature or segment count does not match the node count");
        }
        if t.features.iter().chain(&t.r_mid).any(|v| !(0.0..=1.0).contains(v)) {
            return corrupt("stored value outside [0, 1] or not finite");
        }
        for w in t.level_offsets.windows(2) {
            if t.r_mid[w[0]..w[1]].windows(2).any(|r| r[1] < r[0]) {
                return corrupt("node positions not sorted within a level");
            }
        }
        if t.segments.iter().any(|&[s, m, e]| !(s < m && m < e && e < t.n_points)) {
            return corrupt("segment indices not start < split < end < n_points");
        }
        Ok(CurvatureTree {
            dim: t.dim,
            n_points: t.n_points,
            config: t.config,
            level_offsets: t.level_offsets,
            r_mid: t.r_mid,
            features: t.features,
            segments: t.segments,
        })
    }
}
