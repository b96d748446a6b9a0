//! Row-wise Givens QR of a sparse matrix with small bandwidth (George & Heath ordering).
//!
//! This is the weight-aware accurate scheme for the weighted LTE solve (2.4): orthogonal
//! transformations never form `A^T A`, so a weight `omega = 1e6` enters `R` as `omega`, not as
//! `omega^2`, and the accuracy is that of a QR factorization (`cond(A)`, not `cond(A)^2`).
//! Every row `a_r` with support `[c, c + w)` is rotated into the upper-triangular band `R`
//! (upper bandwidth `bw = max_r (w_r - 1)`); the Givens rotations are recorded so a new
//! right-hand side is transformed by replaying them (`Q^T b`) followed by back substitution,
//! which is the replanning path: no factorization and no allocation.
//! Cost: factorization `O(rows * bw^2)`, solve `O(rows * bw * m)`.

use crate::error::{LteError, Result};
use crate::rows::RowSystem;

/// One recorded step of `Q^T` at the current pivot `j`: rotate (`d_j`, row rhs) by
/// `[c s; -s c]`, or, when `c` is the marker [`PLACE`], the row becomes row `j` of `R` (its rhs
/// becomes `d_j`). Every step advances `j` by one (a skipped zero pivot is an identity
/// rotation), so `j` is implicit: a row's steps start at `row_j0[k]`.
#[derive(Debug, Clone, Copy)]
struct Op {
    c: f64,
    s: f64,
}

/// `c` of a placement step (rotations have `|c| <= 1`).
const PLACE: f64 = 2.0;

/// A factorization `A = Q R` kept as `R` (band) plus the replayable rotations `Q^T`.
#[derive(Debug, Clone)]
pub struct BandedQr {
    n: usize,
    bw: usize,
    m: usize,
    /// `R(j, j + k)` at `r[j * (bw + 1) + k]`.
    r: Vec<f64>,
    /// Rows in processing order, with their ops in `ops[op_ptr[k]..op_ptr[k + 1]]`.
    order: Vec<u32>,
    ops: Vec<Op>,
    op_ptr: Vec<u32>,
    row_j0: Vec<u32>,
    /// Scratch: transformed rhs `(n, m)` and one row rhs `(m,)`.
    d: Vec<f64>,
    b: Vec<f64>,
    /// Factorization scratch kept for `refactor`: row counts, used pivots, the row window.
    count: Vec<u32>,
    used: Vec<bool>,
    w: Vec<f64>,
}

impl BandedQr {
    /// Factorizes the rows of `sys`. `point_of(column)` names the sampling point of an unknown
    /// for error messages. Fails with `Underdetermined` if a column is not determined.
    pub fn factor(sys: &RowSystem, point_of: &dyn Fn(usize) -> usize) -> Result<Self> {
        let mut qr = Self {
            n: 0,
            bw: 0,
            m: 0,
            r: Vec::new(),
            order: Vec::new(),
            ops: Vec::new(),
            op_ptr: Vec::new(),
            row_j0: Vec::new(),
            d: Vec::new(),
            b: Vec::new(),
            count: Vec::new(),
            used: Vec::new(),
            w: Vec::new(),
        };
        qr.refactor(sys, point_of)?;
        Ok(qr)
    }

    /// Factorizes a new row system in place, reusing this factorization's storage (no fresh
    /// pages when the sizes stay alike). On error the previous factorization is lost.
    pub fn refactor(&mut self, sys: &RowSystem, point_of: &dyn Fn(usize) -> usize) -> Result<()> {
        self.refactor_with_bandwidth(sys, super::lsq::bandwidth(sys), point_of)
    }

    /// [`BandedQr::refactor`] with the system's bandwidth already known (must be exact or
    /// larger).
    pub(crate) fn refactor_with_bandwidth(
        &mut self,
        sys: &RowSystem,
        bw: usize,
        point_of: &dyn Fn(usize) -> usize,
    ) -> Result<()> {
        let n = sys.ncols;
        let nrows = sys.nrows();
        let w1 = bw + 1;
        // Stable counting sort of the rows by their first column.
        reset(&mut self.count, n + 1, 0u32);
        let count = &mut self.count;
        for r in 0..nrows {
            if let Some(&c) = sys.row(r).0.first() {
                count[c + 1] += 1;
            }
        }
        for c in 0..n {
            count[c + 1] += count[c];
        }
        reset(&mut self.order, count[n] as usize, 0u32);
        for r in 0..nrows {
            if let Some(&c) = sys.row(r).0.first() {
                self.order[count[c] as usize] = r as u32;
                count[c] += 1;
            }
        }
        // No zero fill: every row of `R` is written by a placement before it is read (`used`),
        // and an unplaced row fails the factorization below.
        self.r.resize(n * w1, 0.0);
        reset(&mut self.used, n, false);
        reset(&mut self.w, w1, 0.0);
        let (r, used, w) = (&mut self.r, &mut self.used, &mut self.w);
        let ops = &mut self.ops;
        ops.clear();
        ops.reserve(nrows * 3);
        self.op_ptr.clear();
        self.op_ptr.push(0u32);
        self.row_j0.clear();
        for &row in &self.order {
            let (cols, vals) = sys.row(row as usize);
            let mut j = cols[0];
            self.row_j0.push(j as u32);
            w.iter_mut().for_each(|x| *x = 0.0);
            for (&c, &v) in cols.iter().zip(vals) {
                w[c - j] = v;
            }
            while j < n {
                if w[0] == 0.0 {
                    if w.iter().all(|&x| x == 0.0) {
                        break;
                    }
                    shift_left(w);
                    ops.push(Op { c: 1.0, s: 0.0 });
                    j += 1;
                    continue;
                }
                let rj = &mut r[j * w1..(j + 1) * w1];
                if !used[j] {
                    for (a, &b) in rj.iter_mut().zip(w.iter()) {
                        *a = b;
                    }
                    used[j] = true;
                    ops.push(Op { c: PLACE, s: 0.0 });
                    break;
                }
                // No overflow risk at LTE magnitudes; avoids the slow libm hypot.
                let h = (rj[0] * rj[0] + w[0] * w[0]).sqrt();
                let (c, s) = (rj[0] / h, w[0] / h);
                // Rotate and shift the window left in one pass (entry 0 of w becomes 0).
                rj[0] = c * rj[0] + s * w[0];
                for k in 1..w1 {
                    let (a, b) = (rj[k], w[k]);
                    rj[k] = c * a + s * b;
                    w[k - 1] = -s * a + c * b;
                }
                w[bw] = 0.0;
                ops.push(Op { c, s });
                j += 1;
            }
            self.op_ptr.push(ops.len() as u32);
        }
        let max_diag = (0..n)
            .filter(|&j| used[j])
            .map(|j| r[j * w1].abs())
            .fold(0.0, f64::max);
        for j in 0..n {
            if !used[j] || r[j * w1].abs() <= 1e-13 * max_diag {
                // Leave an empty factorization behind: `solve` then does nothing.
                self.n = 0;
                self.order.clear();
                self.op_ptr.truncate(1);
                self.row_j0.clear();
                return Err(LteError::Underdetermined {
                    column: j,
                    point: point_of(j),
                });
            }
        }
        self.n = n;
        self.bw = bw;
        self.m = sys.m;
        self.d.resize(n * sys.m, 0.0); // zeroed by every solve
        reset(&mut self.b, sys.m, 0.0);
        Ok(())
    }

    /// Least-squares solution `x = argmin ||A x - rhs||` per dimension. `rhs` is row-major
    /// `(rows, m)` in the row order of the factorized system, `x` row-major `(n, m)`.
    /// Allocation free.
    pub fn solve(&mut self, rhs: &[f64], x: &mut [f64]) {
        debug_assert_eq!(x.len(), self.n * self.m);
        match self.m {
            1 => self.solve_fixed::<1>(rhs, x),
            2 => self.solve_fixed::<2>(rhs, x),
            3 => self.solve_fixed::<3>(rhs, x),
            _ => self.solve_dyn(rhs, x),
        }
    }

    /// `solve` for a compile-time dimension `M` (the 1D/2D/3D fast paths).
    fn solve_fixed<const M: usize>(&mut self, rhs: &[f64], x: &mut [f64]) {
        let w1 = self.bw + 1;
        let (d, _) = self.d.as_chunks_mut::<M>();
        let (rhs, _) = rhs.as_chunks::<M>();
        d.iter_mut().for_each(|v| *v = [0.0; M]);
        let mut begin = 0usize;
        for ((&row, &end), &j0) in self.order.iter().zip(&self.op_ptr[1..]).zip(&self.row_j0) {
            let mut b = rhs[row as usize];
            for (j, op) in (j0 as usize..).zip(&self.ops[begin..end as usize]) {
                let dj = &mut d[j];
                if op.c == PLACE {
                    *dj = b;
                } else {
                    for k in 0..M {
                        let (x0, y0) = (dj[k], b[k]);
                        dj[k] = op.c * x0 + op.s * y0;
                        b[k] = -op.s * x0 + op.c * y0;
                    }
                }
            }
            begin = end as usize;
        }
        let (xs, _) = x.as_chunks_mut::<M>();
        for j in (0..self.n).rev() {
            let rj = &self.r[j * w1..(j + 1) * w1];
            let mut acc = d[j];
            for (k, &rjk) in rj
                .iter()
                .enumerate()
                .take(self.bw.min(self.n - 1 - j) + 1)
                .skip(1)
            {
                let xk = xs[j + k];
                for dd in 0..M {
                    acc[dd] -= rjk * xk[dd];
                }
            }
            for v in acc.iter_mut() {
                *v /= rj[0];
            }
            xs[j] = acc;
        }
    }

    /// `solve` for any dimension.
    fn solve_dyn(&mut self, rhs: &[f64], x: &mut [f64]) {
        let (m, w1) = (self.m, self.bw + 1);
        self.d.iter_mut().for_each(|v| *v = 0.0);
        for (k, &row) in self.order.iter().enumerate() {
            let row = row as usize;
            self.b.copy_from_slice(&rhs[row * m..(row + 1) * m]);
            let ops = &self.ops[self.op_ptr[k] as usize..self.op_ptr[k + 1] as usize];
            for (j, op) in (self.row_j0[k] as usize..).zip(ops) {
                let dj = &mut self.d[j * m..(j + 1) * m];
                if op.c == PLACE {
                    dj.copy_from_slice(&self.b);
                } else {
                    for (a, b) in dj.iter_mut().zip(self.b.iter_mut()) {
                        let (x0, y0) = (*a, *b);
                        *a = op.c * x0 + op.s * y0;
                        *b = -op.s * x0 + op.c * y0;
                    }
                }
            }
        }
        for j in (0..self.n).rev() {
            let rj = &self.r[j * w1..(j + 1) * w1];
            let kmax = self.bw.min(self.n - 1 - j);
            for dd in 0..m {
                let mut s = self.d[j * m + dd];
                for k in 1..=kmax {
                    s -= rj[k] * x[(j + k) * m + dd];
                }
                x[j * m + dd] = s / rj[0];
            }
        }
    }

    /// Solves the normal equations `(A^T A) X = B = R^T R X` in place for `B` row-major
    /// `(n, k)`: forward with `R^T`, back with `R`. Allocation free.
    pub fn solve_normal_in_place(&self, b: &mut [f64], k: usize) {
        let (n, bw, w1) = (self.n, self.bw, self.bw + 1);
        debug_assert_eq!(b.len(), n * k);
        for j in 0..n {
            let i0 = j.saturating_sub(bw);
            for d in 0..k {
                let mut s = b[j * k + d];
                for i in i0..j {
                    s -= self.r[i * w1 + (j - i)] * b[i * k + d];
                }
                b[j * k + d] = s / self.r[j * w1];
            }
        }
        for j in (0..n).rev() {
            let kmax = bw.min(n - 1 - j);
            for d in 0..k {
                let mut s = b[j * k + d];
                for q in 1..=kmax {
                    s -= self.r[j * w1 + q] * b[(j + q) * k + d];
                }
                b[j * k + d] = s / self.r[j * w1];
            }
        }
    }
}

/// `w <- [w_1, .., w_bw, 0]` (cheaper than `rotate_left` for these short windows).
#[inline]
fn shift_left(w: &mut [f64]) {
    let last = w.len() - 1;
    for k in 0..last {
        w[k] = w[k + 1];
    }
    w[last] = 0.0;
}

/// `v <- [value; len]` reusing the allocation.
fn reset<T: Clone>(v: &mut Vec<T>, len: usize, value: T) {
    v.clear();
    v.resize(len, value);
}
