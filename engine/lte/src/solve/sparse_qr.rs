//! General sparse least squares through faer's sparse QR, for row sets that are not banded
//! (e.g. a `Constraint::Linear` row tying the first and the last point: a loop closure makes
//! the band `n` wide, which the banded Givens QR would store densely).
//!
//! STACK.md: faer 0.24 picks a simplicial path that is O(n^2) on LTE matrices (17.7 s at
//! n = 1e5), so the supernodal path is forced. Householder QR: like the banded Givens QR it
//! never forms `A^T A`, so large weights are not squared. It is less accurate than the
//! banded Givens kernel on stiff rows (no row pivoting: measured 4e-6 vs 1e-13 from the exact
//! limit with a 1e8-weighted velocity row), hence only the fallback for non-banded systems.

use crate::error::{LteError, Result};
use crate::rows::RowSystem;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::linalg::qr::{QrRef, QrSymbolicParams, SymbolicQr, factorize_symbolic_qr};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Conj, Mat, Par};

/// A sparse QR factorization of `A` (`rows x n`) kept for repeated solves.
pub struct SparseQr {
    symbolic: SymbolicQr<usize>,
    indices: Vec<usize>,
    values: Vec<f64>,
    nrows: usize,
    n: usize,
    m: usize,
    /// Solve workspace and the `(rows, m)` right-hand side, sized once.
    stack: MemBuffer,
    work: Mat<f64>,
}

impl std::fmt::Debug for SparseQr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SparseQr")
            .field("nrows", &self.nrows)
            .field("ncols", &self.n)
            .field("m", &self.m)
            .field("factor_values", &self.values.len())
            .finish_non_exhaustive()
    }
}

impl SparseQr {
    /// Factorizes the rows of `sys`. Fails with `Underdetermined` when there are fewer rows
    /// than unknowns or an unknown appears in no row.
    pub fn factor(sys: &RowSystem, point_of: &dyn Fn(usize) -> usize) -> Result<Self> {
        let (nrows, n, m) = (sys.nrows(), sys.ncols, sys.m);
        let mut seen = vec![false; n];
        let mut triplets = Vec::with_capacity(sys.cols.len());
        for r in 0..nrows {
            let (c, v) = sys.row(r);
            for (&col, &val) in c.iter().zip(v) {
                seen[col] = true;
                triplets.push(Triplet::new(r, col, val));
            }
        }
        if let Some(col) = seen.iter().position(|s| !s) {
            return Err(LteError::Underdetermined { column: col, point: point_of(col) });
        }
        if nrows < n {
            return Err(LteError::Underdetermined { column: nrows, point: point_of(nrows) });
        }
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(nrows, n, &triplets)
            .map_err(|_| LteError::MalformedConstraint { id: 0, reason: "the sparse matrix could not be assembled" })?;
        let symbolic = factorize_symbolic_qr(
            a.symbolic(),
            QrSymbolicParams { supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL, ..Default::default() },
        )
        .map_err(|_| LteError::Underdetermined { column: 0, point: point_of(0) })?;
        let mut indices = vec![0usize; symbolic.len_idx()];
        let mut values = vec![0.0; symbolic.len_val()];
        {
            let mut buf = MemBuffer::new(symbolic.factorize_numeric_qr_scratch::<f64>(Par::Seq, Default::default()));
            symbolic.factorize_numeric_qr::<f64>(
                &mut indices,
                &mut values,
                a.as_ref(),
                Par::Seq,
                MemStack::new(&mut buf),
                Default::default(),
            );
        }
        let stack = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(m, Par::Seq));
        Ok(Self { symbolic, indices, values, nrows, n, m, stack, work: Mat::zeros(nrows, m) })
    }

    /// Least-squares solution for `rhs` row-major `(rows, m)` into `x` row-major `(n, m)`.
    /// Allocation free. Fails with `Underdetermined` when the solution is not finite
    /// (numerically rank-deficient system).
    pub fn solve(&mut self, rhs: &[f64], x: &mut [f64]) -> Result<()> {
        let m = self.m;
        for r in 0..self.nrows {
            for d in 0..m {
                self.work[(r, d)] = rhs[r * m + d];
            }
        }
        // SAFETY: `indices` and `values` were filled by `factorize_numeric_qr` with this
        // `symbolic` and are not modified afterwards.
        let qr = unsafe { QrRef::new_unchecked(&self.symbolic, &self.indices, &self.values) };
        qr.solve_in_place_with_conj(Conj::No, self.work.as_mut(), Par::Seq, MemStack::new(&mut self.stack));
        for i in 0..self.n {
            for d in 0..m {
                let v = self.work[(i, d)];
                if !v.is_finite() {
                    return Err(LteError::Underdetermined { column: i, point: i });
                }
                x[i * m + d] = v;
            }
        }
        Ok(())
    }
}
