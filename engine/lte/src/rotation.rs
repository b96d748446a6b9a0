//! Arun's method (2.17): the best similarity `p_d = c R p_r + t` between two point sets, and the
//! best rotation between two sets of vectors in closed form for 2D/3D (Sec. 2.5: "an optimal
//! rotation R_i is calculated in 2D and 3D using basic geometry, making the use of a SVD
//! obsolete"), with an SVD for general `m`.

use crate::error::{LteError, Result, check_finite};
use nalgebra::DMatrix;

/// A similarity transform `x -> scale * R x + t`; `rotation` is row-major `(m, m)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Similarity {
    pub scale: f64,
    pub rotation: Vec<f64>,
    pub translation: Vec<f64>,
}

/// Full Arun / Umeyama solution of (2.17) for `k` point pairs, `pr`, `pd` row-major `(k, m)`:
/// `Q = 1/k sum (p_r - pbar_r)(p_d - pbar_d)^T = U S V^T`, `R = V S' U^T`,
/// `c = tr(S S') / sigma_s^2`, `t = pbar_d - c R pbar_r` with `S'` preventing reflections.
///
/// Errors: `InvalidDimension` for `m = 0`, `ShapeMismatch` unless both sets hold the same
/// number `k >= 1` of points, `NonFinite` for NaN/inf.
pub fn arun(pr: &[f64], pd: &[f64], m: usize) -> Result<Similarity> {
    check_pairs(pr, pd, m)?;
    let k = pr.len() / m;
    let mut cr = vec![0.0; m];
    let mut cd = vec![0.0; m];
    for i in 0..k {
        for d in 0..m {
            cr[d] += pr[i * m + d] / k as f64;
            cd[d] += pd[i * m + d] / k as f64;
        }
    }
    let mut q = DMatrix::<f64>::zeros(m, m);
    let mut var = 0.0;
    for i in 0..k {
        for a in 0..m {
            let ra = pr[i * m + a] - cr[a];
            var += ra * ra / k as f64;
            for b in 0..m {
                q[(a, b)] += ra * (pd[i * m + b] - cd[b]) / k as f64;
            }
        }
    }
    let svd = q.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let mut sprime = vec![1.0; m];
    if u.determinant() * vt.determinant() < 0.0 {
        sprime[m - 1] = -1.0;
    }
    // R = V S' U^T.
    let mut rot = vec![0.0; m * m];
    for a in 0..m {
        for b in 0..m {
            let mut s = 0.0;
            for j in 0..m {
                s += vt[(j, a)] * sprime[j] * u[(b, j)];
            }
            rot[a * m + b] = s;
        }
    }
    let trace: f64 = (0..m).map(|j| svd.singular_values[j] * sprime[j]).sum();
    let scale = if var > 0.0 { trace / var } else { 1.0 };
    let mut translation = cd.clone();
    for a in 0..m {
        for b in 0..m {
            translation[a] -= scale * rot[a * m + b] * cr[b];
        }
    }
    Ok(Similarity { scale, rotation: rot, translation })
}

/// Validates two row-major `(k, m)` point/vector sets.
fn check_pairs(a: &[f64], b: &[f64], m: usize) -> Result<()> {
    if m == 0 {
        return Err(LteError::InvalidDimension { m });
    }
    if a.is_empty() || !a.len().is_multiple_of(m) {
        return Err(LteError::ShapeMismatch { what: "first point set (k x m, k >= 1)", expected: m * (a.len() / m).max(1), got: a.len() });
    }
    if b.len() != a.len() {
        return Err(LteError::ShapeMismatch { what: "second point set (k x m)", expected: a.len(), got: b.len() });
    }
    check_finite("first point set", a, m)?;
    check_finite("second point set", b, m)
}

/// Best rotation `R` (row-major `(m, m)`, written to `out`) minimizing
/// `sum_i ||b_i - R a_i||^2` for vectors `a`, `b` row-major `(k, m)` (no centring: the inputs
/// are edge vectors, as in ARAP). Closed form for `m = 1, 2` and for `m = 3` with `k <= 2`
/// (the path case, two edges per point); SVD otherwise. Allocation free for `m <= 3, k <= 2`.
///
/// Errors: as [`arun`], plus `ShapeMismatch` when `out` is not `m * m` long.
pub fn best_rotation(a: &[f64], b: &[f64], m: usize, out: &mut [f64]) -> Result<()> {
    check_pairs(a, b, m)?;
    if out.len() != m * m {
        return Err(LteError::ShapeMismatch { what: "rotation output (m x m)", expected: m * m, got: out.len() });
    }
    best_rotation_into(a, b, m, out);
    Ok(())
}

/// [`best_rotation`] without checks (internal hot path; shapes are guaranteed by the caller).
pub(crate) fn best_rotation_into(a: &[f64], b: &[f64], m: usize, out: &mut [f64]) {
    let k = a.len() / m;
    match m {
        1 => out[0] = 1.0,
        2 => rotation_2d(a, b, out),
        3 if k <= 2 => rotation_3d_two(a, b, out),
        _ => rotation_svd(a, b, m, out),
    }
}

/// 2D: `theta = atan2(sum a x b, sum a . b)`.
fn rotation_2d(a: &[f64], b: &[f64], out: &mut [f64]) {
    let (mut sc, mut ss) = (0.0, 0.0);
    for (x, y) in a.chunks_exact(2).zip(b.chunks_exact(2)) {
        sc += x[0] * y[0] + x[1] * y[1];
        ss += x[0] * y[1] - x[1] * y[0];
    }
    let th = if sc == 0.0 && ss == 0.0 { 0.0 } else { ss.atan2(sc) };
    let (s, c) = th.sin_cos();
    out.copy_from_slice(&[c, -s, s, c]);
}

type V3 = [f64; 3];

fn cross(a: V3, b: V3) -> V3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
fn v3(s: &[f64]) -> V3 {
    [s[0], s[1], s[2]]
}

/// Rotation by `theta` about unit axis `u` (Rodrigues), row-major.
pub(crate) fn axis_angle(u: V3, theta: f64) -> [f64; 9] {
    let (s, c) = theta.sin_cos();
    axis_cos_sin(u, c, s)
}

fn mat_vec(r: &[f64; 9], a: V3) -> V3 {
    [r[0] * a[0] + r[1] * a[1] + r[2] * a[2], r[3] * a[0] + r[4] * a[1] + r[5] * a[2], r[6] * a[0] + r[7] * a[1] + r[8] * a[2]]
}

fn mat_mul(x: &[f64; 9], y: &[f64; 9]) -> [f64; 9] {
    let mut z = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            z[i * 3 + j] = (0..3).map(|k| x[i * 3 + k] * y[k * 3 + j]).sum();
        }
    }
    z
}

/// Minimal rotation taking unit `u` to unit `v`.
fn align(u: V3, v: V3) -> [f64; 9] {
    let ax = cross(u, v);
    let s = norm(ax);
    let c = dot(u, v);
    if s < 1e-15 {
        if c > 0.0 {
            return [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        }
        // Half turn about any axis orthogonal to u.
        let t = if u[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
        let w = cross(u, t);
        let nw = norm(w);
        return axis_angle([w[0] / nw, w[1] / nw, w[2] / nw], std::f64::consts::PI);
    }
    axis_angle([ax[0] / s, ax[1] / s, ax[2] / s], s.atan2(c))
}

/// 3D, one or two vector pairs. The optimal rotation maps the plane of the `a_i` onto the plane
/// of the `b_i`, so it takes the unit normal `n_a` to `+n_b` or `-n_b`. For each sign, the
/// frame rotation `R0 = F E^T` (frames `E = [e1, n_a x e1, n_a]` of the `a` pair and
/// `F = [f1, +-(n_b x f1), +-n_b]` of the `b` pair, `e1`, `f1` the first unit vectors) aligns the
/// planes; the best in-plane turn about the target normal has `cos, sin ~ (sum R0 a . b,
/// sum n . (R0 a x b))`. The cheaper candidate wins. Collinear inputs reduce to the minimal
/// rotation between the (sign-matched) directions. No trigonometric functions, no allocation.
fn rotation_3d_two(a: &[f64], b: &[f64], out: &mut [f64]) {
    let k = a.len() / 3;
    let mut av = [[0.0; 3]; 2];
    let mut bv = [[0.0; 3]; 2];
    for i in 0..k {
        av[i] = v3(&a[i * 3..]);
        bv[i] = v3(&b[i * 3..]);
    }
    let (av, bv) = (&av[..k], &bv[..k]);
    let scale_a: f64 = av.iter().map(|x| norm(*x)).sum();
    let scale_b: f64 = bv.iter().map(|x| norm(*x)).sum();
    let ident = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    if scale_a == 0.0 || scale_b == 0.0 {
        out.copy_from_slice(&ident);
        return;
    }
    let na = if k == 2 { cross(av[0], av[1]) } else { [0.0; 3] };
    let nb = if k == 2 { cross(bv[0], bv[1]) } else { [0.0; 3] };
    let tol = 1e-12;
    if norm(na) <= tol * scale_a * scale_a || norm(nb) <= tol * scale_b * scale_b {
        // Rank-one case: dominant direction of a, matched direction of b.
        let i0 = if k == 2 && norm(av[1]) > norm(av[0]) { 1 } else { 0 };
        let ua = unit(av[i0]);
        let mut v = [0.0; 3];
        for (x, y) in av.iter().zip(bv) {
            let p = dot(*x, ua);
            for d in 0..3 {
                v[d] += p * y[d];
            }
        }
        let r = if norm(v) == 0.0 { ident } else { align(ua, unit(v)) };
        out.copy_from_slice(&r);
        return;
    }
    let (na, nb) = (unit(na), unit(nb));
    let e1 = unit(av[0]);
    let e2 = cross(na, e1);
    let f1 = unit(bv[0]);
    let mut best = (f64::INFINITY, ident);
    for sign in [1.0, -1.0] {
        let n = [sign * nb[0], sign * nb[1], sign * nb[2]];
        let f2 = cross(n, f1);
        // R0 = f1 e1^T + f2 e2^T + n na^T.
        let mut r0 = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                r0[i * 3 + j] = f1[i] * e1[j] + f2[i] * e2[j] + n[i] * na[j];
            }
        }
        let (mut sc, mut ss) = (0.0, 0.0);
        for (x, y) in av.iter().zip(bv) {
            let xr = mat_vec(&r0, *x);
            sc += dot(xr, *y);
            ss += dot(n, cross(xr, *y));
        }
        let h = (sc * sc + ss * ss).sqrt();
        let (c, s) = if h > 0.0 { (sc / h, ss / h) } else { (1.0, 0.0) };
        let r = mat_mul(&axis_cos_sin(n, c, s), &r0);
        let cost: f64 = av
            .iter()
            .zip(bv)
            .map(|(x, y)| {
                let z = mat_vec(&r, *x);
                (0..3).map(|d| (y[d] - z[d]).powi(2)).sum::<f64>()
            })
            .sum();
        if cost < best.0 {
            best = (cost, r);
        }
    }
    out.copy_from_slice(&best.1);
}

fn unit(a: V3) -> V3 {
    let n = norm(a);
    [a[0] / n, a[1] / n, a[2] / n]
}

/// Rotation about unit axis `u` with given `cos` and `sin` of the angle (Rodrigues).
fn axis_cos_sin(u: V3, c: f64, s: f64) -> [f64; 9] {
    let t = 1.0 - c;
    [
        c + u[0] * u[0] * t,
        u[0] * u[1] * t - u[2] * s,
        u[0] * u[2] * t + u[1] * s,
        u[1] * u[0] * t + u[2] * s,
        c + u[1] * u[1] * t,
        u[1] * u[2] * t - u[0] * s,
        u[2] * u[0] * t - u[1] * s,
        u[2] * u[1] * t + u[0] * s,
        c + u[2] * u[2] * t,
    ]
}

/// General `m`: Kabsch on `H = sum a_i b_i^T = U S V^T`, `R = V diag(1, .., det) U^T`.
fn rotation_svd(a: &[f64], b: &[f64], m: usize, out: &mut [f64]) {
    let k = a.len() / m;
    let mut h = DMatrix::<f64>::zeros(m, m);
    for i in 0..k {
        for p in 0..m {
            for q in 0..m {
                h[(p, q)] += a[i * m + p] * b[i * m + q];
            }
        }
    }
    let svd = h.svd(true, true);
    let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
    let det = (u.determinant() * vt.determinant()).signum();
    for p in 0..m {
        for q in 0..m {
            let mut s = 0.0;
            for j in 0..m {
                let sj = if j == m - 1 { det } else { 1.0 };
                s += vt[(j, p)] * sj * u[(q, j)];
            }
            out[p * m + q] = s;
        }
    }
}

/// `y = R x` for row-major `(m, m)` `R`.
pub(crate) fn apply(r: &[f64], x: &[f64], y: &mut [f64]) {
    let m = x.len();
    for a in 0..m {
        y[a] = (0..m).map(|b| r[a * m + b] * x[b]).sum();
    }
}
