//! Banded Cholesky `N = L L^T` of a symmetric positive definite band matrix, with solves for
//! row-major `(n, m)` right-hand sides. Used for the free part of the eliminated LTE problem
//! (the exact `Omega -> infinity` limit, Sec. 2.6.1) and, with full bandwidth, for small
//! dense Schur complements.

/// Lower band factor. `L(i, i - bw + k)` is stored at `l[i * (bw + 1) + k]`; `k = bw` is the
/// diagonal.
#[derive(Debug, Clone)]
pub struct BandCholesky {
    n: usize,
    bw: usize,
    l: Vec<f64>,
}

/// Symmetric band matrix being assembled (lower half, same layout as the factor).
#[derive(Debug, Clone)]
pub struct SymBand {
    pub(crate) n: usize,
    pub(crate) bw: usize,
    pub(crate) a: Vec<f64>,
}

impl SymBand {
    /// Zero `(n, n)` matrix with lower bandwidth `bw`.
    pub fn zeros(n: usize, bw: usize) -> Self {
        Self { n, bw, a: vec![0.0; n * (bw + 1)] }
    }

    /// Makes `self` the zero `(n, n)` matrix with lower bandwidth `bw`, reusing its storage.
    pub fn reset(&mut self, n: usize, bw: usize) {
        self.n = n;
        self.bw = bw;
        self.a.clear();
        self.a.resize(n * (bw + 1), 0.0);
    }

    /// Adds `v` to entries `(i, j)` and `(j, i)` (pass each unordered pair once, `i >= j`).
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(i >= j && i - j <= self.bw);
        self.a[i * (self.bw + 1) + self.bw - (i - j)] += v;
    }
}

impl BandCholesky {
    /// Factorizes; returns `Err(i)` with the first column whose pivot is not positive
    /// (relative to the diagonal), i.e. the matrix is singular or indefinite there.
    pub fn factor(mut a: SymBand) -> std::result::Result<Self, usize> {
        let mut c = Self::empty();
        c.refactor(&mut a)?;
        Ok(c)
    }

    /// The factor of the empty matrix, to be filled by [`BandCholesky::refactor`].
    pub fn empty() -> Self {
        Self { n: 0, bw: 0, l: Vec::new() }
    }

    /// Factorizes `a` in place of this factor: the two swap storage, so alternating calls
    /// with the same `a` allocate nothing once both have grown. `a` is left holding this
    /// factor's old storage (reset it before assembling again). Errors as
    /// [`BandCholesky::factor`]; on error this factor is unusable until the next success.
    pub fn refactor(&mut self, a: &mut SymBand) -> std::result::Result<(), usize> {
        let (n, bw) = (a.n, a.bw);
        let w1 = bw + 1;
        std::mem::swap(&mut self.l, &mut a.a);
        self.n = n;
        self.bw = bw;
        let l = &mut self.l;
        for i in 0..n {
            let i0 = i.saturating_sub(bw);
            for j in i0..=i {
                let mut s = l[i * w1 + bw - (i - j)];
                let p0 = i0.max(j.saturating_sub(bw));
                for p in p0..j {
                    s -= l[i * w1 + bw - (i - p)] * l[j * w1 + bw - (j - p)];
                }
                if j == i {
                    // Relative pivot test against the original diagonal entry A(i, i).
                    let orig = l[i * w1 + bw];
                    if s.is_nan() || s <= 1e-14 * orig {
                        return Err(i);
                    }
                    l[i * w1 + bw] = s.sqrt();
                } else {
                    l[i * w1 + bw - (i - j)] = s / l[j * w1 + bw];
                }
            }
        }
        Ok(())
    }

    /// Solves `N X = B` in place for `B` row-major `(n, m)`.
    pub fn solve_in_place(&self, b: &mut [f64], m: usize) {
        let (n, bw, w1) = (self.n, self.bw, self.bw + 1);
        debug_assert_eq!(b.len(), n * m);
        for i in 0..n {
            let i0 = i.saturating_sub(bw);
            for d in 0..m {
                let mut s = b[i * m + d];
                for p in i0..i {
                    s -= self.l[i * w1 + bw - (i - p)] * b[p * m + d];
                }
                b[i * m + d] = s / self.l[i * w1 + bw];
            }
        }
        for i in (0..n).rev() {
            let i1 = (i + bw).min(n - 1);
            for d in 0..m {
                let mut s = b[i * m + d];
                for q in i + 1..=i1 {
                    s -= self.l[q * w1 + bw - (q - i)] * b[q * m + d];
                }
                b[i * m + d] = s / self.l[i * w1 + bw];
            }
        }
    }
}
