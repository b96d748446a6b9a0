//! Path downsampling (2.29)-(2.30): support points `P' in P` (a subset of the sampling points,
//! including the ends and every constrained point) with nearly equal spacing,
//! `min sum_i (||p'_i - p'_{i-1}|| - ||p'_{i+1} - p'_i||)^2`, measured on the smoothed path.
//! For affine reconstruction in 3D the objective gains the condition-number term
//! `f2 sum_k kappa(V_k)` of the segments' boundary systems (2.31).

use super::reconstruct::affine_condition_unchecked;
use crate::trajectory::dist;

/// Chooses support indices (ascending, first `0`, last `n-1`, all `forced` included).
/// `smoothed` is row-major `(n, m)`; `count` is the wanted number of support points;
/// `condition` is `Some((f1, f2, original_points))` to add the affine condition-number term.
pub(crate) fn choose_support(
    smoothed: &[f64],
    m: usize,
    count: usize,
    forced: &[usize],
    condition: Option<(f64, f64, &[f64])>,
) -> Vec<usize> {
    let n = smoothed.len() / m;
    let p = |i: usize| &smoothed[i * m..(i + 1) * m];
    let mut arc = vec![0.0; n];
    for i in 1..n {
        arc[i] = arc[i - 1] + dist(p(i), p(i - 1));
    }
    let total = arc[n - 1];
    let mut fixed = vec![false; n];
    fixed[0] = true;
    fixed[n - 1] = true;
    for &f in forced {
        fixed[f] = true;
    }
    let mut support: Vec<usize> = (0..n).filter(|&i| fixed[i]).collect();
    let count = count.max(2);
    for k in 1..count.saturating_sub(1) {
        let target = total * k as f64 / (count - 1) as f64;
        let i = arc.partition_point(|&s| s < target).min(n - 1);
        let i = if i > 0 && (target - arc[i - 1]) < (arc[i] - target) { i - 1 } else { i };
        support.push(i);
    }
    support.sort_unstable();
    support.dedup();
    // Local search on (2.30) (+ condition term): move free support points within their gap.
    let cost_at = |s: &[usize], k: usize| -> f64 {
        let mut c = 0.0;
        let (f1, f2, orig) = condition.map_or((1.0, 0.0, &[][..]), |(a, b, o)| (a, b, o));
        for c0 in k.saturating_sub(2)..=(k + 1).min(s.len().saturating_sub(2)) {
            if c0 >= 1 && c0 + 1 < s.len() {
                let a = dist(p(s[c0]), p(s[c0 - 1]));
                let b = dist(p(s[c0 + 1]), p(s[c0]));
                c += f1 * (a - b) * (a - b);
            }
        }
        if f2 > 0.0 {
            for seg in k.saturating_sub(1)..=k.min(s.len() - 2) {
                c += f2 * affine_condition_unchecked(orig, s[seg], s[seg + 1]);
            }
        }
        c
    };
    for _sweep in 0..6 {
        let mut moved = false;
        for k in 1..support.len().saturating_sub(1) {
            if fixed[support[k]] {
                continue;
            }
            let (lo, hi) = (support[k - 1] + 1, support[k + 1] - 1);
            let mut best = (cost_at(&support, k), support[k]);
            let cur = support[k];
            let radius = ((hi - lo) / 2).clamp(1, 8);
            let (from, to) = (cur.saturating_sub(radius).max(lo), (cur + radius).min(hi));
            let candidates = (from..=to).filter(|&c| !fixed[c]).collect::<Vec<_>>();
            for cand in candidates {
                support[k] = cand;
                let c = cost_at(&support, k);
                if c < best.0 - 1e-15 {
                    best = (c, cand);
                }
            }
            support[k] = best.1;
            moved |= best.1 != cur;
        }
        if !moved {
            break;
        }
    }
    support
}
