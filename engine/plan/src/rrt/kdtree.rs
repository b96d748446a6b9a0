//! An incremental kd-tree for the planners' nearest-neighbour queries ("task space nearest
//! neighbors", Sec. 2.9.3): points in `R^3`, insert-only, robust to the insertion order.
//!
//! One tree of buckets: entries live inline in leaves of at most [`LEAF_MAX`] entries (two
//! flat arrays, splits and leaves, no allocation per node); a full leaf is split at the
//! median of its widest axis. RRT trees grow along the reference, so points
//! arrive nearly sorted, which would grow such a tree into a list; the tree is kept
//! weight-balanced instead, as a scapegoat tree (Galperin and Rivest; Overmars' partial
//! rebuilding): after an insertion, the highest subtree on the insertion path whose larger
//! child holds more than [`ALPHA`] of its entries is rebuilt into a median-split tree.
//! Inserting costs `O(log N)` amortized, a query one root-to-leaf descent plus the cells its
//! ball meets: `O(log N)` for the RRT* queries (a Bentley-Saxe forest, the previous design,
//! searched `log N` trees: `O(log^2 N)`; measured in the biased Laplacian-RRT* of Fig. 2.19, a
//! Nearest visits ~100 entries instead of ~320 and a one-node Near query ~13 instead of ~61,
//! flat in the tree size, see `docs/planning.md`).
//! Entries are never removed: a caller whose key changed inserts it again with a new `stamp`
//! and rejects stale entries in the query's `accept` filter.
//!
//! Queries allocate nothing (the radius query appends to a caller-owned `Vec`).

/// Dimension of the keys: 3D positions, 2D ones with `z = 0` (the planners keep one tree per
/// sampling index instead of an index coordinate).
pub const K: usize = 3;

/// A leaf holding more entries than this is split.
const LEAF_MAX: usize = 16;
/// Leaves of a rebuilt subtree hold at most this many entries (room to grow before a split).
const LEAF_BUILD: usize = 8;
/// Weight balance: a subtree whose larger child holds more than `ALPHA` of its entries is
/// rebuilt (subtrees of at most `2 LEAF_MAX` entries are left alone).
const ALPHA: f64 = 0.72;

/// One stored key with its payload.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    /// The key.
    pub key: [f64; K],
    /// The caller's id (a tree node).
    pub item: u32,
    /// The caller's version of the key (stale entries are rejected in `accept`).
    pub stamp: u32,
}

/// A split: keys `< split` on `axis` go left, `>= split` right (the left side may hold keys
/// equal to `split`).
#[derive(Debug, Clone, Copy)]
struct Split {
    split: f64,
    /// [`Child`] ids.
    children: [u32; 2],
    /// Entries under each child.
    sizes: [u32; 2],
    axis: u32,
}

/// A bucket of entries stored inline (no pointer to chase, no allocation per leaf).
#[derive(Debug, Clone, Copy)]
struct Leaf {
    len: u32,
    entries: [Entry; LEAF_MAX + 1],
}

impl Leaf {
    const EMPTY: Entry = Entry { key: [0.0; K], item: 0, stamp: 0 };

    fn of(e: &[Entry]) -> Self {
        let mut leaf = Self { len: e.len() as u32, entries: [Self::EMPTY; LEAF_MAX + 1] };
        leaf.entries[..e.len()].copy_from_slice(e);
        leaf
    }

    fn entries(&self) -> &[Entry] {
        &self.entries[..self.len as usize]
    }
}

/// A child id: a leaf (`LEAF_BIT` set) or a split, indexing its array.
type Child = u32;
const LEAF_BIT: u32 = 1 << 31;

/// The tree.
#[derive(Debug, Clone)]
pub struct KdTree {
    splits: Vec<Split>,
    leaves: Vec<Leaf>,
    /// Slots freed by rebuilds, reused first.
    free_splits: Vec<u32>,
    free_leaves: Vec<u32>,
    root: Child,
    len: usize,
    /// Bounding box of every key (the root cell of the incremental cell distance).
    lo: [f64; K],
    hi: [f64; K],
    /// Scratch of insert and rebuild.
    path: Vec<Child>,
    gather: Vec<Entry>,
    stack: Vec<Child>,
}

impl Default for KdTree {
    fn default() -> Self {
        Self::new()
    }
}

#[inline]
fn dist2(a: &[f64; K], b: &[f64; K]) -> f64 {
    let mut s = 0.0;
    for k in 0..K {
        let d = a[k] - b[k];
        s += d * d;
    }
    s
}

/// The axis of largest spread of `e`.
fn widest_axis(e: &[Entry]) -> usize {
    let (mut axis, mut spread) = (0, -1.0);
    for k in 0..K {
        let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in e {
            a = a.min(x.key[k]);
            b = b.max(x.key[k]);
        }
        if b - a > spread {
            spread = b - a;
            axis = k;
        }
    }
    axis
}

impl KdTree {
    /// An empty tree.
    pub fn new() -> Self {
        Self {
            splits: Vec::new(),
            leaves: vec![Leaf::of(&[])],
            free_splits: Vec::new(),
            free_leaves: Vec::new(),
            root: LEAF_BIT,
            len: 0,
            lo: [f64::INFINITY; K],
            hi: [f64::NEG_INFINITY; K],
            path: Vec::new(),
            gather: Vec::new(),
            stack: Vec::new(),
        }
    }

    /// Number of stored entries (stale ones included).
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn add_leaf(&mut self, e: &[Entry]) -> Child {
        let leaf = Leaf::of(e);
        let id = match self.free_leaves.pop() {
            Some(id) => {
                self.leaves[id as usize] = leaf;
                id
            }
            None => {
                self.leaves.push(leaf);
                (self.leaves.len() - 1) as u32
            }
        };
        id | LEAF_BIT
    }

    fn add_split(&mut self, split: Split) -> Child {
        match self.free_splits.pop() {
            Some(id) => {
                self.splits[id as usize] = split;
                id
            }
            None => {
                self.splits.push(split);
                (self.splits.len() - 1) as u32
            }
        }
    }

    /// Inserts an entry.
    pub fn insert(&mut self, key: [f64; K], item: u32, stamp: u32) {
        for ((lo, hi), &x) in self.lo.iter_mut().zip(&mut self.hi).zip(&key) {
            *lo = lo.min(x);
            *hi = hi.max(x);
        }
        self.len += 1;
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        // The scapegoat: the highest split on the path left unbalanced by this entry.
        let mut scapegoat = None;
        let mut id = self.root;
        while id & LEAF_BIT == 0 {
            path.push(id);
            let s = &mut self.splits[id as usize];
            let side = usize::from(key[s.axis as usize] >= s.split);
            s.sizes[side] += 1;
            let total = s.sizes[0] + s.sizes[1];
            if scapegoat.is_none() && total as usize > 2 * LEAF_MAX && f64::from(s.sizes[side]) > ALPHA * f64::from(total) {
                scapegoat = Some(path.len() - 1);
            }
            id = s.children[side];
        }
        path.push(id);
        let leaf = &mut self.leaves[(id & !LEAF_BIT) as usize];
        leaf.entries[leaf.len as usize] = Entry { key, item, stamp };
        leaf.len += 1;
        let full = leaf.len as usize > LEAF_MAX;
        let target = scapegoat.or_else(|| full.then(|| path.len() - 1));
        if let Some(k) = target {
            let above = k.checked_sub(1).map(|p| path[p]);
            self.rebuild(path[k], above);
        }
        self.path = path;
    }

    /// Rebuilds the subtree `id` (child of the split `parent`, or the root) into a
    /// median-split tree.
    fn rebuild(&mut self, id: Child, parent: Option<Child>) {
        let mut gather = std::mem::take(&mut self.gather);
        let mut stack = std::mem::take(&mut self.stack);
        gather.clear();
        stack.clear();
        stack.push(id);
        while let Some(n) = stack.pop() {
            if n & LEAF_BIT != 0 {
                let slot = n & !LEAF_BIT;
                gather.extend_from_slice(self.leaves[slot as usize].entries());
                self.free_leaves.push(slot);
            } else {
                stack.extend(self.splits[n as usize].children);
                self.free_splits.push(n);
            }
        }
        let new = self.build(&mut gather);
        self.gather = gather;
        self.stack = stack;
        match parent {
            None => self.root = new,
            Some(p) => {
                let s = &mut self.splits[p as usize];
                let side = usize::from(s.children[1] == id);
                s.children[side] = new;
            }
        }
    }

    /// A median-split tree over `e`; returns its root.
    fn build(&mut self, e: &mut [Entry]) -> Child {
        if e.len() <= LEAF_BUILD {
            return self.add_leaf(e);
        }
        // Equal keys may land on both sides (the left side may hold keys equal to `split`),
        // so even identical keys are split in halves.
        let axis = widest_axis(e);
        let mid = e.len() / 2;
        e.select_nth_unstable_by(mid, |x, y| x.key[axis].total_cmp(&y.key[axis]));
        let split = e[mid].key[axis];
        let sizes = [mid as u32, (e.len() - mid) as u32];
        let (left, right) = e.split_at_mut(mid);
        let l = self.build(left);
        let r = self.build(right);
        self.add_split(Split { split, children: [l, r], sizes, axis: axis as u32 })
    }

    /// Per-axis distance of `q` to the bounding box into `off`; returns its square sum.
    fn root_offsets(&self, q: &[f64; K], off: &mut [f64; K]) -> f64 {
        let mut rd = 0.0;
        for k in 0..K {
            off[k] = (self.lo[k] - q[k]).max(q[k] - self.hi[k]).max(0.0);
            rd += off[k] * off[k];
        }
        rd
    }

    fn leaf(&self, id: Child) -> &[Entry] {
        self.leaves[(id & !LEAF_BIT) as usize].entries()
    }

    /// The accepted entry nearest to `q` (Euclidean) and its squared distance.
    pub fn nearest(&self, q: &[f64; K], accept: impl Fn(&Entry) -> bool) -> Option<(Entry, f64)> {
        if self.len == 0 {
            return None;
        }
        let mut best: Option<(Entry, f64)> = None;
        let mut off = [0.0; K];
        let rd = self.root_offsets(q, &mut off);
        self.nearest_in(self.root, q, rd, &mut off, &mut best, &accept);
        best
    }

    /// Nearest search with the incremental cell distance of Arya and Mount: `off[k]` is the
    /// distance of `q` to the current cell along axis `k` and `rd = sum off[k]^2` a lower bound
    /// of the squared distance to every entry of the cell, so the far child of a split is
    /// skipped unless `rd - off[axis]^2 + diff^2` beats the best.
    fn nearest_in(
        &self,
        id: Child,
        q: &[f64; K],
        rd: f64,
        off: &mut [f64; K],
        best: &mut Option<(Entry, f64)>,
        accept: &impl Fn(&Entry) -> bool,
    ) {
        if id & LEAF_BIT != 0 {
            for e in self.leaf(id) {
                let d = dist2(&e.key, q);
                if best.is_none_or(|(_, b)| d < b) && accept(e) {
                    *best = Some((*e, d));
                }
            }
            return;
        }
        let s = &self.splits[id as usize];
        let axis = s.axis as usize;
        let diff = q[axis] - s.split;
        let near = usize::from(diff >= 0.0);
        self.nearest_in(s.children[near], q, rd, off, best, accept);
        let old = off[axis];
        let rd2 = rd - old * old + diff * diff;
        if best.is_none_or(|(_, b)| rd2 < b) {
            off[axis] = diff.abs();
            self.nearest_in(s.children[1 - near], q, rd2, off, best, accept);
            off[axis] = old;
        }
    }

    /// The at most `k` accepted entries nearest to `q` within `radius`, into `out` as
    /// `(squared distance, entry)` sorted by distance (`out` is cleared first).
    pub fn k_nearest(&self, q: &[f64; K], k: usize, radius: f64, accept: impl Fn(&Entry) -> bool, out: &mut Vec<(f64, Entry)>) {
        out.clear();
        if k == 0 || self.len == 0 {
            return;
        }
        let r2 = radius * radius;
        let mut off = [0.0; K];
        let rd = self.root_offsets(q, &mut off);
        if rd <= r2 {
            // `out` is a max-heap during the search, sorted at the end.
            self.knn_in(self.root, q, k, r2, rd, &mut off, &accept, out);
        }
        out.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    }

    /// k-nearest search, same cell bound as [`KdTree::nearest_in`].
    #[allow(clippy::too_many_arguments)]
    fn knn_in(
        &self,
        id: Child,
        q: &[f64; K],
        k: usize,
        r2: f64,
        rd: f64,
        off: &mut [f64; K],
        accept: &impl Fn(&Entry) -> bool,
        out: &mut Vec<(f64, Entry)>,
    ) {
        if id & LEAF_BIT != 0 {
            for e in self.leaf(id) {
                let d = dist2(&e.key, q);
                if d > r2 || (out.len() == k && d >= out[0].0) || !accept(e) {
                    continue;
                }
                heap_offer(out, k, (d, *e));
            }
            return;
        }
        let s = &self.splits[id as usize];
        let axis = s.axis as usize;
        let diff = q[axis] - s.split;
        let near = usize::from(diff >= 0.0);
        self.knn_in(s.children[near], q, k, r2, rd, off, accept, out);
        let bound = if out.len() == k { out[0].0.min(r2) } else { r2 };
        let old = off[axis];
        let rd2 = rd - old * old + diff * diff;
        if rd2 <= bound {
            off[axis] = diff.abs();
            self.knn_in(s.children[1 - near], q, k, r2, rd2, off, accept, out);
            off[axis] = old;
        }
    }

    /// Appends every accepted entry within `radius` of `q` to `out`.
    pub fn within(&self, q: &[f64; K], radius: f64, accept: impl Fn(&Entry) -> bool, out: &mut Vec<Entry>) {
        if self.len > 0 {
            self.within_in(self.root, q, radius * radius, &accept, out);
        }
    }

    fn within_in(&self, id: Child, q: &[f64; K], r2: f64, accept: &impl Fn(&Entry) -> bool, out: &mut Vec<Entry>) {
        if id & LEAF_BIT != 0 {
            out.extend(self.leaf(id).iter().filter(|e| dist2(&e.key, q) <= r2 && accept(e)));
            return;
        }
        let s = &self.splits[id as usize];
        let diff = q[s.axis as usize] - s.split;
        // Left keys are <= split, right keys >= split.
        if diff <= 0.0 || diff * diff <= r2 {
            self.within_in(s.children[0], q, r2, accept, out);
        }
        if diff >= 0.0 || diff * diff <= r2 {
            self.within_in(s.children[1], q, r2, accept, out);
        }
    }

    /// Depth of the deepest leaf (tests).
    #[cfg(test)]
    fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(self.root, 1)];
        while let Some((id, d)) = stack.pop() {
            deepest = deepest.max(d);
            if id & LEAF_BIT == 0 {
                stack.extend(self.splits[id as usize].children.iter().map(|&c| (c, d + 1)));
            }
        }
        deepest
    }
}

/// Offers `item` to the max-heap `heap` of at most `k` entries (largest distance on top):
/// `O(log k)` per candidate instead of the `O(k)` shift of a sorted insert.
fn heap_offer(heap: &mut Vec<(f64, Entry)>, k: usize, item: (f64, Entry)) {
    if heap.len() < k {
        heap.push(item);
        let mut c = heap.len() - 1;
        while c > 0 {
            let p = (c - 1) / 2;
            if heap[p].0 >= heap[c].0 {
                break;
            }
            heap.swap(p, c);
            c = p;
        }
        return;
    }
    heap[0] = item;
    let len = heap.len();
    let mut p = 0;
    loop {
        let (l, r) = (2 * p + 1, 2 * p + 2);
        let mut big = p;
        if l < len && heap[l].0 > heap[big].0 {
            big = l;
        }
        if r < len && heap[r].0 > heap[big].0 {
            big = r;
        }
        if big == p {
            break;
        }
        heap.swap(p, big);
        p = big;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> f64 {
        *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Nearest, k-nearest and radius queries agree with brute force, for sorted (the RRT
    /// case), random and duplicate-heavy insertion orders, with a filter; the tree stays
    /// shallow on sorted input.
    #[test]
    fn matches_brute_force() {
        let mut s = 7u64;
        for order in ["sorted", "random", "duplicates"] {
            let mut f = KdTree::new();
            let mut all = Vec::new();
            for i in 0..3000u32 {
                let x = match order {
                    "sorted" => i as f64 * 1e-3,
                    "random" => lcg(&mut s),
                    _ => (i % 7) as f64 * 0.1,
                };
                let key = if order == "duplicates" { [x, (i % 3) as f64 * 0.2, 0.0] } else { [x, lcg(&mut s), lcg(&mut s) * 0.1] };
                f.insert(key, i, 0);
                all.push(key);
            }
            assert_eq!(f.len(), 3000);
            // log2(3000 / 8) = 8.6; weight balance 0.72 allows ~2.1x that.
            assert!(f.depth() <= 20, "{order}: depth {}", f.depth());
            for _ in 0..200 {
                let q = [lcg(&mut s) * 3.0, lcg(&mut s), 0.0];
                let odd = |e: &Entry| e.item % 2 == 1;
                let (e, d) = f.nearest(&q, odd).unwrap();
                let brute = all.iter().enumerate().filter(|(i, _)| i % 2 == 1).map(|(_, k)| dist2(k, &q)).fold(f64::INFINITY, f64::min);
                assert_eq!(d, brute, "{order}");
                assert_eq!(e.item % 2, 1);
                let mut out = Vec::new();
                f.within(&q, 0.2, |_| true, &mut out);
                let count = all.iter().filter(|k| dist2(k, &q) <= 0.04).count();
                assert_eq!(out.len(), count, "{order}");
                let mut knn = Vec::new();
                f.k_nearest(&q, 5, 0.3, odd, &mut knn);
                let mut brute: Vec<f64> =
                    all.iter().enumerate().filter(|(i, k)| i % 2 == 1 && dist2(k, &q) <= 0.09).map(|(_, k)| dist2(k, &q)).collect();
                brute.sort_by(f64::total_cmp);
                brute.truncate(5);
                let got: Vec<f64> = knn.iter().map(|(d, _)| *d).collect();
                assert_eq!(got, brute, "{order}");
            }
        }
    }

    #[test]
    fn empty_tree_answers_nothing() {
        let t = KdTree::new();
        assert!(t.is_empty());
        assert!(t.nearest(&[0.0; K], |_| true).is_none());
        let mut out = vec![(1.0, Entry { key: [0.0; K], item: 0, stamp: 0 })];
        t.k_nearest(&[0.0; K], 3, 1.0, |_| true, &mut out);
        assert!(out.is_empty());
        let mut within = Vec::new();
        t.within(&[0.0; K], 1.0, |_| true, &mut within);
        assert!(within.is_empty());
    }
}
