//! The shape tree: the binary tree of path segments produced by repeated splitting
//! (Sec. 3.8, "Splitting process", Fig. 3.10), with the node positions of Alg. 7.
//!
//! A node is a segment `[start, end]` of at least three points together with its
//! splitting point `split` from (3.38); its two sub-segments `[start, split]` and
//! `[split, end]` become its children when they still hold at least three points
//! (a two-point segment `(p_{j-1}, p_j)` is the limiting case of the text and cannot be
//! split). The root, the whole path, has depth 1. A node therefore has 0, 1 or 2 children,
//! which is why Alg. 7 has a one-child case.
//!
//! Node position (Alg. 7): the root gets `r = {r_s, r_m, r_e} = {0, 0.5, 1}`; with two
//! children, `c1 = {r_s, (r_s + r_m)/2, r_m}` and `c2 = {r_m, (r_m + r_e)/2, r_e}` of the
//! parent; a single child inherits the parent's `{r_s, r_m, r_e}` unchanged. Nodes are
//! stored breadth first, each depth level in chronological order, so `r_m` is sorted
//! within a level.

use crate::error::{ClassifyError, Result};
use crate::path::PathView;
use crate::split::{SplitScratch, best_split};
use serde::{Deserialize, Serialize};

/// One node of the shape tree: a segment and its splitting point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ShapeNode {
    /// Index of the first point `p_{s1}` of the segment.
    pub start: usize,
    /// Index of the splitting point `p_s` (3.38), `start < split < end`.
    pub split: usize,
    /// Index of the last point `p_{s2}` of the segment.
    pub end: usize,
    /// Depth, 1 for the root.
    pub depth: usize,
    /// Index of the parent node in [`ShapeTree::nodes`], `None` for the root.
    pub parent: Option<usize>,
    /// Indices of the chronologically first and second child, where they exist.
    pub children: [Option<usize>; 2],
    /// Alg. 7 position `{r_s, r_m, r_e}` in `[0, 1]`.
    pub r: [f64; 3],
}

/// The shape tree of one path, breadth first, up to a maximum depth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShapeTree {
    nodes: Vec<ShapeNode>,
    /// Level `d` (1-based) is `nodes[level_offsets[d - 1]..level_offsets[d]]`.
    level_offsets: Vec<usize>,
}

impl ShapeTree {
    /// Splits `path` down to `max_depth` levels (fewer where segments run out of points).
    ///
    /// Needs at least 3 points (one split) and `max_depth >= 1`.
    pub fn build(path: PathView<'_>, max_depth: usize) -> Result<Self> {
        let n = path.n_points();
        if n < 3 {
            return Err(ClassifyError::TooFewPoints { n_points: n, needed: 3 });
        }
        if max_depth == 0 {
            return Err(ClassifyError::InvalidParameter { name: "max_depth", value: 0.0, expected: "at least 1" });
        }
        let mut scratch = SplitScratch::default();
        let mut nodes = vec![ShapeNode {
            start: 0,
            split: best_split(path, 0, n - 1, &mut scratch),
            end: n - 1,
            depth: 1,
            parent: None,
            children: [None, None],
            r: [0.0, 0.5, 1.0],
        }];
        let mut level_offsets = vec![0, 1];
        for depth in 2..=max_depth {
            let (lo, hi) = (level_offsets[depth - 2], level_offsets[depth - 1]);
            for p in lo..hi {
                let parent = nodes[p];
                let segments = [(parent.start, parent.split), (parent.split, parent.end)];
                let splittable: Vec<bool> = segments.iter().map(|(a, b)| b - a >= 2).collect();
                let both = splittable[0] && splittable[1];
                for (slot, &(a, b)) in segments.iter().enumerate() {
                    if !splittable[slot] {
                        continue;
                    }
                    let [rs, rm, re] = parent.r;
                    let r = match (both, slot) {
                        (false, _) => parent.r,
                        (true, 0) => [rs, 0.5 * (rs + rm), rm],
                        (true, _) => [rm, 0.5 * (rm + re), re],
                    };
                    let idx = nodes.len();
                    nodes.push(ShapeNode {
                        start: a,
                        split: best_split(path, a, b, &mut scratch),
                        end: b,
                        depth,
                        parent: Some(p),
                        children: [None, None],
                        r,
                    });
                    nodes[p].children[slot] = Some(idx);
                }
            }
            if nodes.len() == hi {
                break;
            }
            level_offsets.push(nodes.len());
        }
        Ok(Self { nodes, level_offsets })
    }

    /// All nodes, breadth first.
    pub fn nodes(&self) -> &[ShapeNode] {
        &self.nodes
    }

    /// Number of non-empty levels (the deepest depth present).
    pub fn levels(&self) -> usize {
        self.level_offsets.len() - 1
    }

    /// Index range into [`Self::nodes`] of the nodes at `depth` (1-based); empty past the
    /// deepest level.
    pub fn level_range(&self, depth: usize) -> std::ops::Range<usize> {
        if depth == 0 || depth > self.levels() {
            return 0..0;
        }
        self.level_offsets[depth - 1]..self.level_offsets[depth]
    }
}
