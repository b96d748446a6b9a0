//! The rows of (2.4) in the order the streamed kernels consume them: operator rows generated
//! from their stencils, constraint rows scaled by `Omega`, one row at a time into a fixed-width
//! window `w` (coefficients from its first column) and right-hand side `b`.

use crate::error::Result;
use crate::operator::TermRows;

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
    pub(super) fn new(
        terms: &'s [TermRows<'r>],
        rows: &'s [ConstraintRow<'r>],
        limit: usize,
        omega: f64,
    ) -> Self {
        Self {
            terms,
            cursor: vec![0; terms.len()],
            rows,
            next_row: 0,
            limit,
            omega,
        }
    }

    /// The next row into `w`, `b`; returns its first column, `None` when done.
    #[inline(always)]
    pub(super) fn next<const W: usize, const M: usize>(
        &mut self,
        w: &mut [f64; W],
        b: &mut [f64; M],
    ) -> Result<Option<usize>> {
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
    pub(super) fn new(
        terms: &'s [TermRows<'r>],
        rows: &'s [ConstraintRow<'r>],
        limit: usize,
        n: usize,
        omega: f64,
    ) -> Self {
        Self {
            terms,
            cursor: terms.iter().map(TermRows::len).collect(),
            rows,
            next_row: 0,
            limit,
            n,
            omega,
        }
    }

    /// The next row into `w`, `b` (mirrored); returns its first mirrored column.
    #[inline(always)]
    pub(super) fn next<const W: usize, const M: usize>(
        &mut self,
        w: &mut [f64; W],
        b: &mut [f64; M],
    ) -> Result<Option<usize>> {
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
