//! The rows of (2.4) in the order the streamed kernels consume them: operator rows generated
//! from their stencils, constraint rows scaled by `Omega`, one row at a time into a fixed-width
//! window `w` (coefficients from its first column) and right-hand side `b`.

use std::ops::Range;

use crate::error::Result;
use crate::operator::TermRows;

/// The constant stencil of a one-term operator (every finite-difference row, the interior
/// rows of the uniform graph Laplacian), zero-padded to the window `W`: the kernels' fast
/// path generates these rows straight from it, in runs between constraint rows. Row and
/// right-hand side are the ones [`TermRows::row_into`] gives, summed in the same order.
pub(super) struct Stencil<'r, const W: usize> {
    rows: Range<usize>,
    /// `first(i) = i - offset`.
    offset: usize,
    len: usize,
    forward: [f64; W],
    /// The stencil in the mirrored column order.
    backward: [f64; W],
    points: &'r [f64],
    n: usize,
}

impl<'r, const W: usize> Stencil<'r, W> {
    /// `Some` for a single term with a constant stencil that fits the window.
    pub(super) fn of(terms: &[TermRows<'r>]) -> Option<Self> {
        let [term] = terms else { return None };
        let (rows, stencil, offset) = term.constant_rows()?;
        let len = stencil.len();
        if len == 0 || len > W {
            return None;
        }
        let (mut forward, mut backward) = ([0.0; W], [0.0; W]);
        forward[..len].copy_from_slice(stencil);
        for k in 0..len {
            backward[k] = stencil[len - 1 - k];
        }
        let reference = term.reference();
        Some(Self { rows, offset, len, forward, backward, points: reference.points(), n: reference.len() })
    }

    /// Row right-hand side `sum_k s_k p_{first + k}` over the window `W` (zero-padded, so
    /// the sum is the one over the stencil; the runs keep the window inside the points).
    #[inline(always)]
    fn rhs<const M: usize>(&self, first: usize, b: &mut [f64; M]) {
        let (pts, _) = self.points[first * M..(first + W) * M].as_chunks::<M>();
        let mut acc = [0.0; M];
        for (&c, p) in self.forward.iter().zip(pts) {
            for d in 0..M {
                acc[d] += c * p[d];
            }
        }
        *b = acc;
    }
}

/// A stream of the rows of (2.4) in the order a streamed kernel consumes them: the general
/// path ([`RowSource::next`]) and the stencil fast path that may replace it for runs of
/// constant-stencil rows.
pub(super) trait RowSource {
    /// How many of the next rows are stencil rows of `st`, each to be taken with
    /// [`RowSource::stencil_row`] (0: take the next row with [`RowSource::next`]).
    fn stencil_run<const W: usize>(&self, st: &Stencil<'_, W>) -> usize;

    /// The next row, known to be a stencil row, into `w`, `b`; returns its first column (in
    /// the source's column order).
    fn stencil_row<const W: usize, const M: usize>(&mut self, st: &Stencil<'_, W>, w: &mut [f64; W], b: &mut [f64; M]) -> usize;

    /// The next row into `w`, `b`; returns its first column, `None` when done.
    fn next<const W: usize, const M: usize>(&mut self, w: &mut [f64; W], b: &mut [f64; M]) -> Result<Option<usize>>;
}

/// A constraint row: coefficients on increasing sampling points, and its target.
pub(super) type ConstraintRow<'a> = (Vec<(usize, f64)>, &'a [f64]);

/// The rows whose first point is below `limit`, in George-Heath order (by first point,
/// operator rows before constraint rows on ties), in the problem's column order.
pub(super) struct Forward<'s, 'r> {
    terms: &'s [TermRows<'r>],
    cursor: Vec<usize>,
    rows: &'s [ConstraintRow<'r>],
    next_row: usize,
    limit: usize,
    omega: f64,
}

impl<'s, 'r> Forward<'s, 'r> {
    /// `rows`: the constraint rows with first point below `limit`, sorted by first point.
    pub(super) fn new(terms: &'s [TermRows<'r>], rows: &'s [ConstraintRow<'r>], limit: usize, omega: f64) -> Self {
        Self { terms, cursor: vec![0; terms.len()], rows, next_row: 0, limit, omega }
    }
}

impl RowSource for Forward<'_, '_> {
    /// How many of the next rows are stencil rows: before the limit, the next constraint row
    /// and the end of the stencil rows, with their window inside the points.
    #[inline(always)]
    fn stencil_run<const W: usize>(&self, st: &Stencil<'_, W>) -> usize {
        let i = self.cursor[0];
        let mut end = st.rows.end.min(self.limit + st.offset).min((st.n + st.offset + 1).saturating_sub(W));
        if let Some((c, _)) = self.rows.get(self.next_row) {
            // An operator row comes first on a tie (first point <= the constraint's).
            end = end.min(c[0].0 + st.offset + 1);
        }
        if i < st.rows.start { 0 } else { end.saturating_sub(i) }
    }

    /// The next row, known to be a stencil row ([`Forward::stencil_run`] > 0), into `w`, `b`;
    /// returns its first column.
    #[inline(always)]
    fn stencil_row<const W: usize, const M: usize>(&mut self, st: &Stencil<'_, W>, w: &mut [f64; W], b: &mut [f64; M]) -> usize {
        let first = self.cursor[0] - st.offset;
        self.cursor[0] += 1;
        *w = st.forward;
        st.rhs(first, b);
        first
    }

    /// The next row into `w`, `b`; returns its first column, `None` when done.
    #[inline(always)]
    fn next<const W: usize, const M: usize>(&mut self, w: &mut [f64; W], b: &mut [f64; M]) -> Result<Option<usize>> {
        let mut best: Option<(usize, usize)> = None;
        for (t, term) in self.terms.iter().enumerate() {
            let i = self.cursor[t];
            if i < term.len() {
                let f = term.first(i);
                if f < self.limit && best.is_none_or(|(bf, _)| f < bf) {
                    best = Some((f, t));
                }
            }
        }
        let constraint = self.rows.get(self.next_row);
        let take_constraint = match (best, constraint) {
            (None, None) => return Ok(None),
            (Some((f, _)), Some((c, _))) => c[0].0 < f,
            (None, Some(_)) => true,
            (Some(_), None) => false,
        };
        *w = [0.0; W];
        match (take_constraint, best, constraint) {
            (false, Some((f, t)), _) => {
                let i = self.cursor[t];
                self.cursor[t] += 1;
                self.terms[t].row_into::<W, M>(i, w, b)?;
                Ok(Some(f))
            }
            (_, _, Some((c, target))) => {
                self.next_row += 1;
                let j = c[0].0;
                for &(p, v) in c {
                    w[p - j] = self.omega * v;
                }
                for (bd, &t) in b.iter_mut().zip(target.iter()) {
                    *bd = self.omega * t;
                }
                Ok(Some(j))
            }
            _ => Ok(None),
        }
    }
}

/// The rows whose first point is at or above `limit`, in the mirrored column order
/// `c -> n - 1 - c` and in George-Heath order there (by last point, descending): the same
/// kernel then factorizes the end of the trajectory from its last point backwards.
pub(super) struct Backward<'s, 'r> {
    terms: &'s [TermRows<'r>],
    /// Per term: one past the next row index (counting down).
    cursor: Vec<usize>,
    rows: &'s [ConstraintRow<'r>],
    next_row: usize,
    limit: usize,
    n: usize,
    omega: f64,
}

impl<'s, 'r> Backward<'s, 'r> {
    /// `rows`: the constraint rows with first point at or above `limit`, sorted by last point,
    /// descending.
    pub(super) fn new(terms: &'s [TermRows<'r>], rows: &'s [ConstraintRow<'r>], limit: usize, n: usize, omega: f64) -> Self {
        Self { terms, cursor: terms.iter().map(TermRows::len).collect(), rows, next_row: 0, limit, n, omega }
    }
}

impl RowSource for Backward<'_, '_> {
    /// How many of the next rows (counting down) are stencil rows: at or above the limit,
    /// before the next constraint row in this order, inside the stencil rows, with their
    /// window inside the points.
    #[inline(always)]
    fn stencil_run<const W: usize>(&self, st: &Stencil<'_, W>) -> usize {
        let Some(i) = self.cursor[0].checked_sub(1) else {
            return 0;
        };
        if i >= st.rows.end || i + W > st.n + st.offset {
            return 0;
        }
        let mut lowest = st.rows.start.max(self.limit + st.offset);
        if let Some((c, _)) = self.rows.get(self.next_row) {
            // An operator row comes first on a tie (last point >= the constraint's):
            // last(i) = i - offset + len - 1 >= last(c).
            lowest = lowest.max((c[c.len() - 1].0 + st.offset + 1).saturating_sub(st.len));
        }
        if i < lowest { 0 } else { i - lowest + 1 }
    }

    /// The next row, known to be a stencil row ([`Backward::stencil_run`] > 0), mirrored into
    /// `w`, `b`; returns its first mirrored column.
    #[inline(always)]
    fn stencil_row<const W: usize, const M: usize>(&mut self, st: &Stencil<'_, W>, w: &mut [f64; W], b: &mut [f64; M]) -> usize {
        self.cursor[0] -= 1;
        let first = self.cursor[0] - st.offset;
        *w = st.backward;
        st.rhs(first, b);
        self.n - first - st.len
    }

    /// The next row into `w`, `b` (mirrored); returns its first mirrored column.
    #[inline(always)]
    fn next<const W: usize, const M: usize>(&mut self, w: &mut [f64; W], b: &mut [f64; M]) -> Result<Option<usize>> {
        let mut best: Option<(usize, usize)> = None;
        for (t, term) in self.terms.iter().enumerate() {
            let c = self.cursor[t];
            if c > 0 && term.first(c - 1) >= self.limit {
                let l = term.last(c - 1);
                if best.is_none_or(|(bl, _)| l > bl) {
                    best = Some((l, t));
                }
            }
        }
        let constraint = self.rows.get(self.next_row);
        let last_of = |c: &[(usize, f64)]| c[c.len() - 1].0;
        let take_constraint = match (best, constraint) {
            (None, None) => return Ok(None),
            (Some((l, _)), Some((c, _))) => last_of(c) > l,
            (None, Some(_)) => true,
            (Some(_), None) => false,
        };
        *w = [0.0; W];
        match (take_constraint, best, constraint) {
            (false, Some((l, t)), _) => {
                self.cursor[t] -= 1;
                let mut coeffs = [0.0; W];
                let len = self.terms[t].row_into::<W, M>(self.cursor[t], &mut coeffs, b)?;
                for k in 0..len {
                    w[k] = coeffs[len - 1 - k];
                }
                Ok(Some(self.n - 1 - l))
            }
            (_, _, Some((c, target))) => {
                self.next_row += 1;
                let l = last_of(c);
                for &(p, v) in c {
                    w[l - p] = self.omega * v;
                }
                for (bd, &t) in b.iter_mut().zip(target.iter()) {
                    *bd = self.omega * t;
                }
                Ok(Some(self.n - 1 - l))
            }
            _ => Ok(None),
        }
    }
}
