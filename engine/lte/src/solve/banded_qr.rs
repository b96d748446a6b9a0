//! Row-wise square-root-free Givens QR of a sparse matrix with small bandwidth (George & Heath
//! row ordering, Gentleman's square-root-free rotations).
//!
//! This is the weight-aware accurate scheme for the weighted LTE solve (2.4): orthogonal
//! transformations never form `A^T A`, so a weight `omega = 1e6` enters `R` as `omega`, not as
//! `omega^2`, and the accuracy is that of a QR factorization (`cond(A)`, not `cond(A)^2`).
//!
//! Every row `a_r` with support `[c, c + w)` is rotated into the upper-triangular band `R`
//! (upper bandwidth `bw = max_r (w_r - 1)`); rows are processed in order of their first column,
//! so a row meets at most `bw + 1` pivots before it is placed.
//!
//! **Representation** (Gentleman 1973, "Least squares computations by Givens transformations
//! without square roots", the scheme of the AS 75 / AS 274 regression algorithms):
//! `R = S D^{1/2} R_bar` with `R_bar` unit upper triangular, `D = diag(d_j)`, `d_j = R_jj^2`
//! and signs `S`; an incoming row is carried as `sqrt(delta) [w_0, w_1, ..]` (`delta = 1` at the
//! start). Rotating it into pivot row `j` (the Givens rotation with `c = sqrt(d_j) / h`,
//! `s = sqrt(delta) w_0 / h`, `h^2 = d_j + delta w_0^2`) becomes
//!
//! ```text
//! d_j' = d_j + delta w_0^2,   sbar = delta w_0 / d_j',   delta' = delta d_j / d_j',
//! w_k' = w_k - w_0 rbar_jk,   rbar_jk' = rbar_jk + sbar w_k'          (k = 1..bw)
//! ```
//!
//! and a row placed into an empty pivot sets `d_j = delta w_0^2`, `rbar_j = w / w_0`. The chain
//! from one rotation to the next is one fused multiply-add for `w_0'` and one division for
//! `delta'`: no square root, which halves the latency of the factorization against classical
//! Givens (the factorization is latency bound: each rotation feeds the next).
//!
//! The steps are recorded (`w_0` and `sbar` per rotation, `1 / w_0` per placement) so a new
//! right-hand side `b` is transformed by replaying them (`b' = b - w_0 y_j`,
//! `y_j += sbar b'`; placement `y_j = b / w_0`), after which `R_bar x = y` is a division-free
//! unit band back substitution. That is the replanning path: no factorization, no allocation.
//! Cost: factorization `O(rows * bw)` per pivot met, solve `O(rows * bw * m)`.

use crate::error::{LteError, Result};
use crate::rows::RowSystem;
use crate::solve::givens::{is_noise, norm2, rescale, rotate};

/// One recorded step of `Q^T` at the current pivot `j` (see the module doc): a rotation
/// (`s` finite; advances `j`), a placement (`s == PLACE`; the row becomes pivot row `j`, `a`
/// is `1 / w_0`) or a rescaling of the carried row by `a` (`s == RESCALE`; `j` unchanged).
/// A skipped zero pivot is the identity rotation `a = s = 0`.
#[derive(Debug, Clone, Copy)]
struct Op {
    a: f64,
    s: f64,
}

/// `s` of a placement step.
const PLACE: f64 = f64::INFINITY;
/// `s` of a rescaling step.
const RESCALE: f64 = f64::NEG_INFINITY;
/// Pivots with `d_j <= RANK_TOL * max_j d_j` (i.e. `|R_jj| <= 1e-13 max |R_jj|`) count as
/// undetermined.
const RANK_TOL: f64 = 1e-26;

/// A factorization `A = Q S D^{1/2} R_bar` kept as `R_bar` and `D` (band) plus the replayable
/// steps of `Q^T`.
#[derive(Debug, Clone)]
pub struct BandedQr {
    n: usize,
    bw: usize,
    m: usize,
    /// Row `j` at `r[j * (bw + 1)..]`: `d_j` at offset 0, `rbar(j, j + k)` at offset `k`.
    r: Vec<f64>,
    /// Rows in processing order, with their ops in `ops[op_ptr[k]..op_ptr[k + 1]]`, starting
    /// at pivot `row_j0[k]`.
    order: Vec<u32>,
    ops: Vec<Op>,
    op_ptr: Vec<u32>,
    row_j0: Vec<u32>,
    /// Scratch for the general-`m` solve: one row right-hand side `(m,)`.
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
        let mut qr = Self::empty();
        qr.refactor(sys, point_of)?;
        Ok(qr)
    }

    /// A factorization with no storage yet, to be filled by [`BandedQr::refactor`].
    pub fn empty() -> Self {
        Self {
            n: 0,
            bw: 0,
            m: 0,
            r: Vec::new(),
            order: Vec::new(),
            ops: Vec::new(),
            op_ptr: Vec::new(),
            row_j0: Vec::new(),
            b: Vec::new(),
            count: Vec::new(),
            used: Vec::new(),
            w: Vec::new(),
        }
    }

    /// Factorizes a new row system in place, reusing this factorization's storage (no fresh
    /// pages when the sizes stay alike). On error the previous factorization is lost.
    pub fn refactor(&mut self, sys: &RowSystem, point_of: &dyn Fn(usize) -> usize) -> Result<()> {
        self.refactor_with_bandwidth(sys, super::lsq::bandwidth(sys), point_of)
    }

    /// [`BandedQr::refactor`] with the system's bandwidth already known (must be exact or
    /// larger).
    pub(crate) fn refactor_with_bandwidth(&mut self, sys: &RowSystem, bw: usize, point_of: &dyn Fn(usize) -> usize) -> Result<()> {
        let n = sys.ncols;
        let nrows = sys.nrows();
        let w1 = bw + 1;
        self.sort_rows(sys);
        // No zero fill: every row of `R` is written by a placement before it is read (`used`),
        // and an unplaced row fails the factorization below.
        self.r.resize(n * w1, 0.0);
        reset(&mut self.used, n, false);
        self.ops.clear();
        self.ops.reserve(nrows * 2 + 16);
        self.op_ptr.clear();
        self.op_ptr.reserve(nrows + 1);
        self.op_ptr.push(0u32);
        self.row_j0.clear();
        self.row_j0.reserve(nrows);
        match w1 {
            1 => self.factor_fixed::<1>(sys),
            2 => self.factor_fixed::<2>(sys),
            3 => self.factor_fixed::<3>(sys),
            4 => self.factor_fixed::<4>(sys),
            5 => self.factor_fixed::<5>(sys),
            _ => {
                reset(&mut self.w, w1, 0.0);
                self.factor_dyn(sys, w1)
            }
        }
        let max_d = (0..n).filter(|&j| self.used[j]).map(|j| self.r[j * w1]).fold(0.0, f64::max);
        for j in 0..n {
            let d = self.r[j * w1];
            if !self.used[j] || d.is_nan() || d <= RANK_TOL * max_d {
                // Leave an empty factorization behind: `solve` then does nothing.
                self.n = 0;
                self.order.clear();
                self.op_ptr.truncate(1);
                self.row_j0.clear();
                return Err(LteError::Underdetermined { column: j, point: point_of(j) });
            }
        }
        self.n = n;
        self.bw = bw;
        self.m = sys.m;
        reset(&mut self.b, sys.m, 0.0);
        Ok(())
    }

    /// Stable counting sort of the rows by their first column into `order`.
    fn sort_rows(&mut self, sys: &RowSystem) {
        let n = sys.ncols;
        let nrows = sys.nrows();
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
    }

    /// The factorization loop for a compile-time row width `W = bw + 1` (window in registers).
    fn factor_fixed<const W: usize>(&mut self, sys: &RowSystem) {
        let n = sys.ncols;
        let (r, _) = self.r.as_chunks_mut::<W>();
        let (used, ops) = (&mut self.used, &mut self.ops);
        for &row in &self.order {
            let (cols, vals) = sys.row(row as usize);
            let mut j = cols[0];
            self.row_j0.push(j as u32);
            let mut w = [0.0; W];
            for (&c, &v) in cols.iter().zip(vals) {
                w[c - j] = v;
            }
            let mut delta = 1.0;
            let size2 = norm2(&w[..]);
            while j < n {
                let w0 = w[0];
                if w0 == 0.0 {
                    if w.iter().all(|&x| x == 0.0) {
                        break;
                    }
                    w.copy_within(1.., 0);
                    w[W - 1] = 0.0;
                    ops.push(Op { a: 0.0, s: 0.0 });
                    j += 1;
                    continue;
                }
                let rj = &mut r[j];
                if !used[j] {
                    let pivot = delta * w0 * w0;
                    if is_noise(pivot, &w, delta, size2) {
                        break;
                    }
                    let inv = 1.0 / w0;
                    rj[0] = pivot;
                    for k in 1..W {
                        rj[k] = w[k] * inv;
                    }
                    used[j] = true;
                    ops.push(Op { a: inv, s: PLACE });
                    break;
                }
                let (a, s) = rotate(rj, &mut w, &mut delta);
                ops.push(Op { a, s });
                j += 1;
                if let Some(sc) = rescale(&mut w, &mut delta) {
                    ops.push(Op { a: sc, s: RESCALE });
                }
            }
            self.op_ptr.push(ops.len() as u32);
        }
    }

    /// The factorization loop for any row width `w1` (window in `self.w`).
    fn factor_dyn(&mut self, sys: &RowSystem, w1: usize) {
        let n = sys.ncols;
        let (r, used, ops, w) = (&mut self.r, &mut self.used, &mut self.ops, &mut self.w);
        for &row in &self.order {
            let (cols, vals) = sys.row(row as usize);
            let mut j = cols[0];
            self.row_j0.push(j as u32);
            w.iter_mut().for_each(|x| *x = 0.0);
            for (&c, &v) in cols.iter().zip(vals) {
                w[c - j] = v;
            }
            let mut delta = 1.0;
            let size2 = norm2(&w[..]);
            while j < n {
                let w0 = w[0];
                if w0 == 0.0 {
                    if w.iter().all(|&x| x == 0.0) {
                        break;
                    }
                    w.copy_within(1.., 0);
                    w[w1 - 1] = 0.0;
                    ops.push(Op { a: 0.0, s: 0.0 });
                    j += 1;
                    continue;
                }
                let rj = &mut r[j * w1..(j + 1) * w1];
                if !used[j] {
                    let pivot = delta * w0 * w0;
                    if is_noise(pivot, w, delta, size2) {
                        break;
                    }
                    let inv = 1.0 / w0;
                    rj[0] = pivot;
                    for k in 1..w1 {
                        rj[k] = w[k] * inv;
                    }
                    used[j] = true;
                    ops.push(Op { a: inv, s: PLACE });
                    break;
                }
                let (a, s) = rotate(rj, w, &mut delta);
                ops.push(Op { a, s });
                j += 1;
                if let Some(sc) = rescale(w, &mut delta) {
                    ops.push(Op { a: sc, s: RESCALE });
                }
            }
            self.op_ptr.push(ops.len() as u32);
        }
    }

    /// Least-squares solution `x = argmin ||A x - rhs||` per dimension. `rhs` is row-major
    /// `(rows, m)` in the row order of the factorized system, `x` row-major `(n, m)`; `x` also
    /// holds the transformed right-hand side `y` during the solve. Allocation free.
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
        let (rhs, _) = rhs.as_chunks::<M>();
        let (y, _) = x.as_chunks_mut::<M>();
        let mut begin = 0usize;
        for ((&row, &end), &j0) in self.order.iter().zip(&self.op_ptr[1..]).zip(&self.row_j0) {
            let mut b = rhs[row as usize];
            let mut j = j0 as usize;
            for op in &self.ops[begin..end as usize] {
                if op.s == PLACE {
                    y[j] = b.map(|v| v * op.a);
                } else if op.s == RESCALE {
                    b.iter_mut().for_each(|v| *v *= op.a);
                } else {
                    let yj = &mut y[j];
                    for k in 0..M {
                        let bk = b[k] - op.a * yj[k];
                        yj[k] += op.s * bk;
                        b[k] = bk;
                    }
                    j += 1;
                }
            }
            begin = end as usize;
        }
        let w1 = self.bw + 1;
        for j in (0..self.n).rev() {
            let rj = &self.r[j * w1..(j + 1) * w1];
            let mut acc = y[j];
            for k in 1..=self.bw.min(self.n - 1 - j) {
                let (rjk, xk) = (rj[k], y[j + k]);
                for dd in 0..M {
                    acc[dd] -= rjk * xk[dd];
                }
            }
            y[j] = acc;
        }
    }

    /// `solve` for any dimension.
    fn solve_dyn(&mut self, rhs: &[f64], x: &mut [f64]) {
        let (m, w1) = (self.m, self.bw + 1);
        for (k, &row) in self.order.iter().enumerate() {
            let row = row as usize;
            self.b.copy_from_slice(&rhs[row * m..(row + 1) * m]);
            let ops = &self.ops[self.op_ptr[k] as usize..self.op_ptr[k + 1] as usize];
            let mut j = self.row_j0[k] as usize;
            for op in ops {
                let yj = &mut x[j * m..(j + 1) * m];
                if op.s == PLACE {
                    for (a, &b) in yj.iter_mut().zip(self.b.iter()) {
                        *a = b * op.a;
                    }
                } else if op.s == RESCALE {
                    self.b.iter_mut().for_each(|v| *v *= op.a);
                } else {
                    for (a, b) in yj.iter_mut().zip(self.b.iter_mut()) {
                        let bk = *b - op.a * *a;
                        *a += op.s * bk;
                        *b = bk;
                    }
                    j += 1;
                }
            }
        }
        for j in (0..self.n).rev() {
            let rj = &self.r[j * w1..(j + 1) * w1];
            let kmax = self.bw.min(self.n - 1 - j);
            for dd in 0..m {
                let mut s = x[j * m + dd];
                for k in 1..=kmax {
                    s -= rj[k] * x[(j + k) * m + dd];
                }
                x[j * m + dd] = s;
            }
        }
    }

    /// Solves the normal equations `(A^T A) X = B = R_bar^T D R_bar X` in place for `B`
    /// row-major `(n, k)`: forward with `R_bar^T`, scale by `D^{-1}`, back with `R_bar`.
    /// Allocation free.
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
                b[j * k + d] = s;
            }
        }
        for j in 0..n {
            let inv = 1.0 / self.r[j * w1];
            b[j * k..(j + 1) * k].iter_mut().for_each(|v| *v *= inv);
        }
        for j in (0..n).rev() {
            let kmax = bw.min(n - 1 - j);
            for d in 0..k {
                let mut s = b[j * k + d];
                for q in 1..=kmax {
                    s -= self.r[j * w1 + q] * b[(j + q) * k + d];
                }
                b[j * k + d] = s;
            }
        }
    }
}

/// `v <- [value; len]` reusing the allocation.
fn reset<T: Clone>(v: &mut Vec<T>, len: usize, value: T) {
    v.clear();
    v.resize(len, value);
}
