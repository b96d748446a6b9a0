//! Sparse linear rows with an `m`-wide right-hand side: the common currency of all LTE systems.

/// A list of sparse rows `a_r^T x = b_r` where `x` has `ncols` unknowns per dimension and each
/// right-hand side `b_r` has `m` entries (one per spatial dimension; LTE solves the dimensions
/// independently with one shared matrix, thesis Sec. 2.4).
#[derive(Debug, Clone, Default)]
pub struct RowSystem {
    pub(crate) ncols: usize,
    pub(crate) m: usize,
    pub(crate) row_ptr: Vec<usize>,
    pub(crate) cols: Vec<usize>,
    pub(crate) vals: Vec<f64>,
    /// Row-major `(rows, m)`.
    pub(crate) rhs: Vec<f64>,
    /// Largest `last column - first column` over the rows.
    max_span: usize,
}

impl RowSystem {
    pub(crate) fn new(ncols: usize, m: usize) -> Self {
        Self { ncols, m, row_ptr: vec![0], cols: Vec::new(), vals: Vec::new(), rhs: Vec::new(), max_span: 0 }
    }

    /// Empties the system for `ncols` unknowns and `m` dimensions, keeping the storage.
    pub(crate) fn clear(&mut self, ncols: usize, m: usize) {
        self.ncols = ncols;
        self.m = m;
        self.row_ptr.clear();
        self.row_ptr.push(0);
        self.cols.clear();
        self.vals.clear();
        self.rhs.clear();
        self.max_span = 0;
    }

    /// Reserves room for `rows` more rows with `nnz` more entries (`Vec::reserve` semantics).
    pub(crate) fn reserve(&mut self, rows: usize, nnz: usize) {
        self.row_ptr.reserve(rows);
        self.cols.reserve(nnz);
        self.vals.reserve(nnz);
        self.rhs.reserve(rows * self.m);
    }

    /// Appends a row; entries must have ascending, distinct columns.
    pub(crate) fn push(&mut self, entries: impl IntoIterator<Item = (usize, f64)>, rhs: &[f64]) {
        debug_assert_eq!(rhs.len(), self.m);
        self.push_with_rhs(entries, |d| rhs[d]);
    }

    /// Appends a row whose right-hand side entry `d` is `rhs_of(d)`; entries must have
    /// ascending, distinct columns.
    #[inline]
    pub(crate) fn push_with_rhs(&mut self, entries: impl IntoIterator<Item = (usize, f64)>, rhs_of: impl Fn(usize) -> f64) {
        let start = self.cols.len();
        for (c, v) in entries {
            debug_assert!(c < self.ncols);
            self.cols.push(c);
            self.vals.push(v);
        }
        if let (Some(&first), Some(&last)) = (self.cols.get(start), self.cols.last()) {
            self.max_span = self.max_span.max(last - first);
        }
        self.row_ptr.push(self.cols.len());
        for d in 0..self.m {
            self.rhs.push(rhs_of(d));
        }
    }

    /// Appends the row with values `vals` on the unknowns `col_of(first + j)` (`col_of`
    /// increasing) and right-hand side entries `rhs_of(d)`: the operator-row fast path.
    #[inline]
    pub(crate) fn push_mapped(&mut self, first: usize, vals: &[f64], col_of: impl Fn(usize) -> usize, rhs_of: impl Fn(usize) -> f64) {
        let Some(last) = (first + vals.len()).checked_sub(1) else {
            return;
        };
        self.max_span = self.max_span.max(col_of(last) - col_of(first));
        self.cols.extend((first..=last).map(col_of));
        self.vals.extend(vals.iter().copied());
        self.row_ptr.push(self.cols.len());
        for d in 0..self.m {
            self.rhs.push(rhs_of(d));
        }
    }

    /// Upper bandwidth: the widest row support minus one (0 for no rows).
    pub(crate) fn bandwidth(&self) -> usize {
        self.max_span
    }

    /// Number of rows.
    pub(crate) fn nrows(&self) -> usize {
        self.row_ptr.len() - 1
    }

    /// Columns and values of row `r`.
    pub(crate) fn row(&self, r: usize) -> (&[usize], &[f64]) {
        let (a, b) = (self.row_ptr[r], self.row_ptr[r + 1]);
        (&self.cols[a..b], &self.vals[a..b])
    }

    /// Residual `sum_r ||a_r^T X - b_r||^2` for `X` row-major `(ncols, m)`.
    pub(crate) fn residual_sq(&self, x: &[f64]) -> f64 {
        let m = self.m;
        let mut e = 0.0;
        for r in 0..self.nrows() {
            let (c, v) = self.row(r);
            for d in 0..m {
                let mut s = -self.rhs[r * m + d];
                for (&cc, &vv) in c.iter().zip(v) {
                    s += vv * x[cc * m + d];
                }
                e += s * s;
            }
        }
        e
    }
}
