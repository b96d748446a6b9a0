//! The normalized values of one curvature-tree node: subspace projection lengths (3.39)
//! normalized by (3.40), inverse condition numbers (3.41) and PCA eigenvalues (3.42).
//!
//! With `v = p_s - p_{s1}` and basis vectors `b_1 = p_{s2} - p_{s1}`,
//! `b_k = p_{s(k+1)} - p_{s1}` (extra points from [`crate::BasisMethod`]), for
//! `q = 2, ..., d`:
//!
//! ```text
//! S_q       = span(b_1, ..., b_{q-1})                          (3.39)
//! v         = v_par + v_perp,  v_par in S_q,  v_perp ⟂ S_q
//! l_perp_q  = ||v_perp||
//! l'_q      = 2 l_perp_q / l_s,  l_s = ||p_s - p_{s1}|| + ||p_{s2} - p_s||     (3.40)
//! kappa'_q  = 1 / kappa(B_q) = sigma_min(B_q) / sigma_max(B_q),  B_q = [b_1 .. b_{q-1}]  (3.41)
//! lambda'_f = lambda_f / max_f lambda_f,  f = 1, ..., d        (3.42)
//! ```
//!
//! where `lambda_f` are the eigenvalues (descending) of the covariance of all points of
//! the segment `[p_{s1}, ..., p_{s2}]`. Every value lies in `[0, 1]`: `l_perp_q` is at most
//! the distance of `p_s` to the line through `p_{s1}, p_{s2}`, which is at most `l_s / 2`.
//!
//! Degenerate cases, each a rule rather than a NaN: `l_s = 0` gives `l'_q = 0`; a basis of
//! zero vectors gives `kappa' = 0` and spans `{0}`; a basis vector whose component outside
//! the span of the previous ones is below `RANK_TOL` times its length does not enlarge the
//! span (collinear / planar paths), though it still enters `kappa'`; a segment whose points
//! all coincide gives `lambda' = 0`.

use nalgebra::{DMatrix, SymmetricEigen};

/// Relative tolerance below which a basis vector is taken to lie in the span so far.
pub const RANK_TOL: f64 = 1e-10;

/// Number of stored values per node in `d` dimensions: `(d-1)` lengths, `(d-1)` inverse
/// condition numbers and `d` eigenvalues.
pub const fn feature_len(dim: usize) -> usize {
    3 * dim - 2
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// Writes the `feature_len(d)` normalized values of a node into `out`, laid out as
/// `[l'_2 .. l'_d, kappa'_2 .. kappa'_d, lambda'_1 .. lambda'_d]`.
///
/// `points` is the segment `[p_{s1}, ..., p_{s2}]` row-major; `split` is `p_s`; `extra`
/// holds the extra basis points (`None` = missing, treated as a zero vector).
pub(crate) fn node_features(dim: usize, segment: &[f64], split: &[f64], extra: &[Option<&[f64]>], out: &mut [f64]) {
    let d = dim;
    let start = &segment[..d];
    let end = &segment[segment.len() - d..];
    let v: Vec<f64> = (0..d).map(|r| split[r] - start[r]).collect();
    let l_s = norm(&v) + (0..d).map(|r| (end[r] - split[r]).powi(2)).sum::<f64>().sqrt();

    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(d - 1);
    basis.push((0..d).map(|r| end[r] - start[r]).collect());
    for k in 0..d - 2 {
        basis.push(match extra.get(k).copied().flatten() {
            Some(p) => (0..d).map(|r| p[r] - start[r]).collect(),
            None => vec![0.0; d],
        });
    }

    let (lengths, rest) = out.split_at_mut(d - 1);
    let (kappas, lambdas) = rest.split_at_mut(d - 1);

    // Orthonormal basis of the span so far (modified Gram-Schmidt, twice).
    let mut ortho: Vec<Vec<f64>> = Vec::with_capacity(d - 1);
    for q in 0..d - 1 {
        let b = &basis[q];
        let b_norm = norm(b);
        let mut w = b.clone();
        for _ in 0..2 {
            for e in &ortho {
                let c = dot(&w, e);
                w.iter_mut().zip(e).for_each(|(x, y)| *x -= c * y);
            }
        }
        let w_norm = norm(&w);
        if b_norm > 0.0 && w_norm > RANK_TOL * b_norm {
            w.iter_mut().for_each(|x| *x /= w_norm);
            ortho.push(w);
        }
        let mut perp = v.clone();
        for _ in 0..2 {
            for e in &ortho {
                let c = dot(&perp, e);
                perp.iter_mut().zip(e).for_each(|(x, y)| *x -= c * y);
            }
        }
        lengths[q] = if l_s > 0.0 { (2.0 * norm(&perp) / l_s).min(1.0) } else { 0.0 };

        let cols = q + 1;
        let mat = DMatrix::from_fn(d, cols, |r, c| basis[c][r]);
        let sv = mat.singular_values();
        let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &s| (lo.min(s), hi.max(s)));
        kappas[q] = if hi > 0.0 { (lo / hi).clamp(0.0, 1.0) } else { 0.0 };
    }

    // PCA of the segment's points.
    let m = segment.len() / d;
    let mut mean = vec![0.0; d];
    for k in 0..m {
        for r in 0..d {
            mean[r] += segment[k * d + r];
        }
    }
    mean.iter_mut().for_each(|x| *x /= m as f64);
    let mut cov = DMatrix::<f64>::zeros(d, d);
    for k in 0..m {
        for r in 0..d {
            let xr = segment[k * d + r] - mean[r];
            for c in 0..d {
                cov[(r, c)] += xr * (segment[k * d + c] - mean[c]);
            }
        }
    }
    cov /= m as f64;
    let mut eig: Vec<f64> = SymmetricEigen::new(cov).eigenvalues.iter().map(|x| x.max(0.0)).collect();
    eig.sort_by(|a, b| b.total_cmp(a));
    let top = eig[0];
    for (f, l) in lambdas.iter_mut().enumerate() {
        *l = if top > 0.0 { (eig[f] / top).clamp(0.0, 1.0) } else { 0.0 };
    }
}
