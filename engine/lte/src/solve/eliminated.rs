//! The exact `Omega -> infinity` limit of (2.4) (Sec. 2.6.1): pinned points are eliminated,
//! `P_L = C`, and the free points solve `(L^T L)_F P_F = L_F^T (Delta - L_L C)`, i.e. the
//! least-squares problem `min ||L_F P_F - (Delta - L_L C)||` (thesis: `P_F = -(L^T L)_F^{-1}
//! ((L^T L)_LF^T C - L_F^T Delta_F)`). Non-positional constraints `C_F P_F = D - C_L C` are met
//! exactly with Lagrange multipliers through the Schur complement
//! `S = C_F (L^T L)_F^{-1} C_F^T` (small: one row per such constraint).
//!
//! The free problem only contains the operator weights, never `omega`, so it does not suffer
//! the conditioning disaster of weighted normal equations. It is still poorly conditioned with
//! few pins (`cond(L_F) ~ n^k` for `L_k`), so two factorizations are offered ([`FreeFactor`]):
//! banded Givens QR of `L_F` (default, accuracy `cond(L_F) eps`) and banded Cholesky of the
//! normal matrix `(L^T L)_F` (faster, accuracy `cond(L_F)^2 eps`; fine for `L1`/graph Laplacian
//! at moderate `n`, measurably worse for `L2`/`L3` at `n >~ 1e3`).

use super::{BandCholesky, BandedQr, LteSolver, SymBand, check_out, check_target};
use crate::constraint::{Constraint, ConstraintId};
use crate::error::{LteError, Result};
use crate::problem::LteProblem;
use crate::rows::RowSystem;
use crate::trajectory::Trajectory;

/// How the free part of the eliminated problem is factorized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FreeFactor {
    /// Banded Givens QR of `L_F`: no squaring of the condition number.
    #[default]
    Qr,
    /// Banded Cholesky of `(L^T L)_F`.
    Cholesky,
}

#[derive(Debug, Clone)]
enum Factor {
    Chol(BandCholesky),
    /// QR of the reduced rows; `rows[k]` is the operator row of reduced row `k`; `rhs` holds
    /// the reduced right-hand side `Delta - L_L C`, kept up to date row by row when a pin
    /// moves (`pin_rows[slot]` lists the reduced rows touching that pin), so a replan only
    /// touches those rows before the QR solve.
    Qr {
        qr: Box<BandedQr>,
        /// The reduced rows `L_F` (kept for their storage).
        reduced: RowSystem,
        rows: Vec<u32>,
        rhs: Vec<f64>,
        pin_rows: Vec<Vec<u32>>,
    },
}

impl Factor {
    fn solve_normal_in_place(&self, b: &mut [f64], k: usize) {
        match self {
            Factor::Chol(c) => c.solve_in_place(b, k),
            Factor::Qr { qr, .. } => qr.solve_normal_in_place(b, k),
        }
    }
}

#[derive(Debug, Clone, Copy)]
enum Slot {
    Pin(usize),
    Hard(usize),
}

/// Factorized eliminated problem.
#[derive(Debug, Clone)]
pub struct EliminatedSolver {
    reference: Trajectory,
    op: RowSystem,
    delta: Vec<f64>,
    spans: Vec<(usize, usize)>,
    /// Per point: `u32::MAX` if pinned, else its free index.
    free_of: Vec<u32>,
    /// Per free index: its point.
    point_of_free: Vec<usize>,
    /// Per point: pin slot or `u32::MAX`.
    pin_of: Vec<u32>,
    /// Pin targets `(pins, m)`.
    pin_targets: Vec<f64>,
    slots: Vec<Slot>,
    hard: RowSystem,
    /// Constraint id of each hard row (for errors).
    hard_ids: Vec<usize>,
    /// Scratch for one constraint's coefficients.
    coeffs: Vec<(usize, f64)>,
    factor: Factor,
    /// `Z = (L^T L)_F^{-1} C_F^T`, row-major `(n_free, k)`.
    z: Vec<f64>,
    /// Factor of the Schur complement `S` (used when there are hard rows).
    schur: BandCholesky,
    /// Assembly storage of the band matrices (the free normal matrix, then `S`), traded with
    /// the factors at each refactorization.
    assembly: SymBand,
    g: Vec<f64>,
    e: Vec<f64>,
    t: Vec<f64>,
    /// `Delta` changed since the reduced right-hand side was last built.
    dirty: bool,
    /// The last (re)factorization succeeded.
    valid: bool,
}

const NONE: u32 = u32::MAX;

impl EliminatedSolver {
    pub(crate) fn new(problem: &LteProblem, how: FreeFactor) -> Result<Self> {
        let (n, m) = (problem.reference().len(), problem.reference().dim());
        let factor = match how {
            FreeFactor::Cholesky => Factor::Chol(BandCholesky::empty()),
            FreeFactor::Qr => Factor::Qr {
                qr: Box::new(BandedQr::empty()),
                reduced: RowSystem::new(0, m),
                rows: Vec::new(),
                rhs: Vec::new(),
                pin_rows: Vec::new(),
            },
        };
        let mut solver = Self {
            reference: problem.reference().clone(),
            op: RowSystem::new(n, m),
            delta: Vec::new(),
            spans: Vec::new(),
            free_of: Vec::new(),
            point_of_free: Vec::new(),
            pin_of: Vec::new(),
            pin_targets: Vec::new(),
            slots: Vec::new(),
            hard: RowSystem::new(n, m),
            hard_ids: Vec::new(),
            coeffs: Vec::new(),
            factor,
            z: Vec::new(),
            schur: BandCholesky::empty(),
            assembly: SymBand::zeros(0, 0),
            g: Vec::new(),
            e: Vec::new(),
            t: Vec::new(),
            dirty: true,
            valid: false,
        };
        solver.refactor(problem)?;
        Ok(solver)
    }

    /// Factorizes `problem` (typically the same trajectory with a new constraint set, e.g.
    /// after [`LteProblem::repin`]) in place, reusing this solver's storage: once the buffers
    /// have grown to the largest constraint set seen, a refactorization allocates nothing.
    /// The factorization of the free part ([`FreeFactor`]) stays the one chosen at creation.
    /// On error the solver refuses to solve ([`LteError::NotFactorized`]) until a later
    /// refactorization succeeds.
    pub fn refactor(&mut self, problem: &LteProblem) -> Result<()> {
        self.valid = false;
        self.reference.assign_from(problem.reference());
        let (n, m) = (self.reference.len(), self.reference.dim());
        problem.operator_rows_into(&mut self.op, &mut self.spans)?;
        reset(&mut self.pin_of, n, NONE);
        self.pin_targets.clear();
        self.slots.clear();
        self.hard.clear(n, m);
        self.hard_ids.clear();
        for (id, c) in problem.constraints().iter().enumerate() {
            c.coefficients_into(id, &self.reference, &mut self.coeffs)?;
            match c {
                Constraint::Position { index, target } => {
                    let slot = self.pin_targets.len() / m;
                    self.pin_of[*index] = slot as u32;
                    self.slots.push(Slot::Pin(slot));
                    self.pin_targets.extend_from_slice(target);
                }
                _ => {
                    self.slots.push(Slot::Hard(self.hard.nrows()));
                    self.hard_ids.push(id);
                    self.hard.push(self.coeffs.iter().copied(), c.target());
                }
            }
        }
        reset(&mut self.free_of, n, NONE);
        self.point_of_free.clear();
        for i in 0..n {
            if self.pin_of[i] == NONE {
                self.free_of[i] = self.point_of_free.len() as u32;
                self.point_of_free.push(i);
            }
        }
        let nf = self.point_of_free.len();
        let (op, free_of, pin_of, point_of_free) = (&self.op, &self.free_of, &self.pin_of, &self.point_of_free);
        match &mut self.factor {
            Factor::Chol(chol) => {
                let mut bw = 0;
                for r in 0..op.nrows() {
                    let (c, _) = op.row(r);
                    let mut free = c.iter().map(|&p| free_of[p]).filter(|&f| f != NONE);
                    if let Some(a) = free.next() {
                        bw = bw.max((free.next_back().unwrap_or(a) - a) as usize);
                    }
                }
                let nmat = &mut self.assembly;
                nmat.reset(nf, bw);
                for r in 0..op.nrows() {
                    let (c, v) = op.row(r);
                    for (a, (&pa, &va)) in c.iter().zip(v).enumerate() {
                        let fa = free_of[pa];
                        if fa == NONE {
                            continue;
                        }
                        for (&pb, &vb) in c[..=a].iter().zip(&v[..=a]) {
                            let fb = free_of[pb];
                            if fb != NONE {
                                nmat.add(fa as usize, fb as usize, va * vb);
                            }
                        }
                    }
                }
                chol.refactor(nmat).map_err(|f| LteError::Underdetermined { column: f, point: point_of_free[f] })?;
            }
            Factor::Qr { qr, reduced, rows, rhs, pin_rows } => {
                reduced.clear(nf, m);
                reduced.reserve(op.nrows(), op.cols.len());
                rows.clear();
                let pins = self.pin_targets.len() / m;
                // never shrunk: the lists of slots beyond `pins` keep their storage unused
                pin_rows.iter_mut().for_each(Vec::clear);
                if pin_rows.len() < pins {
                    pin_rows.resize_with(pins, Vec::new);
                }
                for r in 0..op.nrows() {
                    let (c, v) = op.row(r);
                    if c.iter().all(|&p| free_of[p] == NONE) {
                        continue;
                    }
                    for &p in c {
                        if pin_of[p] != NONE {
                            pin_rows[pin_of[p] as usize].push(rows.len() as u32);
                        }
                    }
                    let entries = c.iter().zip(v).filter(|(p, _)| free_of[**p] != NONE).map(|(&p, &val)| (free_of[p] as usize, val));
                    reduced.push_with_rhs(entries, |_| 0.0);
                    rows.push(r as u32);
                }
                qr.refactor(reduced, &|f| point_of_free[f])?;
                reset(rhs, rows.len() * m, 0.0);
            }
        }
        let k = self.hard.nrows();
        reset(&mut self.z, nf * k, 0.0);
        for h in 0..k {
            let (c, v) = self.hard.row(h);
            for (&p, &val) in c.iter().zip(v) {
                if free_of[p] != NONE {
                    self.z[free_of[p] as usize * k + h] += val;
                }
            }
        }
        self.factor.solve_normal_in_place(&mut self.z, k);
        if k > 0 {
            let s = &mut self.assembly;
            s.reset(k, k - 1);
            for h1 in 0..k {
                let (c, v) = self.hard.row(h1);
                for h2 in 0..=h1 {
                    let mut acc = 0.0;
                    for (&p, &val) in c.iter().zip(v) {
                        if free_of[p] != NONE {
                            acc += val * self.z[free_of[p] as usize * k + h2];
                        }
                    }
                    s.add(h1, h2, acc);
                }
            }
            self.schur.refactor(s).map_err(|h| LteError::DependentConstraints { id: self.hard_ids[h] })?;
        }
        self.delta.clear();
        self.delta.extend_from_slice(&self.op.rhs);
        reset(&mut self.g, nf * m, 0.0);
        reset(&mut self.e, k * m, 0.0);
        reset(&mut self.t, m, 0.0);
        self.dirty = true;
        self.valid = true;
        Ok(())
    }

    /// Number of free (not pinned) sampling points.
    pub fn num_free(&self) -> usize {
        self.g.len() / self.reference.dim()
    }

    /// `t = b - sum_{pinned p in row} v_p c_p` for one row of `sys`.
    fn reduced_rhs(t: &mut [f64], sys: &RowSystem, b: &[f64], r: usize, pin_of: &[u32], pins: &[f64]) {
        let m = t.len();
        t.copy_from_slice(&b[r * m..(r + 1) * m]);
        let (c, v) = sys.row(r);
        for (&p, &val) in c.iter().zip(v) {
            let s = pin_of[p];
            if s != NONE {
                for d in 0..m {
                    t[d] -= val * pins[s as usize * m + d];
                }
            }
        }
    }
}

impl LteSolver for EliminatedSolver {
    fn reference(&self) -> &Trajectory {
        &self.reference
    }

    fn set_target(&mut self, id: ConstraintId, target: &[f64]) -> Result<()> {
        let m = self.reference.dim();
        let slot = *self.slots.get(id.0).ok_or(LteError::UnknownConstraint { id: id.0, count: self.slots.len() })?;
        check_target(target, m)?;
        match slot {
            Slot::Pin(s) => {
                self.pin_targets[s * m..(s + 1) * m].copy_from_slice(target);
                if let (false, Factor::Qr { rows, rhs, pin_rows, .. }) = (self.dirty, &mut self.factor) {
                    for &k in &pin_rows[s] {
                        let k = k as usize;
                        Self::reduced_rhs(
                            &mut rhs[k * m..(k + 1) * m],
                            &self.op,
                            &self.delta,
                            rows[k] as usize,
                            &self.pin_of,
                            &self.pin_targets,
                        );
                    }
                }
            }
            Slot::Hard(h) => self.hard.rhs[h * m..(h + 1) * m].copy_from_slice(target),
        }
        Ok(())
    }

    fn delta(&self) -> &[f64] {
        &self.delta
    }

    fn delta_mut(&mut self) -> &mut [f64] {
        self.dirty = true;
        &mut self.delta
    }

    fn row_spans(&self) -> &[(usize, usize)] {
        &self.spans
    }

    fn solve_into(&mut self, out: &mut [f64]) -> Result<()> {
        let m = self.reference.dim();
        check_out(out, self.reference.points().len())?;
        if !self.valid {
            return Err(LteError::NotFactorized);
        }
        match &mut self.factor {
            Factor::Chol(chol) => {
                self.g.iter_mut().for_each(|v| *v = 0.0);
                for r in 0..self.op.nrows() {
                    Self::reduced_rhs(&mut self.t, &self.op, &self.delta, r, &self.pin_of, &self.pin_targets);
                    let (c, v) = self.op.row(r);
                    for (&p, &val) in c.iter().zip(v) {
                        let f = self.free_of[p];
                        if f != NONE {
                            for d in 0..m {
                                self.g[f as usize * m + d] += val * self.t[d];
                            }
                        }
                    }
                }
                chol.solve_in_place(&mut self.g, m);
            }
            Factor::Qr { qr, rows, rhs, .. } => {
                if self.dirty {
                    for (k, &r) in rows.iter().enumerate() {
                        Self::reduced_rhs(&mut rhs[k * m..(k + 1) * m], &self.op, &self.delta, r as usize, &self.pin_of, &self.pin_targets);
                    }
                    self.dirty = false;
                }
                if !self.g.is_empty() {
                    qr.solve(rhs, &mut self.g);
                }
            }
        }
        let k = self.hard.nrows();
        if k > 0 {
            let schur = &self.schur;
            for h in 0..k {
                Self::reduced_rhs(&mut self.t, &self.hard, &self.hard.rhs, h, &self.pin_of, &self.pin_targets);
                let (c, v) = self.hard.row(h);
                for d in 0..m {
                    let mut acc = -self.t[d];
                    for (&p, &val) in c.iter().zip(v) {
                        let f = self.free_of[p];
                        if f != NONE {
                            acc += val * self.g[f as usize * m + d];
                        }
                    }
                    self.e[h * m + d] = acc;
                }
            }
            schur.solve_in_place(&mut self.e, m);
            let nf = self.g.len() / m;
            for f in 0..nf {
                for h in 0..k {
                    let zf = self.z[f * k + h];
                    for d in 0..m {
                        self.g[f * m + d] -= zf * self.e[h * m + d];
                    }
                }
            }
        }
        for i in 0..self.free_of.len() {
            let dst = &mut out[i * m..(i + 1) * m];
            if self.free_of[i] != NONE {
                let f = self.free_of[i] as usize;
                dst.copy_from_slice(&self.g[f * m..(f + 1) * m]);
            } else {
                let s = self.pin_of[i] as usize;
                dst.copy_from_slice(&self.pin_targets[s * m..(s + 1) * m]);
            }
        }
        Ok(())
    }
}

fn reset<T: Clone>(v: &mut Vec<T>, len: usize, value: T) {
    v.clear();
    v.resize(len, value);
}
