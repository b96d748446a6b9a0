//! Path reconstruction (Sec. 2.7): every segment between consecutive support points is rebuilt
//! either by LTE with the segment's rotated Laplacian coordinates (any `m`), or, in 3D, by the
//! affine map fitted to the segment's boundary points (2.31).

use super::interp::{RotationInterp, RotationPath};
use crate::rotation::apply;
use nalgebra::{Matrix4, Matrix4x3};

/// Laplacian reconstruction of the points strictly between support indices `i < j`:
/// `P_s,k = [L_s,k; Omega P_bar_s,k]^+ [Delta_s,k; Omega C_bar_s,k]` in its exact form: the
/// segment ends are fixed to `xi`, `xj`, and the interior solves
/// `x_o - (x_{o-1} + x_{o+1}) / 2 = R_o delta_o` (uniform Laplacian, square tridiagonal),
/// `R_o` interpolated between the support rotations `ri`, `rj`.
#[allow(clippy::too_many_arguments)]
pub fn laplacian_segment(
    p: &[f64],
    m: usize,
    i: usize,
    j: usize,
    xi: &[f64],
    xj: &[f64],
    ri: &[f64],
    rj: &[f64],
    how: RotationInterp,
    out: &mut [f64],
    scratch: &mut Scratch,
) {
    out[i * m..(i + 1) * m].copy_from_slice(xi);
    out[j * m..(j + 1) * m].copy_from_slice(xj);
    let k = j - i - 1;
    if k == 0 {
        return;
    }
    scratch.ensure(k, m);
    let path = RotationPath::new(ri, rj, m, how);
    for (idx, o) in (i + 1..j).enumerate() {
        for d in 0..m {
            scratch.delta[d] = 2.0 * p[o * m + d] - p[(o - 1) * m + d] - p[(o + 1) * m + d];
        }
        let s = (o - i) as f64 / (j - i) as f64;
        path.at(s, &mut scratch.rot);
        apply(&scratch.rot, &scratch.delta, &mut scratch.rhs[idx * m..(idx + 1) * m]);
    }
    for d in 0..m {
        scratch.rhs[d] += xi[d];
        scratch.rhs[(k - 1) * m + d] += xj[d];
    }
    // Thomas algorithm for tridiag(-1, 2, -1).
    let c = &mut scratch.c;
    c[0] = -0.5;
    for d in 0..m {
        scratch.rhs[d] /= 2.0;
    }
    for r in 1..k {
        let den = 2.0 + c[r - 1];
        c[r] = -1.0 / den;
        for d in 0..m {
            scratch.rhs[r * m + d] = (scratch.rhs[r * m + d] + scratch.rhs[(r - 1) * m + d]) / den;
        }
    }
    for r in (0..k.saturating_sub(1)).rev() {
        for d in 0..m {
            scratch.rhs[r * m + d] -= c[r] * scratch.rhs[(r + 1) * m + d];
        }
    }
    out[(i + 1) * m..j * m].copy_from_slice(&scratch.rhs[..k * m]);
}

/// Reusable buffers for the segment solves.
#[derive(Debug, Default, Clone)]
pub struct Scratch {
    rhs: Vec<f64>,
    c: Vec<f64>,
    rot: Vec<f64>,
    delta: Vec<f64>,
}

impl Scratch {
    fn ensure(&mut self, k: usize, m: usize) {
        if self.rhs.len() < k * m {
            self.rhs.resize(k * m, 0.0);
            self.c.resize(k, 0.0);
        }
        self.rot.resize(m * m, 0.0);
        self.delta.resize(m, 0.0);
    }
}

/// Boundary rows `[p^T 1]` of segment `(i, j)` at points `i, i+1, j-1, j` (C1 continuity).
fn boundary(p: &[f64], i: usize, j: usize) -> Matrix4<f64> {
    let idx = [i, i + 1, j - 1, j];
    Matrix4::from_fn(|r, c| if c == 3 { 1.0 } else { p[idx[r] * 3 + c] })
}

/// Unchecked `kappa(V_k)` (see [`affine_condition`]).
///
/// `kappa(V_k)` of (2.31) for segment `(i, j)` of the 3D path `p`: `V = A (x) I_3` with `A` the
/// 4x4 boundary matrix, so `kappa(V) = kappa(A)`. Infinite when the four points do not span 3D
/// or the segment has fewer than four points.
pub(crate) fn affine_condition_unchecked(p: &[f64], i: usize, j: usize) -> f64 {
    if j < i + 3 || p.is_empty() {
        return f64::INFINITY;
    }
    let sv = boundary(p, i, j).singular_values();
    let (mx, mn) = (sv.max(), sv.min());
    if mn <= 1e-300 { f64::INFINITY } else { mx / mn }
}

/// Affine reconstruction of segment `(i, j)` in 3D: solve `V b = c` (2.31) for `M`, `w` with
/// `M p + w` hitting the deformed boundary points `bnd` (row-major `(4, 3)`: `p~_i, p~_{i+1},
/// p~_{j-1}, p~_j`), then map every interior point. Returns `false` (nothing written) when the
/// boundary system is singular.
pub fn affine_segment(p: &[f64], i: usize, j: usize, bnd: &[f64], out: &mut [f64]) -> bool {
    if j < i + 3 {
        return false;
    }
    let a = boundary(p, i, j);
    let c = Matrix4x3::from_row_slice(bnd);
    let Some(x) = a.lu().solve(&c) else {
        return false;
    };
    for o in i..=j {
        for d in 0..3 {
            out[o * 3 + d] = (0..3).map(|e| p[o * 3 + e] * x[(e, d)]).sum::<f64>() + x[(3, d)];
        }
    }
    true
}

/// `kappa(V_k)` of (2.31) for segment `(i, j)` of the 3D path `points_nx3` (row-major).
///
/// Errors: `ShapeMismatch` when the length is not a multiple of 3, `IndexOutOfRange` unless
/// `i < j < n`.
pub fn affine_condition(points_nx3: &[f64], i: usize, j: usize) -> crate::Result<f64> {
    if !points_nx3.len().is_multiple_of(3) {
        return Err(crate::LteError::ShapeMismatch { what: "points (n x 3)", expected: points_nx3.len() / 3 * 3, got: points_nx3.len() });
    }
    let n = points_nx3.len() / 3;
    if j >= n {
        return Err(crate::LteError::IndexOutOfRange { what: "segment end", index: j, len: n });
    }
    if i >= j {
        return Err(crate::LteError::IndexOutOfRange { what: "segment start (needs start < end)", index: i, len: j });
    }
    Ok(affine_condition_unchecked(points_nx3, i, j))
}
