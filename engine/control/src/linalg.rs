//! Allocation-free dense helpers: in-place Cholesky, the weighted damped least-squares
//! inverse (3.4) and the manipulability measure (3.5).

use nalgebra::DMatrix;

/// Relative floor added to every damping so that the normal equations stay positive
/// definite even with `Wq = 0` (the Moore-Penrose case of (3.4)); 1e-12 of the mean diagonal.
pub const EPS_REL: f64 = 1e-12;

/// Overwrites the lower triangle of the square `a` with its Cholesky factor `L` (`a = L L^T`).
/// Returns `false` when `a` is not (numerically) positive definite. No allocation.
pub fn cholesky_in_place(a: &mut DMatrix<f64>) -> bool {
    let n = a.nrows();
    for j in 0..n {
        let mut d = a[(j, j)];
        for k in 0..j {
            d -= a[(j, k)] * a[(j, k)];
        }
        if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        let d = d.sqrt();
        a[(j, j)] = d;
        for i in j + 1..n {
            let mut s = a[(i, j)];
            for k in 0..j {
                s -= a[(i, k)] * a[(j, k)];
            }
            a[(i, j)] = s / d;
        }
    }
    true
}

/// Solves `L L^T X = B` in place (`b` becomes `X`), `l` from [`cholesky_in_place`].
pub fn cholesky_solve_in_place(l: &DMatrix<f64>, b: &mut DMatrix<f64>) {
    let n = l.nrows();
    for c in 0..b.ncols() {
        for i in 0..n {
            let mut s = b[(i, c)];
            for k in 0..i {
                s -= l[(i, k)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = b[(i, c)];
            for k in i + 1..n {
                s -= l[(k, i)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
    }
}

/// `out = A A^T` without allocating: a sum of outer products of `A`'s (contiguous,
/// column-major) columns, zero columns skipped (task Jacobians are column-sparse).
pub fn aat_to(a: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let (m, n) = a.shape();
    out.fill(0.0);
    let (av, ov) = (a.as_slice(), out.as_mut_slice());
    for k in 0..n {
        let col = &av[k * m..(k + 1) * m];
        if col.iter().all(|x| *x == 0.0) {
            continue;
        }
        for c in 0..m {
            let ac = col[c];
            if ac == 0.0 {
                continue;
            }
            for r in c..m {
                ov[r + c * m] += col[r] * ac;
            }
        }
    }
    for c in 0..m {
        for r in c + 1..m {
            ov[c + r * m] = ov[r + c * m];
        }
    }
}

/// `out = a b` without allocation (nalgebra's `mul_to` hands larger products to
/// `matrixmultiply`, which allocates its packing buffers on every call). Column-major
/// axpy form; zero entries of `b` are skipped, which pays for the sparse null-space
/// projectors and task Jacobians of the IK. Panics on mismatched shapes (internal buffers).
pub fn gemm_into(a: &DMatrix<f64>, b: &DMatrix<f64>, out: &mut DMatrix<f64>) {
    let (m, k) = a.shape();
    let p = b.ncols();
    assert!(b.nrows() == k && out.shape() == (m, p), "gemm_into: shapes {m}x{k} * {}x{p} -> {:?}", b.nrows(), out.shape());
    let (av, bv, ov) = (a.as_slice(), b.as_slice(), out.as_mut_slice());
    for c in 0..p {
        let oc = &mut ov[c * m..(c + 1) * m];
        oc.fill(0.0);
        for kk in 0..k {
            let x = bv[kk + c * k];
            if x == 0.0 {
                continue;
            }
            let ac = &av[kk * m..(kk + 1) * m];
            for r in 0..m {
                oc[r] += ac[r] * x;
            }
        }
    }
}

/// Manipulability `w = sqrt(det(J J^T))` (3.5), computed through the Cholesky factor of
/// `J J^T` in `scratch` (m x m); 0 when `J J^T` is singular. No allocation.
pub fn manipulability(j: &DMatrix<f64>, scratch: &mut DMatrix<f64>) -> f64 {
    aat_to(j, scratch);
    if !cholesky_in_place(scratch) {
        return 0.0;
    }
    (0..scratch.nrows()).map(|i| scratch[(i, i)]).product::<f64>()
}

/// Adaptive damping (3.6): `0` for `w >= w0`, `w1 (1 - w / w0)` below.
pub fn adaptive_damping(w: f64, w0: f64, w1: f64) -> f64 {
    if w >= w0 { 0.0 } else { w1 * (1.0 - w / w0) }
}

/// Buffers for the weighted damped least-squares solve of one task (m rows, n joints).
#[derive(Debug, Clone)]
pub struct Wdls {
    /// `J Wq^-1 J^T + Wx^-1` and then its Cholesky factor (m x m).
    g: DMatrix<f64>,
    /// `Wq^-1 J^T` (n x m).
    jd: DMatrix<f64>,
    /// Right-hand side / solution (m x 1).
    z: DMatrix<f64>,
}

impl Wdls {
    /// Buffers for an `m x n` Jacobian.
    pub fn new(m: usize, n: usize) -> Wdls {
        Wdls { g: DMatrix::zeros(m, m), jd: DMatrix::zeros(n, m), z: DMatrix::zeros(m, 1) }
    }

    /// WDLS / singular-robust inverse (3.4) applied to `xdot`:
    /// `dq = (J^T Wx J + Wq)^-1 J^T Wx xdot` with diagonal `Wx = diag(wx)`,
    /// `Wq = diag(wq)`, written into `out`. `Wx = I, Wq = pi_d I` is DLS (3.3),
    /// `Wq = 0` the pseudoinverse (3.2) (up to the [`EPS_REL`] floor). Computed in task
    /// space through the identity `(J^T Wx J + Wq)^-1 J^T Wx = Wq^-1 J^T (J Wq^-1 J^T + Wx^-1)^-1`
    /// (an m x m instead of an n x n factorization). No allocation.
    /// Returns `false` if the system is not positive definite (non-finite input).
    pub fn solve(&mut self, j: &DMatrix<f64>, wx: &[f64], wq: &[f64], xdot: &[f64], out: &mut [f64]) -> bool {
        let (m, n) = j.shape();
        // floor: EPS_REL of the mean diagonal of J^T Wx J
        let mut tr = 0.0;
        for c in 0..n {
            for r in 0..m {
                tr += wx[r] * j[(r, c)] * j[(r, c)];
            }
        }
        let floor = EPS_REL * (tr / n.max(1) as f64).max(1e-300);
        for r in 0..n {
            let inv = 1.0 / (wq[r] + floor);
            for c in 0..m {
                self.jd[(r, c)] = j[(c, r)] * inv;
            }
        }
        gemm_into(j, &self.jd, &mut self.g);
        for i in 0..m {
            self.g[(i, i)] += 1.0 / wx[i];
            self.z[(i, 0)] = xdot[i];
        }
        if !cholesky_in_place(&mut self.g) {
            return false;
        }
        cholesky_solve_in_place(&self.g, &mut self.z);
        for r in 0..n {
            out[r] = (0..m).map(|c| self.jd[(r, c)] * self.z[(c, 0)]).sum();
        }
        out[..n].iter().all(|x| x.is_finite())
    }
}

/// Buffers for the null-space projector update `N <- N - B^+ B`, `B = J N` (m x n), with the
/// pseudoinverse `B^+ = B^T (B B^T + eps I)^-1` (eps = [`EPS_REL`] of the mean diagonal, so
/// rank-deficient `B` is handled: directions with zero singular value contribute nothing).
///
/// With `B B^T + eps I = L L^T`: `B^+ B = W^T W`, `W = L^-1 B` (one forward substitution per
/// column), so the update is a symmetric rank-m downdate of `N` over the non-zero columns of
/// `B` only (a level's Jacobian touches few joints).
#[derive(Debug, Clone)]
pub struct Projector {
    bbt: DMatrix<f64>,
    t: DMatrix<f64>,
    nz: Vec<usize>,
}

impl Projector {
    /// Buffers for `m` task rows and `n` joints.
    pub fn new(m: usize, n: usize) -> Projector {
        Projector { bbt: DMatrix::zeros(m, m), t: DMatrix::zeros(m, n), nz: Vec::with_capacity(n) }
    }

    /// `n_mat <- n_mat - B^+ B` for `B = b` (already `J N`). Returns `false` on non-finite input.
    pub fn update(&mut self, b: &DMatrix<f64>, n_mat: &mut DMatrix<f64>) -> bool {
        let (m, n) = b.shape();
        aat_to(b, &mut self.bbt);
        let mean = (0..m).map(|i| self.bbt[(i, i)]).sum::<f64>() / m.max(1) as f64;
        let eps = EPS_REL * mean.max(1e-300);
        for i in 0..m {
            self.bbt[(i, i)] += eps;
        }
        if !cholesky_in_place(&mut self.bbt) {
            return false;
        }
        // W = L^-1 B, column by column (column-major, contiguous), non-zero columns only
        self.nz.clear();
        let l = self.bbt.as_slice();
        let (bv, t) = (b.as_slice(), self.t.as_mut_slice());
        for c in 0..n {
            let src = &bv[c * m..(c + 1) * m];
            if src.iter().all(|x| *x == 0.0) {
                continue;
            }
            self.nz.push(c);
            let col = &mut t[c * m..(c + 1) * m];
            for i in 0..m {
                let mut s = src[i];
                for k in 0..i {
                    s -= l[i + k * m] * col[k];
                }
                col[i] = s / l[i + i * m];
            }
        }
        // N -= W^T W over the non-zero columns
        let nv = n_mat.as_mut_slice();
        for (a, &c) in self.nz.iter().enumerate() {
            let wc = &t[c * m..(c + 1) * m];
            for &r in &self.nz[a..] {
                let wr = &t[r * m..(r + 1) * m];
                let mut d = 0.0;
                for i in 0..m {
                    d += wr[i] * wc[i];
                }
                nv[r + c * n] -= d;
                if r != c {
                    nv[c + r * n] -= d;
                }
            }
        }
        nv.iter().all(|x| x.is_finite())
    }
}
