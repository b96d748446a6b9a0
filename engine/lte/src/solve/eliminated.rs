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
use crate::constraint::Constraint;
use crate::error::{LteError, Result};
use crate::problem::{ConstraintId, LteProblem};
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
    /// Per point: pin slot or `u32::MAX`.
    pin_of: Vec<u32>,
    /// Pin targets `(pins, m)`.
    pin_targets: Vec<f64>,
    slots: Vec<Slot>,
    hard: RowSystem,
    factor: Factor,
    /// `Z = (L^T L)_F^{-1} C_F^T`, row-major `(n_free, k)`.
    z: Vec<f64>,
    schur: Option<BandCholesky>,
    g: Vec<f64>,
    e: Vec<f64>,
    t: Vec<f64>,
    /// `Delta` changed since the reduced right-hand side was last built.
    dirty: bool,
}

const NONE: u32 = u32::MAX;

impl EliminatedSolver {
    pub(crate) fn new(problem: &LteProblem, how: FreeFactor) -> Result<Self> {
        let reference = problem.reference().clone();
        let (n, m) = (reference.len(), reference.dim());
        let (op, spans) = problem.operator_rows()?;
        let mut pin_of = vec![NONE; n];
        let mut pin_targets = Vec::new();
        let mut slots = Vec::new();
        let mut hard = RowSystem::new(n, m);
        let mut hard_ids = Vec::new();
        for (id, c) in problem.constraints().iter().enumerate() {
            let coeffs = c.coefficients(id, &reference)?;
            match c {
                Constraint::Position { index, target } => {
                    pin_of[*index] = (pin_targets.len() / m) as u32;
                    slots.push(Slot::Pin(pin_targets.len() / m));
                    pin_targets.extend_from_slice(target);
                }
                _ => {
                    slots.push(Slot::Hard(hard.nrows()));
                    hard_ids.push(id);
                    hard.push(coeffs, c.target());
                }
            }
        }
        let mut free_of = vec![NONE; n];
        let mut point_of_free = Vec::new();
        for i in 0..n {
            if pin_of[i] == NONE {
                free_of[i] = point_of_free.len() as u32;
                point_of_free.push(i);
            }
        }
        let nf = point_of_free.len();
        let underdetermined = |f: usize| LteError::Underdetermined {
            column: f,
            point: point_of_free[f],
        };
        let factor = match how {
            FreeFactor::Cholesky => {
                let mut bw = 0;
                for r in 0..op.nrows() {
                    let (c, _) = op.row(r);
                    let mut free = c.iter().map(|&p| free_of[p]).filter(|&f| f != NONE);
                    if let Some(a) = free.next() {
                        bw = bw.max((free.next_back().unwrap_or(a) - a) as usize);
                    }
                }
                let mut nmat = SymBand::zeros(nf, bw);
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
                Factor::Chol(BandCholesky::factor(nmat).map_err(underdetermined)?)
            }
            FreeFactor::Qr => {
                let mut reduced = RowSystem::new(nf, m);
                reduced.reserve(op.nrows(), op.cols.len());
                let mut rows = Vec::new();
                let mut pin_rows = vec![Vec::new(); pin_targets.len() / m];
                let zero = vec![0.0; m];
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
                    let entries = c
                        .iter()
                        .zip(v)
                        .filter(|(p, _)| free_of[**p] != NONE)
                        .map(|(&p, &val)| (free_of[p] as usize, val));
                    reduced.push(entries, &zero);
                    rows.push(r as u32);
                }
                let qr = Box::new(BandedQr::factor(&reduced, &|f| point_of_free[f])?);
                let rhs = vec![0.0; rows.len() * m];
                Factor::Qr {
                    qr,
                    rows,
                    rhs,
                    pin_rows,
                }
            }
        };
        let k = hard.nrows();
        let mut z = vec![0.0; nf * k];
        for h in 0..k {
            let (c, v) = hard.row(h);
            for (&p, &val) in c.iter().zip(v) {
                if free_of[p] != NONE {
                    z[free_of[p] as usize * k + h] += val;
                }
            }
        }
        factor.solve_normal_in_place(&mut z, k);
        let schur = if k > 0 {
            let mut s = SymBand::zeros(k, k - 1);
            for h1 in 0..k {
                let (c, v) = hard.row(h1);
                for h2 in 0..=h1 {
                    let mut acc = 0.0;
                    for (&p, &val) in c.iter().zip(v) {
                        if free_of[p] != NONE {
                            acc += val * z[free_of[p] as usize * k + h2];
                        }
                    }
                    s.add(h1, h2, acc);
                }
            }
            Some(
                BandCholesky::factor(s)
                    .map_err(|h| LteError::DependentConstraints { id: hard_ids[h] })?,
            )
        } else {
            None
        };
        let delta = op.rhs.clone();
        Ok(Self {
            reference,
            op,
            delta,
            spans,
            free_of,
            pin_of,
            pin_targets,
            slots,
            hard,
            factor,
            z,
            schur,
            g: vec![0.0; nf * m],
            e: vec![0.0; k * m],
            t: vec![0.0; m],
            dirty: true,
        })
    }

    /// Number of free (not pinned) sampling points.
    pub fn num_free(&self) -> usize {
        self.g.len() / self.reference.dim()
    }

    /// `t = b - sum_{pinned p in row} v_p c_p` for one row of `sys`.
    fn reduced_rhs(
        t: &mut [f64],
        sys: &RowSystem,
        b: &[f64],
        r: usize,
        pin_of: &[u32],
        pins: &[f64],
    ) {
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
        let slot = *self.slots.get(id.0).ok_or(LteError::UnknownConstraint {
            id: id.0,
            count: self.slots.len(),
        })?;
        check_target(target, m)?;
        match slot {
            Slot::Pin(s) => {
                self.pin_targets[s * m..(s + 1) * m].copy_from_slice(target);
                if let (
                    false,
                    Factor::Qr {
                        rows,
                        rhs,
                        pin_rows,
                        ..
                    },
                ) = (self.dirty, &mut self.factor)
                {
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
        match &mut self.factor {
            Factor::Chol(chol) => {
                self.g.iter_mut().for_each(|v| *v = 0.0);
                for r in 0..self.op.nrows() {
                    Self::reduced_rhs(
                        &mut self.t,
                        &self.op,
                        &self.delta,
                        r,
                        &self.pin_of,
                        &self.pin_targets,
                    );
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
                        Self::reduced_rhs(
                            &mut rhs[k * m..(k + 1) * m],
                            &self.op,
                            &self.delta,
                            r as usize,
                            &self.pin_of,
                            &self.pin_targets,
                        );
                    }
                    self.dirty = false;
                }
                if !self.g.is_empty() {
                    qr.solve(rhs, &mut self.g);
                }
            }
        }
        if let Some(schur) = &self.schur {
            let k = self.hard.nrows();
            for h in 0..k {
                Self::reduced_rhs(
                    &mut self.t,
                    &self.hard,
                    &self.hard.rhs,
                    h,
                    &self.pin_of,
                    &self.pin_targets,
                );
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
