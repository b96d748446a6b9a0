//! Extra basis points for the subspaces `S_q`, `q >= 3`, of (3.39).
//!
//! A node supplies `p_{s1}` and `p_{s2}` (its segment's ends), which span `S_2`. In `d`
//! dimensions the subspaces `S_2, ..., S_d` have dimension `1, ..., d - 1`, so `d - 2`
//! further points `p_{s3}, ..., p_{sd}` are needed. The thesis names two methods:
//!
//! * [`BasisMethod::Parent`]: walk the shape tree towards its root; each ancestor offers its
//!   `start`, `split` and `end` points in that order.
//! * [`BasisMethod::Neighbor`]: walk the nodes of the same depth outwards, nearest first and
//!   left before right at equal distance; each offers its `split`, `start` and `end`.
//!
//! Reading implemented for what the text leaves open: a candidate is skipped when it is
//! one of the node's own `start`, `split` or `end` or was already taken. When a method runs
//! out of candidates (always at the root, which has neither ancestors nor neighbours, so
//! both methods agree at depth 1), the split points of the node's own descendants are
//! taken breadth first. When those run out too, the missing basis vector is the zero
//! vector: it leaves the subspace as it was and makes the basis singular (`1/kappa = 0`),
//! which is the same result that coincident points give.

use crate::shape_tree::ShapeTree;
use serde::{Deserialize, Serialize};

/// How the extra basis points of (3.39) are chosen for subspaces of dimension >= 2.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BasisMethod {
    /// Points of the ancestors, towards the root.
    Parent,
    /// Points of the adjacent nodes of the same depth.
    Neighbor,
}

impl BasisMethod {
    /// Both methods, in the order the thesis tables list them.
    pub const ALL: [BasisMethod; 2] = [BasisMethod::Parent, BasisMethod::Neighbor];
}

/// Appends up to `needed` extra basis point indices for node `idx` to `out` (which is
/// cleared first). Fewer than `needed` are returned only when the tree has no more points.
pub(crate) fn extra_points(tree: &ShapeTree, idx: usize, method: BasisMethod, needed: usize, out: &mut Vec<usize>) {
    out.clear();
    if needed == 0 {
        return;
    }
    let nodes = tree.nodes();
    let node = nodes[idx];
    let offer = |k: usize, out: &mut Vec<usize>| -> bool {
        if out.len() < needed && k != node.start && k != node.split && k != node.end && !out.contains(&k) {
            out.push(k);
        }
        out.len() == needed
    };
    match method {
        BasisMethod::Parent => {
            let mut cur = node.parent;
            while let Some(a) = cur {
                let anc = nodes[a];
                for k in [anc.start, anc.split, anc.end] {
                    if offer(k, out) {
                        return;
                    }
                }
                cur = anc.parent;
            }
        }
        BasisMethod::Neighbor => {
            let level = tree.level_range(node.depth);
            let pos = idx - level.start;
            let len = level.len();
            for dist in 1..len {
                let left = pos.checked_sub(dist).map(|p| level.start + p);
                let right = (pos + dist < len).then(|| level.start + pos + dist);
                for nb in [left, right].into_iter().flatten() {
                    let nb = nodes[nb];
                    for k in [nb.split, nb.start, nb.end] {
                        if offer(k, out) {
                            return;
                        }
                    }
                }
            }
        }
    }
    // Fallback: descendants' split points, breadth first.
    let mut frontier = vec![idx];
    while !frontier.is_empty() {
        let mut next = Vec::new();
        for &f in &frontier {
            for c in nodes[f].children.into_iter().flatten() {
                if offer(nodes[c].split, out) {
                    return;
                }
                next.push(c);
            }
        }
        frontier = next;
    }
}
