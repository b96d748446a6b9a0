//! Allocation-free kernels of the prioritized IK cascade on *transposed* task Jacobians.
//!
//! A level with `m` task rows and `n` joints keeps `Jt = J^T` (n x m, column-major): every
//! task row is one contiguous column, so the products of the cascade become dot products and
//! axpys of length `n` over contiguous memory (vectorizable), instead of the length-`m`
//! inner loops of the `m x n` layout of [`crate::linalg`] (m is 1-12 for IK levels, n = 40 on
//! the humanoid). The algebra is the same as [`crate::linalg::Wdls`] (3.4) and
//! [`crate::linalg::Projector`]; only the first `ma <= m` columns are used (the active rows
//! of a collision level are packed to the front). Zero parts are skipped through the range
//! `[lo, hi)` of rows that are non-zero in any used column (task Jacobians touch few joints).

use crate::linalg::EPS_REL;

/// Row range `[lo, hi)` outside of which the first `ma` columns of `a` (n x .) are zero;
/// `(0, 0)` when all are zero.
pub fn nonzero_rows(a: &[f64], n: usize, ma: usize) -> (usize, usize) {
    let (mut lo, mut hi) = (n, 0);
    for c in 0..ma {
        let col = &a[c * n..(c + 1) * n];
        if let Some(f) = col.iter().position(|x| *x != 0.0) {
            lo = lo.min(f);
            let l = col.iter().rposition(|x| *x != 0.0).unwrap_or(f);
            hi = hi.max(l + 1);
        }
    }
    if lo >= hi { (0, 0) } else { (lo, hi) }
}

#[inline]
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    // four partial sums: lets the compiler vectorize without reassociation flags
    let (mut s0, mut s1, mut s2, mut s3) = (0.0, 0.0, 0.0, 0.0);
    let n = a.len().min(b.len());
    let (ca, cb) = (a[..n].chunks_exact(4), b[..n].chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        s0 += x[0] * y[0];
        s1 += x[1] * y[1];
        s2 += x[2] * y[2];
        s3 += x[3] * y[3];
    }
    let mut s = (s0 + s1) + (s2 + s3);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

#[inline]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// In-place Cholesky of the `k x k` column-major `a` (lower triangle); `false` if not
/// positive definite.
pub fn cholesky(a: &mut [f64], k: usize) -> bool {
    for j in 0..k {
        let mut d = a[j + j * k];
        for p in 0..j {
            d -= a[j + p * k] * a[j + p * k];
        }
        if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let d = d.sqrt();
        a[j + j * k] = d;
        for i in j + 1..k {
            let mut s = a[i + j * k];
            for p in 0..j {
                s -= a[i + p * k] * a[j + p * k];
            }
            a[i + j * k] = s / d;
        }
    }
    true
}

/// Solves `L L^T x = b` in place, `l` from [`cholesky`] (k x k).
pub fn cholesky_solve(l: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let mut s = b[i];
        for p in 0..i {
            s -= l[i + p * k] * b[p];
        }
        b[i] = s / l[i + i * k];
    }
    for i in (0..k).rev() {
        let mut s = b[i];
        for p in i + 1..k {
            s -= l[p + i * k] * b[p];
        }
        b[i] = s / l[i + i * k];
    }
}

/// `G = A^T A` (ma x ma, column-major, both triangles) of the first `ma` columns of `a`
/// (n x .), over the rows `[lo, hi)`.
fn gram(a: &[f64], n: usize, ma: usize, (lo, hi): (usize, usize), g: &mut [f64]) {
    for c in 0..ma {
        let ac = &a[c * n + lo..c * n + hi];
        for r in c..ma {
            let v = dot(&a[r * n + lo..r * n + hi], ac);
            g[r + c * ma] = v;
            g[c + r * ma] = v;
        }
    }
}

/// Manipulability `w = sqrt(det(J J^T))` (3.5) of the `ma` task rows stored as the columns
/// of `jt` (n x .); `scratch` holds at least `ma^2`. 0 when `J J^T` is singular.
pub fn manipulability_t(jt: &[f64], n: usize, ma: usize, scratch: &mut [f64]) -> f64 {
    let g = &mut scratch[..ma * ma];
    gram(jt, n, ma, nonzero_rows(jt, n, ma), g);
    if !cholesky(g, ma) {
        return 0.0;
    }
    (0..ma).map(|i| g[i + i * ma]).product()
}

/// `bt[:, r] = N jt[:, r]` for the first `ma` columns (`B = J N` transposed; `N` symmetric,
/// n x n column-major), zero entries of `jt` skipped.
pub fn project_rows(n_mat: &[f64], jt: &[f64], n: usize, ma: usize, bt: &mut [f64]) {
    for r in 0..ma {
        let (src, dst) = (&jt[r * n..(r + 1) * n], &mut bt[r * n..(r + 1) * n]);
        dst.fill(0.0);
        for (k, &x) in src.iter().enumerate() {
            if x != 0.0 {
                axpy(dst, x, &n_mat[k * n..(k + 1) * n]);
            }
        }
    }
}

/// Buffers of the WDLS solve (3.4) and the projector update for a level of up to `m` rows.
#[derive(Debug, Clone)]
pub struct LevelSolver {
    g: Vec<f64>,
    jd: Vec<f64>,
    wt: Vec<f64>,
    z: Vec<f64>,
    inv: Vec<f64>,
}

impl LevelSolver {
    /// Buffers for up to `m` task rows and `n` joints.
    pub fn new(m: usize, n: usize) -> LevelSolver {
        LevelSolver { g: vec![0.0; m * m], jd: vec![0.0; n * m], wt: vec![0.0; n * m], z: vec![0.0; m], inv: vec![0.0; n] }
    }

    /// WDLS (3.4) `out = (J^T Wx J + Wq)^-1 J^T Wx rhs` with `J^T` = the first `ma` columns
    /// of `jt` (n x .), in the task-space form `Wq^-1 J^T (J Wq^-1 J^T + Wx^-1)^-1 rhs` and
    /// the [`EPS_REL`] floor on `Wq` (as [`crate::linalg::Wdls::solve`]). `false` if the
    /// system is not positive definite or the result is not finite.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(&mut self, jt: &[f64], n: usize, ma: usize, wx: &[f64], wq: &[f64], rhs: &[f64], out: &mut [f64]) -> bool {
        let range = nonzero_rows(jt, n, ma);
        let (lo, hi) = range;
        let mut tr = 0.0;
        for r in 0..ma {
            let c = &jt[r * n + lo..r * n + hi];
            tr += wx[r] * dot(c, c);
        }
        let floor = EPS_REL * (tr / n.max(1) as f64).max(1e-300);
        // outside the rows [lo, hi) every column of J^T, hence of Wq^-1 J^T, is zero
        for i in lo..hi {
            self.inv[i] = 1.0 / (wq[i] + floor);
        }
        let g = &mut self.g[..ma * ma];
        for c in 0..ma {
            let src = &jt[c * n + lo..c * n + hi];
            let d = &mut self.jd[c * n + lo..c * n + hi];
            for ((d, s), v) in d.iter_mut().zip(src).zip(&self.inv[lo..hi]) {
                *d = s * v;
            }
        }
        for c in 0..ma {
            let dc = &self.jd[c * n + lo..c * n + hi];
            for r in c..ma {
                let v = dot(&jt[r * n + lo..r * n + hi], dc);
                g[r + c * ma] = v;
                g[c + r * ma] = v;
            }
        }
        for i in 0..ma {
            g[i + i * ma] += 1.0 / wx[i];
        }
        self.z[..ma].copy_from_slice(&rhs[..ma]);
        if !cholesky(g, ma) {
            return false;
        }
        cholesky_solve(g, ma, &mut self.z[..ma]);
        out[..n].fill(0.0);
        for c in 0..ma {
            axpy(&mut out[lo..hi], self.z[c], &self.jd[c * n + lo..c * n + hi]);
        }
        out[..n].iter().all(|x| x.is_finite())
    }

    /// `N <- N - B^+ B` with `B^T` = the first `ma` columns of `bt` (already `(J N)^T`) and
    /// `B^+ = B^T (B B^T + eps I)^-1`: with `B B^T + eps I = L L^T`, `B^+ B = W^T W`,
    /// `W = L^-1 B`, a symmetric rank-`ma` downdate of `N` (n x n) over the rows and columns
    /// `[lo, hi)` where `B` is non-zero. `false` on non-finite input (a non-finite `W`; `N` is
    /// finite on entry, as the cascade starts it from the identity).
    pub fn project_out(&mut self, bt: &[f64], n: usize, ma: usize, n_mat: &mut [f64]) -> bool {
        let range = nonzero_rows(bt, n, ma);
        let (lo, hi) = range;
        if lo == hi {
            return true;
        }
        let g = &mut self.g[..ma * ma];
        gram(bt, n, ma, range, g);
        let mean = (0..ma).map(|i| g[i + i * ma]).sum::<f64>() / ma.max(1) as f64;
        let eps = EPS_REL * mean.max(1e-300);
        for i in 0..ma {
            g[i + i * ma] += eps;
        }
        if !cholesky(g, ma) {
            return false;
        }
        // W^T columns: w_i = (b_i - sum_{k<i} L_ik w_k) / L_ii
        for i in 0..ma {
            let (done, rest) = self.wt.split_at_mut(i * n);
            let wi = &mut rest[..n];
            wi[lo..hi].copy_from_slice(&bt[i * n + lo..i * n + hi]);
            for k in 0..i {
                let l = g[i + k * ma];
                axpy(&mut wi[lo..hi], -l, &done[k * n + lo..k * n + hi]);
            }
            let d = 1.0 / g[i + i * ma];
            wi[lo..hi].iter_mut().for_each(|x| *x *= d);
        }
        // a finite N stays finite under a finite downdate: check W (ma x range), not all of N
        for i in 0..ma {
            if !self.wt[i * n + lo..i * n + hi].iter().all(|x| x.is_finite()) {
                return false;
            }
        }
        // N[:, c] -= sum_i w_i w_i[c], c in [lo, hi): the same products in the same order for
        // (r, c) and (c, r), so N stays exactly symmetric
        for c in lo..hi {
            let col = &mut n_mat[c * n + lo..c * n + hi];
            for i in 0..ma {
                let x = self.wt[c + i * n];
                if x != 0.0 {
                    axpy(col, -x, &self.wt[i * n + lo..i * n + hi]);
                }
            }
        }
        true
    }
}
