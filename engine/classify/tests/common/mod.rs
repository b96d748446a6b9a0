//! Helpers shared by the integration tests: random orthogonal transforms in any dimension.
#![allow(dead_code)]

use nalgebra::DMatrix;

/// A proper rotation of `R^d` from a `d x d` matrix of arbitrary entries (Gram-Schmidt,
/// then the last axis flipped if needed so that `det = +1`).
pub fn rotation_from(raw: &[f64], d: usize) -> DMatrix<f64> {
    let mut m = DMatrix::from_row_slice(d, d, &raw[..d * d]);
    m += DMatrix::identity(d, d) * 0.5; // keep it away from singular
    let qr = m.qr();
    let mut q = qr.q();
    if q.determinant() < 0.0 {
        for r in 0..d {
            q[(r, d - 1)] = -q[(r, d - 1)];
        }
    }
    q
}

/// `gamma * R p + t` applied to every row of a row-major `n x d` buffer.
pub fn transform(data: &[f64], d: usize, rot: &DMatrix<f64>, shift: &[f64], gamma: f64) -> Vec<f64> {
    data.chunks(d).flat_map(|p| (0..d).map(move |r| gamma * (0..d).map(|c| rot[(r, c)] * p[c]).sum::<f64>() + shift[r])).collect()
}

/// A random walk of `n` points in `d` dimensions from step increments in `[-1, 1]`.
pub fn walk(steps: &[f64], d: usize) -> Vec<f64> {
    let mut pos = vec![0.0; d];
    let mut out = Vec::with_capacity(steps.len());
    for step in steps.chunks(d) {
        pos.iter_mut().zip(step).for_each(|(p, s)| *p += s);
        out.extend_from_slice(&pos);
    }
    out
}
