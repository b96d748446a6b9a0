//! An incremental kd-tree for the planners' nearest-neighbour queries ("task space nearest
//! neighbors", Sec. 2.9.3): points in `R^3`, insert-only, robust to the insertion order.
//!
//! RRT trees grow along the reference, so points arrive nearly sorted; a plain insert-as-you-go
//! kd-tree degenerates into a list on such input. This one is the logarithmic method of
//! Bentley and Saxe: a small unsorted buffer plus static, median-split kd-trees of sizes
//! `B 2^k`. Inserting merges the buffer with the full levels below the first empty one and
//! rebuilds that level (amortised `O(log^2 N)`); a query searches every level
//! (`O(log^2 N)`). Entries are never removed: a caller whose key changed inserts it again with
//! a new `stamp` and rejects stale entries in the query's `accept` filter.
//!
//! Queries allocate nothing (the radius query appends to a caller-owned `Vec`).

/// Dimension of the keys: 3D positions, 2D ones with `z = 0` (the planners keep one forest per
/// sampling index instead of an index coordinate).
pub const K: usize = 3;

/// Buffer size before the first static level is built.
const BUFFER: usize = 32;
/// Subtrees of at most this many entries are scanned linearly.
const LEAF: usize = 8;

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

#[derive(Debug, Clone, Default)]
struct Level {
    /// Implicit kd-tree: the median of `[lo, hi)` sits at `(lo + hi) / 2`.
    entries: Vec<Entry>,
    /// Split axis of the subtree whose median sits at this position.
    axes: Vec<u8>,
    /// Bounding box of the level's keys (the root cell of the incremental cell distance).
    lo: [f64; K],
    hi: [f64; K],
}

impl Level {
    /// Per-axis distance of `q` to the level's bounding box into `off`; returns its square sum.
    fn cell_offsets(&self, q: &[f64; K], off: &mut [f64; K]) -> f64 {
        let mut rd = 0.0;
        for k in 0..K {
            off[k] = (self.lo[k] - q[k]).max(q[k] - self.hi[k]).max(0.0);
            rd += off[k] * off[k];
        }
        rd
    }
}

/// The forest of static levels plus the insertion buffer.
#[derive(Debug, Clone, Default)]
pub struct KdForest {
    buffer: Vec<Entry>,
    levels: Vec<Level>,
    len: usize,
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

impl KdForest {
    /// An empty forest.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of stored entries (stale ones included).
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when nothing is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Inserts an entry.
    pub fn insert(&mut self, key: [f64; K], item: u32, stamp: u32) {
        self.buffer.push(Entry { key, item, stamp });
        self.len += 1;
        if self.buffer.len() < BUFFER {
            return;
        }
        let mut merged = std::mem::take(&mut self.buffer);
        let mut slot = 0;
        while slot < self.levels.len() && !self.levels[slot].entries.is_empty() {
            merged.append(&mut self.levels[slot].entries);
            self.levels[slot].axes.clear();
            slot += 1;
        }
        if slot == self.levels.len() {
            self.levels.push(Level::default());
        }
        let mut axes = vec![0u8; merged.len()];
        let n = merged.len();
        build(&mut merged, &mut axes, 0, n);
        let (mut lo, mut hi) = ([f64::INFINITY; K], [f64::NEG_INFINITY; K]);
        for e in &merged {
            for k in 0..K {
                lo[k] = lo[k].min(e.key[k]);
                hi[k] = hi[k].max(e.key[k]);
            }
        }
        self.levels[slot] = Level {
            entries: merged,
            axes,
            lo,
            hi,
        };
        self.buffer = Vec::with_capacity(BUFFER);
    }

    /// The accepted entry nearest to `q` (Euclidean) and its squared distance.
    pub fn nearest(&self, q: &[f64; K], accept: impl Fn(&Entry) -> bool) -> Option<(Entry, f64)> {
        let mut best: Option<(Entry, f64)> = None;
        let mut consider = |e: &Entry, best: &mut Option<(Entry, f64)>| {
            let d = dist2(&e.key, q);
            if best.is_none_or(|(_, b)| d < b) && accept(e) {
                *best = Some((*e, d));
            }
        };
        // Largest level first: it most likely holds the answer, and its bound prunes the rest.
        for level in self.levels.iter().rev() {
            if !level.entries.is_empty() {
                let mut off = [0.0; K];
                let rd = level.cell_offsets(q, &mut off);
                if best.is_none_or(|(_, b)| rd < b) {
                    let n = level.entries.len();
                    nearest_in(level, 0, n, q, rd, &mut off, &mut best, &mut consider);
                }
            }
        }
        for e in &self.buffer {
            consider(e, &mut best);
        }
        best
    }

    /// The at most `k` accepted entries nearest to `q` within `radius`, into `out` as
    /// `(squared distance, entry)` sorted by distance (`out` is cleared first).
    pub fn k_nearest(
        &self,
        q: &[f64; K],
        k: usize,
        radius: f64,
        accept: impl Fn(&Entry) -> bool,
        out: &mut Vec<(f64, Entry)>,
    ) {
        out.clear();
        if k == 0 {
            return;
        }
        let r2 = radius * radius;
        // `out` is a max-heap during the search, sorted at the end.
        let mut offer = |e: &Entry, out: &mut Vec<(f64, Entry)>| {
            let d = dist2(&e.key, q);
            if d > r2 || (out.len() == k && d >= out[0].0) || !accept(e) {
                return;
            }
            heap_offer(out, k, (d, *e));
        };
        for level in self.levels.iter().rev() {
            if !level.entries.is_empty() {
                let mut off = [0.0; K];
                let rd = level.cell_offsets(q, &mut off);
                let bound = if out.len() == k { out[0].0.min(r2) } else { r2 };
                if rd <= bound {
                    let n = level.entries.len();
                    knn_in(level, 0, n, q, k, r2, rd, &mut off, &mut offer, out);
                }
            }
        }
        for e in &self.buffer {
            offer(e, out);
        }
        out.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    }

    /// Appends every accepted entry within `radius` of `q` to `out`.
    pub fn within(
        &self,
        q: &[f64; K],
        radius: f64,
        accept: impl Fn(&Entry) -> bool,
        out: &mut Vec<Entry>,
    ) {
        let r2 = radius * radius;
        for e in &self.buffer {
            if dist2(&e.key, q) <= r2 && accept(e) {
                out.push(*e);
            }
        }
        for level in &self.levels {
            if !level.entries.is_empty() {
                within_in(level, 0, level.entries.len(), q, r2, &accept, out);
            }
        }
    }
}

/// Builds the implicit tree on `e[lo..hi]`: split on the axis of largest spread at the median.
fn build(e: &mut [Entry], axes: &mut [u8], lo: usize, hi: usize) {
    if hi - lo <= LEAF {
        return;
    }
    let mut axis = 0;
    let mut spread = -1.0;
    for k in 0..K {
        let (mut a, mut b) = (f64::INFINITY, f64::NEG_INFINITY);
        for x in &e[lo..hi] {
            a = a.min(x.key[k]);
            b = b.max(x.key[k]);
        }
        if b - a > spread {
            spread = b - a;
            axis = k;
        }
    }
    let mid = (lo + hi) / 2;
    e[lo..hi].select_nth_unstable_by(mid - lo, |x, y| x.key[axis].total_cmp(&y.key[axis]));
    axes[mid] = axis as u8;
    build(e, axes, lo, mid);
    build(e, axes, mid + 1, hi);
}

/// Nearest search with the incremental cell distance of Arya and Mount: `off[k]` is the
/// distance of `q` to the current cell along axis `k` and `rd = sum off[k]^2` a lower bound of
/// the squared distance to every entry of the cell, so the far child of a split is skipped
/// unless `rd - off[axis]^2 + diff^2` beats the best (the split plane alone is a weaker bound:
/// queries far from the data, the uniform samples of the biased Nearest, visited many cells).
#[allow(clippy::too_many_arguments)]
fn nearest_in(
    level: &Level,
    lo: usize,
    hi: usize,
    q: &[f64; K],
    rd: f64,
    off: &mut [f64; K],
    best: &mut Option<(Entry, f64)>,
    consider: &mut impl FnMut(&Entry, &mut Option<(Entry, f64)>),
) {
    if hi - lo <= LEAF {
        for e in &level.entries[lo..hi] {
            consider(e, best);
        }
        return;
    }
    let mid = (lo + hi) / 2;
    let axis = level.axes[mid] as usize;
    let e = &level.entries[mid];
    consider(e, best);
    let diff = q[axis] - e.key[axis];
    let (first, second) = if diff < 0.0 {
        ((lo, mid), (mid + 1, hi))
    } else {
        ((mid + 1, hi), (lo, mid))
    };
    nearest_in(level, first.0, first.1, q, rd, off, best, consider);
    let old = off[axis];
    let rd2 = rd - old * old + diff * diff;
    if best.is_none_or(|(_, b)| rd2 < b) {
        off[axis] = diff.abs();
        nearest_in(level, second.0, second.1, q, rd2, off, best, consider);
        off[axis] = old;
    }
}

/// k-nearest search, same cell bound as [`nearest_in`].
#[allow(clippy::too_many_arguments)]
fn knn_in(
    level: &Level,
    lo: usize,
    hi: usize,
    q: &[f64; K],
    k: usize,
    r2: f64,
    rd: f64,
    off: &mut [f64; K],
    offer: &mut impl FnMut(&Entry, &mut Vec<(f64, Entry)>),
    out: &mut Vec<(f64, Entry)>,
) {
    if hi - lo <= LEAF {
        for e in &level.entries[lo..hi] {
            offer(e, out);
        }
        return;
    }
    let mid = (lo + hi) / 2;
    let axis = level.axes[mid] as usize;
    let e = &level.entries[mid];
    offer(e, out);
    let diff = q[axis] - e.key[axis];
    let (first, second) = if diff < 0.0 {
        ((lo, mid), (mid + 1, hi))
    } else {
        ((mid + 1, hi), (lo, mid))
    };
    knn_in(level, first.0, first.1, q, k, r2, rd, off, offer, out);
    let bound = if out.len() == k { out[0].0.min(r2) } else { r2 };
    let old = off[axis];
    let rd2 = rd - old * old + diff * diff;
    if rd2 <= bound {
        off[axis] = diff.abs();
        knn_in(level, second.0, second.1, q, k, r2, rd2, off, offer, out);
        off[axis] = old;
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

fn within_in(
    level: &Level,
    lo: usize,
    hi: usize,
    q: &[f64; K],
    r2: f64,
    accept: &impl Fn(&Entry) -> bool,
    out: &mut Vec<Entry>,
) {
    if hi - lo <= LEAF {
        for e in &level.entries[lo..hi] {
            if dist2(&e.key, q) <= r2 && accept(e) {
                out.push(*e);
            }
        }
        return;
    }
    let mid = (lo + hi) / 2;
    let axis = level.axes[mid] as usize;
    let e = &level.entries[mid];
    if dist2(&e.key, q) <= r2 && accept(e) {
        out.push(*e);
    }
    let diff = q[axis] - e.key[axis];
    if diff <= 0.0 || diff * diff <= r2 {
        within_in(level, lo, mid, q, r2, accept, out);
    }
    if diff >= 0.0 || diff * diff <= r2 {
        within_in(level, mid + 1, hi, q, r2, accept, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Nearest and radius queries agree with brute force, for sorted (the RRT case) and random
    /// insertion orders, with a filter.
    #[test]
    fn matches_brute_force() {
        let mut s = 7u64;
        for sorted in [true, false] {
            let mut f = KdForest::new();
            let mut all = Vec::new();
            for i in 0..3000u32 {
                let x = if sorted { i as f64 * 1e-3 } else { lcg(&mut s) };
                let key = [x, lcg(&mut s), lcg(&mut s) * 0.1];
                f.insert(key, i, 0);
                all.push(key);
            }
            for _ in 0..200 {
                let q = [lcg(&mut s) * 3.0, lcg(&mut s), 0.0];
                let odd = |e: &Entry| e.item % 2 == 1;
                let (e, d) = f.nearest(&q, odd).unwrap();
                let brute = all
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| i % 2 == 1)
                    .map(|(_, k)| dist2(k, &q))
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(d, brute);
                assert_eq!(e.item % 2, 1);
                let mut out = Vec::new();
                f.within(&q, 0.2, |_| true, &mut out);
                let count = all.iter().filter(|k| dist2(k, &q) <= 0.04).count();
                assert_eq!(out.len(), count);
                let mut knn = Vec::new();
                f.k_nearest(&q, 5, 0.3, odd, &mut knn);
                let mut brute: Vec<f64> = all
                    .iter()
                    .enumerate()
                    .filter(|(i, k)| i % 2 == 1 && dist2(k, &q) <= 0.09)
                    .map(|(_, k)| dist2(k, &q))
                    .collect();
                brute.sort_by(f64::total_cmp);
                brute.truncate(5);
                let got: Vec<f64> = knn.iter().map(|(d, _)| *d).collect();
                assert_eq!(got, brute);
            }
        }
    }
}
