//! The splitting energy of one path segment, eqs. (3.37)-(3.38).
//!
//! For a segment `P_ab = [p_a, ..., p_b]` and a candidate splitting point `p_i`
//! (`a < i < b`), the two chords are the lines `L_ai` through `(p_a, p_i)` and `L_ib`
//! through `(p_i, p_b)`. Reading of (3.37) implemented here (the extraction lost the
//! layout; this is the reading that makes the energy scale as `gamma^2`, as the proof of
//! Theorem 5 requires, and that centres the split for equidistant samples, as the text says):
//!
//! ```text
//! L_ai = m_ai * ( sum_{k=a}^{i-1} ||p_{k+1} - p_k|| )^2     m_ai = i - a + 1 points
//! S_ai = sum_{k=a}^{i} || p_k - proj_{L_ai}(p_k) ||^2       (orthogonal projection on the line)
//! ```
//!
//! and the same for `L_ib`, `S_ib` with `m_ib = b - i + 1`. The splitting point is
//! (3.38) `s = argmin_{a < i < b} (L_ai + S_ai + L_ib + S_ib)`. Ties: the first index whose
//! energy is within a relative [`TIE_TOL`] of the minimum. A path with an exact symmetry
//! that maps it onto its own reverse (a uniformly sampled arc of a circle or helix) has
//! exactly tied candidates `i` and `a + b - i`; without the tolerance, rounding, which a
//! rotation changes, would pick between them and break Theorem 5 in such cases.
//! A chord of zero length (a closed loop, or a pause) is a line through one point: the
//! projection is that point and `S` is the sum of squared distances to it.
//!
//! All candidates are scored in `O(m d^2)` from prefix sums of `q q^T`, taken relative to
//! the segment's first point for the left chords and to its last point for the right
//! chords, so every chord passes through the local origin and no large offsets cancel.

use crate::path::PathView;

/// Relative tolerance under which two splitting energies count as tied.
pub const TIE_TOL: f64 = 1e-12;

/// Reusable buffers for [`best_split`]; grows to the largest segment seen.
#[derive(Debug, Default, Clone)]
pub(crate) struct SplitScratch {
    /// Prefix sums of `q q^T` with `q = p_k - p_a`, `(m + 1) x d x d`.
    left_outer: Vec<f64>,
    /// Suffix sums of `r r^T` with `r = p_k - p_b`, `(m + 1) x d x d`.
    right_outer: Vec<f64>,
    /// Arc length from `p_a` to `p_{a+k}`, `m` values.
    arc: Vec<f64>,
    /// One chord vector, `d` values.
    chord: Vec<f64>,
    /// Energy of every candidate, `m` values.
    energy: Vec<f64>,
}

/// `sum ||x||^2 - (u . x)^2` over a set of vectors given by `outer = sum x x^T`, where `u`
/// is the unit direction of `chord` (or the point distance when `chord` is zero).
fn perpendicular_energy(outer: &[f64], chord: &[f64]) -> f64 {
    let d = chord.len();
    let trace: f64 = (0..d).map(|r| outer[r * d + r]).sum();
    let norm2: f64 = chord.iter().map(|c| c * c).sum();
    if norm2 == 0.0 {
        return trace;
    }
    let mut along = 0.0;
    for r in 0..d {
        let mut row = 0.0;
        for c in 0..d {
            row += outer[r * d + c] * chord[c];
        }
        along += chord[r] * row;
    }
    (trace - along / norm2).max(0.0)
}

/// The splitting point of the segment `[a, b]` of `path` by (3.38). Requires `b >= a + 2`.
pub(crate) fn best_split(path: PathView<'_>, a: usize, b: usize, scratch: &mut SplitScratch) -> usize {
    debug_assert!(b >= a + 2);
    let d = path.dim();
    let m = b - a + 1;
    let dd = d * d;
    scratch.left_outer.clear();
    scratch.left_outer.resize((m + 1) * dd, 0.0);
    scratch.right_outer.clear();
    scratch.right_outer.resize((m + 1) * dd, 0.0);
    scratch.arc.clear();
    scratch.arc.resize(m, 0.0);

    let pa = path.point(a);
    let pb = path.point(b);
    // left_outer[k] = sum_{j < k} q_j q_j^T, q_j = p_{a+j} - p_a
    for j in 0..m {
        let p = path.point(a + j);
        let (done, rest) = scratch.left_outer.split_at_mut((j + 1) * dd);
        let prev = &done[j * dd..];
        let next = &mut rest[..dd];
        for r in 0..d {
            for c in 0..d {
                next[r * d + c] = prev[r * d + c] + (p[r] - pa[r]) * (p[c] - pa[c]);
            }
        }
        if j > 0 {
            let q = path.point(a + j - 1);
            let step: f64 = (0..d).map(|r| (p[r] - q[r]).powi(2)).sum::<f64>().sqrt();
            scratch.arc[j] = scratch.arc[j - 1] + step;
        }
    }
    // right_outer[k] = sum_{j >= k} r_j r_j^T, r_j = p_{a+j} - p_b  (right_outer[m] = 0)
    for j in (0..m).rev() {
        let p = path.point(a + j);
        let (head, tail) = scratch.right_outer.split_at_mut((j + 1) * dd);
        let next = &tail[..dd];
        let cur = &mut head[j * dd..];
        for r in 0..d {
            for c in 0..d {
                cur[r * d + c] = next[r * d + c] + (p[r] - pb[r]) * (p[c] - pb[c]);
            }
        }
    }

    let total_arc = scratch.arc[m - 1];
    let mut chord = std::mem::take(&mut scratch.chord);
    chord.clear();
    chord.resize(d, 0.0);
    let mut energies = std::mem::take(&mut scratch.energy);
    energies.clear();
    energies.push(f64::INFINITY); // i = 0 is not a candidate
    for i in 1..m - 1 {
        let pi = path.point(a + i);
        // left chord through p_a and p_i, points j = 0..=i
        let left_len = scratch.arc[i];
        for r in 0..d {
            chord[r] = pi[r] - pa[r];
        }
        let s_left = perpendicular_energy(&scratch.left_outer[(i + 1) * dd..(i + 2) * dd], &chord);
        let l_left = (i + 1) as f64 * left_len * left_len;
        // right chord through p_b and p_i, points j = i..m-1
        for r in 0..d {
            chord[r] = pi[r] - pb[r];
        }
        let s_right = perpendicular_energy(&scratch.right_outer[i * dd..(i + 1) * dd], &chord);
        let right_len = total_arc - left_len;
        let l_right = (m - i) as f64 * right_len * right_len;
        energies.push(l_left + s_left + l_right + s_right);
    }
    let min = energies.iter().copied().fold(f64::INFINITY, f64::min);
    let first = energies.iter().position(|&e| e <= min + TIE_TOL * min.abs()).unwrap_or(1);
    scratch.chord = chord;
    scratch.energy = energies;
    a + first
}
