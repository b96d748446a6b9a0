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
        Self {
            terms: vec![(op, 1.0)],
        }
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
            return Err(LteError::InvalidParameter {
                what: "operator terms",
                value: 0.0,
                expected: "at least one operator",
            });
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
    pub(crate) fn append_rows(
        &self,
        reference: &Trajectory,
        col_of: impl Fn(usize) -> usize,
        sys: &mut RowSystem,
        spans: &mut Vec<(usize, usize)>,
    ) -> Result<()> {
        let n = reference.len();
        self.validate(n)?;
        let m = reference.dim();
        let mut entries: Vec<(usize, f64)> = Vec::with_capacity(8);
        let mut delta = vec![0.0; m];
        spans.reserve(self.row_counts(n).0);
        for &(op, w) in &self.terms {
            let nrows = match op {
                Operator::FiniteDifference { order } => n - order,
                Operator::GraphLaplacian(_) => n,
            };
            for r in 0..nrows {
                entries.clear();
                row_coefficients(op, reference, r, &mut entries)?;
                // Per dimension with a register accumulator (no store-to-load chain).
                let pts = reference.points();
                for (d, dd) in delta.iter_mut().enumerate() {
                    let acc: f64 = entries.iter().map(|&(i, v)| v * pts[i * m + d]).sum();
                    *dd = w * acc;
                }
                sys.push(entries.iter().map(|&(i, v)| (col_of(i), w * v)), &delta);
                spans.push((entries[0].0, entries[entries.len() - 1].0));
            }
        }
        Ok(())
    }
}

/// Binomial coefficient as f64.
pub(crate) fn binom(k: usize, j: usize) -> f64 {
    let mut b = 1.0;
    for t in 0..j {
        b = b * (k - t) as f64 / (t + 1) as f64;
    }
    b
}

/// Coefficients `(point, value)` of row `r` of `op` in ascending point order.
fn row_coefficients(
    op: Operator,
    reference: &Trajectory,
    r: usize,
    out: &mut Vec<(usize, f64)>,
) -> Result<()> {
    let n = reference.len();
    match op {
        Operator::FiniteDifference { order } => {
            for j in 0..=order {
                let sign = if (order - j) % 2 == 0 { 1.0 } else { -1.0 };
                out.push((r + j, sign * binom(order, j)));
            }
            Ok(())
        }
        Operator::GraphLaplacian(umbrella) => {
            let nb: [Option<usize>; 2] = [r.checked_sub(1), (r + 1 < n).then_some(r + 1)];
            let mut ws = [0.0; 2];
            for (k, j) in nb.iter().enumerate() {
                if let Some(j) = *j {
                    ws[k] = match umbrella {
                        Umbrella::Uniform => 1.0,
                        Umbrella::ScaleDependent => {
                            let l = reference.distance(r, j);
                            if l <= 0.0 {
                                return Err(LteError::InvalidParameter {
                                    what: "edge length for scale-dependent umbrella weights",
                                    value: l,
                                    expected: "distinct consecutive sampling points (l_ij > 0)",
                                });
                            }
                            1.0 / l
                        }
                    };
                }
            }
            let total = ws[0] + ws[1];
            if let Some(j) = nb[0] {
                out.push((j, -ws[0] / total));
            }
            out.push((r, 1.0));
            if let Some(j) = nb[1] {
                out.push((j, -ws[1] / total));
            }
            Ok(())
        }
    }
}
