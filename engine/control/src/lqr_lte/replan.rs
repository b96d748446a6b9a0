//! LTE replanning of a sampled trajectory with pinned samples, the "LTE" half of LQR/LTE
//! (thesis Sec. 3.4.3 and Fig. 3.1; LTE itself is Sec. 2.4, (2.4)).
//!
//! Laplacian coordinates with uniform umbrella weights, `delta_i = x_i - (x_{i-1} + x_{i+1}) / 2`
//! for the interior samples `i = 1..n-2`, taken from the reference. The replanned trajectory
//! minimizes `|L x - delta|^2` subject to the pinned samples `x_j = c_j` (the exact
//! `Omega -> infinity` limit of (2.4): pinned samples are eliminated, which keeps the free
//! system well conditioned, see STACK.md). For a straight reference (`delta = 0`) this is the
//! minimum-acceleration trajectory through the pins (Fig. 3.1).
//!
//! `L^T L` is pentadiagonal: the free system is factored by a banded Cholesky in `O(n)`, once
//! for all `dim` coordinates. Bounds (an obstacle for a 1-D trajectory) are handled by an
//! active set: a sample that violates its bound is pinned at it and the plan re-solved.
//! No allocation after [`LteReplanner::new`].

use crate::error::{ControlError, Result, dim};

/// Replanner over `n` samples of a `dim`-dimensional trajectory (row-major `n x dim`).
#[derive(Debug, Clone)]
pub struct LteReplanner {
    n: usize,
    dim: usize,
    delta: Vec<f64>,
    pinned: Vec<bool>,
    bound_pinned: Vec<bool>,
    value: Vec<f64>,
    /// Band of the (modified) normal matrix: `band[3 i + d]` = entry `(i, i - d)`, d = 0, 1, 2;
    /// after factoring, the Cholesky factor.
    band: Vec<f64>,
    rhs: Vec<f64>,
    out: Vec<f64>,
}

/// Coefficients of row `r` (interior sample `i = r + 1`) of `L` at samples `i-1, i, i+1`.
const ROW: [f64; 3] = [-0.5, 1.0, -0.5];

impl LteReplanner {
    /// From the reference (`n x dim`, row-major, n >= 3, finite).
    pub fn new(reference: &[f64], dim_: usize) -> Result<LteReplanner> {
        if dim_ == 0 || !reference.len().is_multiple_of(dim_) || reference.len() / dim_ < 3 {
            return Err(dim("reference", format!("n * {dim_} values with n >= 3"), reference.len()));
        }
        if reference.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("LTE reference"));
        }
        let n = reference.len() / dim_;
        let mut delta = vec![0.0; n * dim_];
        for i in 1..n - 1 {
            for d in 0..dim_ {
                delta[i * dim_ + d] = reference[i * dim_ + d] - 0.5 * (reference[(i - 1) * dim_ + d] + reference[(i + 1) * dim_ + d]);
            }
        }
        Ok(LteReplanner {
            n,
            dim: dim_,
            delta,
            pinned: vec![false; n],
            bound_pinned: vec![false; n],
            value: vec![0.0; n * dim_],
            band: vec![0.0; 3 * n],
            rhs: vec![0.0; n * dim_],
            out: reference.to_vec(),
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false (n >= 3).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Sample dimension.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Pins sample `i` to `value` (`dim` values).
    pub fn pin(&mut self, i: usize, value: &[f64]) -> Result<()> {
        if i >= self.n {
            return Err(dim("pinned sample index", format!("< {}", self.n), i));
        }
        if value.len() != self.dim {
            return Err(dim("pinned value", self.dim, value.len()));
        }
        if value.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("pinned value"));
        }
        self.pinned[i] = true;
        self.value[i * self.dim..(i + 1) * self.dim].copy_from_slice(value);
        Ok(())
    }

    /// Releases sample `i`.
    pub fn unpin(&mut self, i: usize) {
        if i < self.n {
            self.pinned[i] = false;
        }
    }

    /// Releases every pin.
    pub fn clear_pins(&mut self) {
        self.pinned.fill(false);
    }

    /// The last solution (`n x dim`, row-major); the reference before the first solve.
    pub fn plan(&self) -> &[f64] {
        &self.out
    }

    /// `|L x - delta|` of the last plan (how much of the reference's shape was given up).
    pub fn shape_residual(&self) -> f64 {
        let (n, m) = (self.n, self.dim);
        let mut s = 0.0;
        for i in 1..n - 1 {
            for d in 0..m {
                let lx: f64 = (0..3).map(|k| ROW[k] * self.out[(i - 1 + k) * m + d]).sum();
                s += (lx - self.delta[i * m + d]).powi(2);
            }
        }
        s.sqrt()
    }

    fn is_fixed(&self, i: usize) -> bool {
        self.pinned[i] || self.bound_pinned[i]
    }

    /// Solves with the current pins into [`LteReplanner::plan`]. At least two pinned samples
    /// are needed (the Laplacian ignores lines), else `NotPositiveDefinite`.
    pub fn solve(&mut self) -> Result<&[f64]> {
        self.bound_pinned.fill(false);
        self.solve_pinned()?;
        Ok(&self.out)
    }

    /// Solves with the pins and the bounds `lower_i <= x_i <= upper_i` (1-D trajectories only;
    /// `±inf` where unbounded) by an active set: violating samples are pinned at their bound,
    /// at most `n` passes. Returns how many samples ended at a bound.
    pub fn solve_bounded(&mut self, lower: &[f64], upper: &[f64]) -> Result<usize> {
        if self.dim != 1 {
            return Err(ControlError::Parameter(format!("bounds are for 1-D trajectories; this one has dim {}", self.dim)));
        }
        if lower.len() != self.n || upper.len() != self.n {
            return Err(dim("lower / upper bounds", self.n, format!("{} / {}", lower.len(), upper.len())));
        }
        if lower.iter().chain(upper).any(|x| x.is_nan()) {
            return Err(ControlError::NonFinite("bounds"));
        }
        self.bound_pinned.fill(false);
        let mut active = 0;
        for _ in 0..self.n {
            self.solve_pinned()?;
            let mut added = 0;
            for i in 0..self.n {
                if self.is_fixed(i) {
                    continue;
                }
                let x = self.out[i];
                let b = if x > upper[i] {
                    upper[i]
                } else if x < lower[i] {
                    lower[i]
                } else {
                    continue;
                };
                self.bound_pinned[i] = true;
                self.value[i] = b;
                added += 1;
            }
            if added == 0 {
                return Ok(active);
            }
            active += added;
        }
        Ok(active)
    }

    fn solve_pinned(&mut self) -> Result<()> {
        let (n, m) = (self.n, self.dim);
        let fixed = (0..n).filter(|&i| self.is_fixed(i)).count();
        if fixed < 2 {
            return Err(ControlError::NotPositiveDefinite("LTE replanning with fewer than two pinned samples"));
        }
        // normal matrix L^T L (band) and rhs L^T delta
        self.band.fill(0.0);
        self.rhs.fill(0.0);
        for i in 1..n - 1 {
            for a in 0..3 {
                let ra = i - 1 + a;
                for b in 0..=a {
                    let rb = i - 1 + b; // rb <= ra
                    self.band[3 * ra + (ra - rb)] += ROW[a] * ROW[b];
                }
                for d in 0..m {
                    self.rhs[ra * m + d] += ROW[a] * self.delta[i * m + d];
                }
            }
        }
        // eliminate the fixed samples: move their columns to the rhs, identity rows
        for j in 0..n {
            if !self.is_fixed(j) {
                continue;
            }
            for i in j.saturating_sub(2)..(j + 3).min(n) {
                if i == j || self.is_fixed(i) {
                    continue;
                }
                let nij = if i > j { self.band[3 * i + (i - j)] } else { self.band[3 * j + (j - i)] };
                for d in 0..m {
                    self.rhs[i * m + d] -= nij * self.value[j * m + d];
                }
            }
            for d in 0..3 {
                self.band[3 * j + d] = 0.0;
                if j + d < n && d > 0 {
                    self.band[3 * (j + d) + d] = 0.0;
                }
            }
            self.band[3 * j] = 1.0;
            for d in 0..m {
                self.rhs[j * m + d] = self.value[j * m + d];
            }
        }
        // banded Cholesky, bandwidth 2: N = G G^T
        for i in 0..n {
            for d in (1..3).rev() {
                if d > i {
                    continue;
                }
                let j = i - d;
                // G[i][j] = (N[i][j] - sum_{k < j} G[i][k] G[j][k]) / G[j][j]
                let mut s = self.band[3 * i + d];
                for k in j.saturating_sub(2)..j {
                    if i - k <= 2 {
                        s -= self.band[3 * i + (i - k)] * self.band[3 * j + (j - k)];
                    }
                }
                self.band[3 * i + d] = s / self.band[3 * j];
            }
            let mut s = self.band[3 * i];
            for d in 1..3 {
                if d <= i {
                    s -= self.band[3 * i + d].powi(2);
                }
            }
            if s.is_nan() || s <= 1e-14 {
                return Err(ControlError::NotPositiveDefinite("LTE replanning normal matrix (too few pins around a free stretch)"));
            }
            self.band[3 * i] = s.sqrt();
        }
        for d in 0..m {
            // G y = rhs
            for i in 0..n {
                let mut s = self.rhs[i * m + d];
                for k in 1..3 {
                    if k <= i {
                        s -= self.band[3 * i + k] * self.out_tmp(i - k, d);
                    }
                }
                self.out[i * m + d] = s / self.band[3 * i];
            }
            // G^T x = y
            for i in (0..n).rev() {
                let mut s = self.out[i * m + d];
                for k in 1..3 {
                    if i + k < n {
                        s -= self.band[3 * (i + k) + k] * self.out[(i + k) * m + d];
                    }
                }
                self.out[i * m + d] = s / self.band[3 * i];
            }
        }
        if self.out.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("LTE plan"));
        }
        Ok(())
    }

    #[inline]
    fn out_tmp(&self, i: usize, d: usize) -> f64 {
        self.out[i * self.dim + d]
    }
}
