//! The one-shot weighted solve of (2.4), `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]`,
//! for callers that solve once and keep nothing (a batch deformation).
//!
//! Same numerics as [`super::WeightedSolver`] on its banded path: George-Heath row order and
//! Gentleman's square-root-free Givens rotations (see `banded_qr`), so `Omega` is never
//! squared. Differences, all about memory traffic and latency: the operator rows are generated
//! from their stencils as they are consumed (no row matrix is stored), the right-hand side is
//! rotated together with its row (no rotation record to replay), and the transformed
//! right-hand side lives in the output buffer, where the unit band back substitution runs.
//!
//! **Two-ended factorization.** Each rotation divides by the pivot it has just updated, so one
//! stream of rows is a chain of dependent divisions: the kernel is latency-bound, not
//! throughput-bound. From [`SPLIT_MIN_N`] points on the rows are split at the middle point `h`:
//! rows that start before `h` are rotated top-down (as usual), the others bottom-up in the
//! mirrored column order `c -> n - 1 - c`, and the two independent chains are interleaved
//! row by row in one loop, so the core overlaps them. The rows of the top factor that reach
//! past `h` (at most `bw`) are then rotated into the bottom factor, which then holds every
//! equation on the points `h..n`: it is solved first, and the top factor back-substitutes
//! with those values. Any orthogonal reduction of the same rows gives the same least-squares
//! solution, so this changes rounding only (tests: agreement with the one-stream kernel to
//! 1e-11 relative for every operator, split point and dimension).

mod absorb;
mod rows;
#[cfg(test)]
mod tests;

use std::cell::RefCell;

use absorb::{absorb, absorb_row, back_substitute};
use rows::{Backward, ConstraintRow, Forward, RowSource, Stencil};

use crate::error::{LteError, Result};
use crate::operator::TermRows;
use crate::problem::LteProblem;

/// Rank tolerance relative to the largest pivot weight (see `banded_qr`).
const RANK_TOL: f64 = 1e-26;

/// Problems with at least this many points use the two-ended factorization.
pub(crate) const SPLIT_MIN_N: usize = 2048;

thread_local! {
    /// The bands of the last one-shot solve on this thread, kept for the next one. A batch
    /// solve at n = 1e5 needs a few MB of band; a fresh allocation each call faults those pages
    /// in again (glibc trims the freed top of the heap), which cost about a third of the solve
    /// (measured with `perf` on `mimic.lte.deform`). The buffer grows to the largest problem
    /// solved on the thread and is zeroed, not reallocated, for each solve.
    static BAND: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Where to split the rows (tests force both kernels).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Split {
    /// Two-ended from [`SPLIT_MIN_N`] points on, at the middle.
    Auto,
    /// One stream, top-down.
    #[cfg_attr(not(test), allow(dead_code))]
    Never,
    /// Two-ended at this point (one stream when the split would leave either end too short).
    #[cfg_attr(not(test), allow(dead_code))]
    At(usize),
}

/// Solves (2.4) with weight `omega` into `out` (`(n, m)` row-major). Returns `Ok(false)`
/// without touching `out` when the problem is outside this path's range (bandwidth above 4,
/// `m` above 3: the 1D/2D/3D fast paths); the caller then uses the factorizing solver.
pub(crate) fn solve_weighted_into(problem: &LteProblem, omega: f64, out: &mut [f64]) -> Result<bool> {
    solve_weighted_split(problem, omega, out, Split::Auto)
}

/// [`solve_weighted_into`] with a chosen split.
pub(crate) fn solve_weighted_split(problem: &LteProblem, omega: f64, out: &mut [f64], split: Split) -> Result<bool> {
    let reference = problem.reference();
    let m = reference.dim();
    let mut bw = problem.operator().terms().iter().map(|(op, _)| op.span()).max().unwrap_or(0);
    let mut rows = Vec::with_capacity(problem.constraints().len());
    for (id, c) in problem.constraints().iter().enumerate() {
        let coeffs = c.coefficients(id, reference)?;
        if let (Some(a), Some(b)) = (coeffs.first(), coeffs.last()) {
            bw = bw.max(b.0 - a.0);
        }
        rows.push((coeffs, c.target()));
    }
    if m > 3 || bw > 4 {
        return Ok(false);
    }
    let terms = TermRows::of(problem.operator(), reference)?;
    rows.retain(|(c, _)| !c.is_empty());
    let n = reference.len();
    let h = match split {
        Split::Never => None,
        Split::Auto => (n >= SPLIT_MIN_N).then_some(n / 2),
        Split::At(h) => Some(h),
    }
    .filter(|&h| h >= 1 && h + bw < n);
    let job = Job { terms: &terms, rows, omega, h };
    match m {
        1 => job.with_width::<1>(bw, out)?,
        2 => job.with_width::<2>(bw, out)?,
        _ => job.with_width::<3>(bw, out)?,
    }
    Ok(true)
}

/// One solve: the rows, the weight and the split point.
struct Job<'s, 'r> {
    terms: &'s [TermRows<'r>],
    rows: Vec<ConstraintRow<'r>>,
    omega: f64,
    h: Option<usize>,
}

impl Job<'_, '_> {
    /// Dispatches on the row width `bw + 1` (1..=5).
    fn with_width<const M: usize>(self, bw: usize, out: &mut [f64]) -> Result<()> {
        match bw + 1 {
            1 => self.run::<1, M>(out),
            2 => self.run::<2, M>(out),
            3 => self.run::<3, M>(out),
            4 => self.run::<4, M>(out),
            _ => self.run::<5, M>(out),
        }
    }

    /// The kernel for row width `W = bw + 1` and dimension `M`.
    fn run<const W: usize, const M: usize>(mut self, out: &mut [f64]) -> Result<()> {
        BAND.with_borrow_mut(|band| {
            if let Some(h) = self.h {
                match self.two_ended::<W, M>(h, band, out) {
                    // The rank test is relative to the largest pivot, and the two orders put
                    // the smallest pivot on different points: for a badly conditioned system
                    // (L3 with Omega = 1e6) only the two-ended order can fall below it. The
                    // one-stream kernel gives the verdict.
                    Err(LteError::Underdetermined { .. }) => {}
                    done => return done,
                }
            }
            // Constraint rows in order of their first point (stable: ties keep handle order).
            self.rows.sort_by_key(|(c, _)| c[0].0);
            self.one_stream::<W, M>(band, out)
        })
    }

    /// Top-down over all rows.
    fn one_stream<const W: usize, const M: usize>(&self, band: &mut Vec<f64>, out: &mut [f64]) -> Result<()> {
        let (y, _) = out.as_chunks_mut::<M>();
        let n = y.len();
        band.clear();
        band.resize(n * W, 0.0);
        let (r, _) = band.as_chunks_mut::<W>();
        rotate_all(&mut Forward::new(self.terms, &self.rows, n, self.omega), Stencil::<W>::of(self.terms).as_ref(), r, y)?;
        check_rank(&[(&*r, None)])?;
        back_substitute(r, y, n);
        Ok(())
    }

    /// Top-down for rows starting before `h`, bottom-up (mirrored) for the rest, interleaved.
    fn two_ended<const W: usize, const M: usize>(&self, h: usize, band: &mut Vec<f64>, out: &mut [f64]) -> Result<()> {
        let n = out.len() / M;
        let na = h + W - 1; // top columns: 0..h, plus the reach of rows starting before h
        let nb = n - h; // bottom columns h..n, mirrored to 0..nb
        band.clear();
        band.resize((na + nb) * W + nb * M, 0.0);
        let (ra, rest) = band.split_at_mut(na * W);
        let (rb, yb) = rest.split_at_mut(nb * W);
        let ((ra, _), (rb, _), (yb, _)) = (ra.as_chunks_mut::<W>(), rb.as_chunks_mut::<W>(), yb.as_chunks_mut::<M>());
        let (mut top_rows, mut bottom_rows): (Vec<_>, Vec<_>) = self.rows.iter().cloned().partition(|(c, _)| c[0].0 < h);
        top_rows.sort_by_key(|(c, _)| c[0].0);
        bottom_rows.sort_by_key(|(c, _)| std::cmp::Reverse(c[c.len() - 1].0));
        {
            let (ya, _) = out[..na * M].as_chunks_mut::<M>();
            let mut top = Forward::new(self.terms, &top_rows, h, self.omega);
            let mut bottom = Backward::new(self.terms, &bottom_rows, h, n, self.omega);
            {
                let (mut wa, mut ba, mut wb, mut bb) = ([0.0; W], [0.0; M], [0.0; W], [0.0; M]);
                let stencil = Stencil::<W>::of(self.terms);
                loop {
                    // Runs of stencil rows on both ends, generated straight from the stencil;
                    // the row after a run (an end row, a constraint row) takes the general path.
                    if let Some(st) = &stencil {
                        let run = top.stencil_run(st).min(bottom.stencil_run(st));
                        for _ in 0..run {
                            let ja = top.stencil_row(st, &mut wa, &mut ba);
                            let jb = bottom.stencil_row(st, &mut wb, &mut bb);
                            absorb_row(ra, ya, wa, ba, ja);
                            absorb_row(rb, yb, wb, bb, jb);
                        }
                    }
                    let a = top.next(&mut wa, &mut ba)?;
                    let b = bottom.next(&mut wb, &mut bb)?;
                    if let Some(j) = a {
                        absorb_row(ra, ya, wa, ba, j);
                    }
                    if let Some(j) = b {
                        absorb_row(rb, yb, wb, bb, j);
                    }
                    if a.is_none() && b.is_none() {
                        break;
                    }
                }
            }
            // The top factor's rows with pivots at h.. (its rows that reach past h): rotate
            // them, mirrored, into the bottom factor with their weights d_p.
            for p in h..na {
                let d = ra[p][0];
                if d == 0.0 {
                    continue;
                }
                let len = W.min(na - p);
                let last = p + len - 1;
                let mut w = [0.0; W];
                for (k, wk) in w.iter_mut().enumerate().take(len) {
                    let col = last - k;
                    *wk = if col == p { 1.0 } else { ra[p][col - p] };
                }
                absorb(rb, yb, w, ya[p], n - 1 - last, d);
            }
        }
        check_rank(&[(&ra[..h], None), (&*rb, Some(n))])?;
        back_substitute(rb, yb, nb);
        let (y, _) = out.as_chunks_mut::<M>();
        for (k, x) in yb.iter().enumerate() {
            y[n - 1 - k] = *x;
        }
        back_substitute(&*ra, &mut y[..na], h);
        Ok(())
    }
}

/// Rotates every row of `rows` into the band `r` (right-hand sides `y`), runs of stencil rows
/// through the fast path when the operator has one.
fn rotate_all<const W: usize, const M: usize>(
    rows: &mut impl RowSource,
    stencil: Option<&Stencil<'_, W>>,
    r: &mut [[f64; W]],
    y: &mut [[f64; M]],
) -> Result<()> {
    let (mut w, mut b) = ([0.0; W], [0.0; M]);
    loop {
        if let Some(st) = stencil {
            for _ in 0..rows.stencil_run(st) {
                let j = rows.stencil_row(st, &mut w, &mut b);
                absorb_row(r, y, w, b, j);
            }
        }
        match rows.next(&mut w, &mut b)? {
            Some(j) => absorb_row(r, y, w, b, j),
            None => return Ok(()),
        }
    }
}

/// Fails on the first pivot (in point order) that is NaN or below `RANK_TOL` of the largest.
/// Each band comes with `None` (rows are points) or `Some(n)` (row `k` is point `n - 1 - k`).
fn check_rank<const W: usize>(bands: &[(&[[f64; W]], Option<usize>)]) -> Result<()> {
    let max_d = bands.iter().flat_map(|(r, _)| r.iter()).map(|row| row[0]).fold(0.0, f64::max);
    let bad = bands
        .iter()
        .filter_map(|(r, mirror)| {
            let is_bad = |row: &[f64; W]| row[0].is_nan() || row[0] <= RANK_TOL * max_d;
            match mirror {
                None => r.iter().position(is_bad),
                Some(n) => r.iter().rposition(is_bad).map(|k| n - 1 - k),
            }
        })
        .min();
    match bad {
        Some(j) => Err(LteError::Underdetermined { column: j, point: j }),
        None => Ok(()),
    }
}
