//! Local path properties `L P = Delta` (thesis (2.2)): finite differences of any order
//! (2.6)-(2.10), the graph Laplacian with umbrella weights (Sec. 2.5), and weighted stacking
//! of several operators (2.11).

use crate::error::{LteError, Result, check_weight};
use crate::rows::RowSystem;
use crate::trajectory::Trajectory;

/// Edge weights `w_ij` of the graph Laplacian (Sec. 2.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Umbrella {
    /// `w_ij = 1`: assumes roughly equal edge lengths.
    Uniform,
    /// `w_ij = 1 / l_ij` with `l_ij = ||p_i - p_j||` on the reference path.
    ScaleDependent,
}

/// One local-path-property operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operator {
    /// Forward finite differences of order `k`: row `i` (for `i = 0..n-k`) is
    /// `sum_{j=0..k} (-1)^(k-j) binom(k, j) p_{i+j}`. `k = 0` is the identity `L0` (2.6),
    /// `k = 1` is `L1` (2.8) with rows `p_{i+1} - p_i` (2.7), `k = 2` is `L2` (2.10) with rows
    /// `p_{i+2} - 2 p_{i+1} + p_i` (2.9). Unscaled by `dt`, as in the thesis. Reading: the
    /// thesis draws `L1`/`L2` without boundary rows, so they have `n - k` rows.
    FiniteDifference { order: usize },
    /// Graph Laplacian `L_g`: row `i` is `p_i - sum_{j in N_i} w_ij / (sum_j w_ij) p_j` with
    /// `N_i = {i-1, i+1}` (Sec. 2.5). Boundary rows are first-order (`p_1 - p_2`), interior rows
    /// `p_i - (p_{i-1} + p_{i+1}) / 2` for uniform weights.
    GraphLaplacian(Umbrella),
}

impl Operator {
    /// Minimal number of sampling points the operator needs to produce at least one row.
    pub fn min_points(&self) -> usize {
        match *self {
            Operator::FiniteDifference { order } => order + 1,
            Operator::GraphLaplacian(_) => 2,
        }
    }

    /// Half-width of a row's support (used to size bands).
    pub fn span(&self) -> usize {
        match *self {
            Operator::FiniteDifference { order } => order,
            Operator::GraphLaplacian(_) => 2,
        }
    }
}

/// A weighted stack of operators `L = [W_1 L_1; W_2 L_2; ..]`, `Delta = [W_1 Delta_1; ..]` (2.11).
#[derive(Debug, Clone, PartialEq)]
pub struct OperatorSpec {
    terms: Vec<(Operator, f64)>,
}

impl OperatorSpec {
    /// A single operator with weight 1.
    pub fn single(op: Operator) -> Self {
        Self { terms: vec![(op, 1.0)] }
    }

    /// The thesis default: the uniform graph Laplacian.
    pub fn laplacian() -> Self {
        Self::single(Operator::GraphLaplacian(Umbrella::Uniform))
    }

    /// A weighted stack (2.11). Weights must be finite and > 0; checked when rows are built.
    pub fn stacked(terms: Vec<(Operator, f64)>) -> Self {
        Self { terms }
    }

    /// Adds a term (builder style).
    pub fn with(mut self, op: Operator, weight: f64) -> Self {
        self.terms.push((op, weight));
        self
    }

    /// The terms `(operator, weight)`.
    pub fn terms(&self) -> &[(Operator, f64)] {
        &self.terms
    }

    /// Number of rows and of nonzero entries the stack produces for `n >= min_points` points.
    pub(crate) fn row_counts(&self, n: usize) -> (usize, usize) {
        let (mut rows, mut nnz) = (0, 0);
        for &(op, _) in &self.terms {
            let (r, w) = match op {
                Operator::FiniteDifference { order } => (n.saturating_sub(order), order + 1),
                Operator::GraphLaplacian(_) => (n, 3),
            };
            rows += r;
            nnz += r * w;
        }
        (rows, nnz)
    }

    /// Validates the spec against a trajectory of `n` points.
    pub(crate) fn validate(&self, n: usize) -> Result<()> {
        if self.terms.is_empty() {
            return Err(LteError::InvalidParameter { what: "operator terms", value: 0.0, expected: "at least one operator" });
        }
        for &(op, w) in &self.terms {
            check_weight("operator weight", w)?;
            if n < op.min_points() {
                return Err(LteError::TooFewPoints {
                    what: match op {
                        Operator::FiniteDifference { .. } => "finite-difference operator",
                        Operator::GraphLaplacian(_) => "graph Laplacian",
                    },
                    needed: op.min_points(),
                    n,
                });
            }
        }
        Ok(())
    }

    /// Appends the weighted operator rows of `reference` to `sys` with right-hand side
    /// `Delta = W L P_ref`. Point `i` maps to unknown `col_of(i)` (monotone). For every row the
    /// point span `(first, last)` is pushed to `spans` (where ARAP rotations act).
    ///
    /// Finite differences and the uniform Laplacian have one stencil for every interior row,
    /// computed once; only the scale-dependent Laplacian computes weights per row.
    pub(crate) fn append_rows(
        &self,
        reference: &Trajectory,
        col_of: impl Fn(usize) -> usize,
        sys: &mut RowSystem,
        spans: &mut Vec<(usize, usize)>,
    ) -> Result<()> {
        let n = reference.len();
        self.validate(n)?;
        spans.reserve(self.row_counts(n).0);
        for &(op, w) in &self.terms {
            match op {
                Operator::FiniteDifference { order } => {
                    let coefficient = |j: usize| {
                        let sign = if (order - j).is_multiple_of(2) { 1.0 } else { -1.0 };
                        w * sign * binom(order, j)
                    };
                    // On the stack up to order 15 (no allocation in a refactorization).
                    let mut fixed = [0.0; 16];
                    let heap: Vec<f64>;
                    let stencil: &[f64] = if order < fixed.len() {
                        for (j, c) in fixed.iter_mut().enumerate().take(order + 1) {
                            *c = coefficient(j);
                        }
                        &fixed[..=order]
                    } else {
                        heap = (0..=order).map(coefficient).collect();
                        &heap
                    };
                    for r in 0..n - order {
                        push_stencil(reference, &col_of, sys, r, stencil);
                        spans.push((r, r + order));
                    }
                }
                Operator::GraphLaplacian(umbrella) => {
                    for r in 0..n {
                        let first = r.saturating_sub(1);
                        let last = (r + 1).min(n - 1);
                        let mut row = [0.0; 3];
                        let len = laplacian_row_into(umbrella, reference, r, &mut row)?;
                        row.iter_mut().for_each(|v| *v *= w);
                        push_stencil(reference, &col_of, sys, first, &row[..len]);
                        spans.push((first, last));
                    }
                }
            }
        }
        Ok(())
    }
}

/// Pushes the row with coefficients `stencil` on points `first..first + stencil.len()` and
/// its right-hand side `sum_j stencil_j p_ref(first + j)`.
#[inline]
fn push_stencil(reference: &Trajectory, col_of: &impl Fn(usize) -> usize, sys: &mut RowSystem, first: usize, stencil: &[f64]) {
    let m = reference.dim();
    let pts = &reference.points()[first * m..(first + stencil.len()) * m];
    sys.push_mapped(first, stencil, col_of, |d| {
        let mut acc = 0.0;
        for (j, &v) in stencil.iter().enumerate() {
            acc += v * pts[j * m + d];
        }
        acc
    });
}

/// Binomial coefficient as f64.
pub(crate) fn binom(k: usize, j: usize) -> f64 {
    let mut b = 1.0;
    for t in 0..j {
        b = b * (k - t) as f64 / (t + 1) as f64;
    }
    b
}

/// The rows of one weighted operator term, generated on demand by row index (no matrix is
/// materialized). Row `i` touches the consecutive points `first(i)..=last(i)`; both are
/// non-decreasing in `i`, so rows in index order are in George-Heath order.
pub(crate) struct TermRows<'a> {
    reference: &'a Trajectory,
    op: Operator,
    weight: f64,
    /// Weighted stencil: the finite difference's, or the interior row `w [-1/2, 1, -1/2]` of
    /// the uniform graph Laplacian (no division per row); empty for scale-dependent weights.
    stencil: Vec<f64>,
    nrows: usize,
}

impl<'a> TermRows<'a> {
    /// The rows of every term of `spec` (validated against `reference`).
    pub(crate) fn of(spec: &OperatorSpec, reference: &'a Trajectory) -> Result<Vec<Self>> {
        let n = reference.len();
        spec.validate(n)?;
        Ok(spec
            .terms
            .iter()
            .map(|&(op, weight)| {
                let (stencil, nrows) = match op {
                    Operator::FiniteDifference { order } => (
                        (0..=order)
                            .map(|j| {
                                let sign = if (order - j) % 2 == 0 { 1.0 } else { -1.0 };
                                weight * sign * binom(order, j)
                            })
                            .collect(),
                        n - order,
                    ),
                    Operator::GraphLaplacian(Umbrella::Uniform) => (vec![-0.5 * weight, weight, -0.5 * weight], n),
                    Operator::GraphLaplacian(Umbrella::ScaleDependent) => (Vec::new(), n),
                };
                Self { reference, op, weight, stencil, nrows }
            })
            .collect())
    }

    /// Number of rows of the term.
    #[inline]
    pub(crate) fn len(&self) -> usize {
        self.nrows
    }

    /// First point touched by row `i`.
    #[inline(always)]
    pub(crate) fn first(&self, i: usize) -> usize {
        match self.op {
            Operator::FiniteDifference { .. } => i,
            Operator::GraphLaplacian(_) => i.saturating_sub(1),
        }
    }

    /// Last point touched by row `i`.
    #[inline(always)]
    pub(crate) fn last(&self, i: usize) -> usize {
        match self.op {
            Operator::FiniteDifference { .. } => i + self.stencil.len() - 1,
            // nrows = n for the Laplacian (one row per point).
            Operator::GraphLaplacian(_) => (i + 1).min(self.nrows - 1),
        }
    }

    /// The rows that share one constant stencil, `(rows, stencil, offset)` with
    /// `first(i) = i - offset`: every row of a finite difference (offset 0), the interior rows
    /// `1..n-1` of the uniform graph Laplacian (offset 1); `None` for scale-dependent weights.
    /// The streamed kernels generate these rows without the per-row dispatch of
    /// [`TermRows::row_into`].
    pub(crate) fn constant_rows(&self) -> Option<(std::ops::Range<usize>, &[f64], usize)> {
        match self.op {
            Operator::FiniteDifference { .. } => Some((0..self.nrows, &self.stencil, 0)),
            Operator::GraphLaplacian(Umbrella::Uniform) if self.nrows >= 3 => Some((1..self.nrows - 1, &self.stencil, 1)),
            Operator::GraphLaplacian(_) => None,
        }
    }

    /// The reference trajectory.
    #[inline(always)]
    pub(crate) fn reference(&self) -> &'a Trajectory {
        self.reference
    }

    /// Writes row `i`'s coefficients (on the consecutive points from [`TermRows::first`]) to
    /// `coeffs` (zero-padded to `W`) and its right-hand side `W L p_ref` to `rhs`; returns the
    /// number of coefficients. Fixed sizes (`W` = row window, `M` = dimension) so that the
    /// streamed kernels' per-row work unrolls; the stencil must fit the window.
    #[inline(always)]
    pub(crate) fn row_into<const W: usize, const M: usize>(&self, i: usize, coeffs: &mut [f64; W], rhs: &mut [f64; M]) -> Result<usize> {
        let first = self.first(i);
        let stencil = |coeffs: &mut [f64; W], len: usize| {
            coeffs[..len].copy_from_slice(&self.stencil[..len]);
            len
        };
        let len = match self.op {
            Operator::FiniteDifference { .. } => stencil(coeffs, self.stencil.len()),
            Operator::GraphLaplacian(Umbrella::Uniform) if i > 0 && i + 1 < self.nrows => stencil(coeffs, 3),
            Operator::GraphLaplacian(umbrella) => {
                let mut row = [0.0; 3];
                let len = laplacian_row_into(umbrella, self.reference, i, &mut row)?;
                for (c, r) in coeffs.iter_mut().zip(&row[..len]) {
                    *c = self.weight * r;
                }
                len
            }
        };
        let (pts, _) = self.reference.points()[first * M..(first + len) * M].as_chunks::<M>();
        let mut acc = [0.0; M];
        for (&c, p) in coeffs.iter().zip(pts) {
            for d in 0..M {
                acc[d] += c * p[d];
            }
        }
        *rhs = acc;
        Ok(len)
    }
}

/// Coefficients of row `r` of the graph Laplacian on points `r - 1 ..= r + 1` (clipped at the
/// ends), in ascending point order, into a fixed array; returns their number (2 or 3).
fn laplacian_row_into(umbrella: Umbrella, reference: &Trajectory, r: usize, out: &mut [f64; 3]) -> Result<usize> {
    let n = reference.len();
    let w = |j: usize| -> Result<f64> {
        match umbrella {
            Umbrella::Uniform => Ok(1.0),
            Umbrella::ScaleDependent => {
                let l = reference.distance(r, j);
                if l <= 0.0 {
                    return Err(LteError::InvalidParameter {
                        what: "edge length for scale-dependent umbrella weights",
                        value: l,
                        expected: "distinct consecutive sampling points (l_ij > 0)",
                    });
                }
                Ok(1.0 / l)
            }
        }
    };
    let left = if r > 0 { w(r - 1)? } else { 0.0 };
    let right = if r + 1 < n { w(r + 1)? } else { 0.0 };
    let total = left + right;
    let mut k = 0;
    if r > 0 {
        out[k] = -left / total;
        k += 1;
    }
    out[k] = 1.0;
    k += 1;
    if r + 1 < n {
        out[k] = -right / total;
        k += 1;
    }
    Ok(k)
}
