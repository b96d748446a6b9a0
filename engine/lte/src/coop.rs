//! Cooperative manipulation of several agents (Sec. 2.8): `l` trajectories with identical
//! timing are deformed together; coupling rows `omega_c (p_{a,i} - p_{b,i}) = omega_c d_i`
//! keep the inter-agent offsets `d_i = p_{a,i}^ref - p_{b,i}^ref` of the reference, so that
//! constraining one agent deforms all of them.
//!
//! Reading of the thesis' block matrix: it writes `P_bar_- = -I`, `P_bar_+ = +I` and
//! `C_bar_i = p_{1,i} - p_{2,i}`, whose signs disagree; we use the consistent form
//! `p_{a,i} - p_{b,i} = p^ref_{a,i} - p^ref_{b,i}`. Unknowns are interleaved point-major
//! (`column = i * l + agent`), so the stacked system stays banded (bandwidth `2 l` for the
//! graph Laplacian) and the weighted banded Givens QR solves it without squaring `omega_c`.

use crate::constraint::{Constraint, ConstraintId, check_conflicts};
use crate::error::{LteError, Result, check_weight};
use crate::operator::OperatorSpec;
use crate::rows::RowSystem;
use crate::solve::{LsqFactor, QrBackend, check_out, check_target};
use crate::trajectory::Trajectory;

/// A coupling between agents `a` and `b` keeping their reference offset at every point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    pub a: usize,
    pub b: usize,
    pub weight: f64,
}

/// Several agents, one operator, couplings and per-agent constraints.
#[derive(Debug, Clone)]
pub struct CoopProblem {
    agents: Vec<Trajectory>,
    operator: OperatorSpec,
    couplings: Vec<Coupling>,
    constraints: Vec<(usize, Constraint)>,
}

impl CoopProblem {
    /// All agents must have the same `(n, m)`; the operator is validated against them.
    pub fn new(agents: Vec<Trajectory>, operator: OperatorSpec) -> Result<Self> {
        let Some(first) = agents.first() else {
            return Err(LteError::InvalidParameter { what: "number of agents", value: 0.0, expected: "at least one agent" });
        };
        let shape = (first.len(), first.dim());
        for (k, a) in agents.iter().enumerate() {
            if (a.len(), a.dim()) != shape {
                return Err(LteError::AgentShapeMismatch { agent: k, got: "shape", got_shape: (a.len(), a.dim()), expected: shape });
            }
        }
        operator.validate(shape.0)?;
        Ok(Self { agents, operator, couplings: Vec::new(), constraints: Vec::new() })
    }

    /// Couples agents `a != b` with weight `omega_c > 0`.
    pub fn couple(&mut self, a: usize, b: usize, weight: f64) -> Result<()> {
        let l = self.agents.len();
        for x in [a, b] {
            if x >= l {
                return Err(LteError::IndexOutOfRange { what: "coupled agent", index: x, len: l });
            }
        }
        if a == b {
            return Err(LteError::InvalidParameter {
                what: "coupling agent pair (a == b)",
                value: a as f64,
                expected: "two different agents",
            });
        }
        check_weight("coupling weight omega_c", weight)?;
        if self.couplings.iter().any(|c| (c.a, c.b) == (a, b) || (c.a, c.b) == (b, a)) {
            return Err(LteError::DuplicateConstraint { kind: "coupling", index: a.min(b) });
        }
        self.couplings.push(Coupling { a, b, weight });
        Ok(())
    }

    /// Adds a constraint on one agent.
    pub fn add(&mut self, agent: usize, c: Constraint) -> Result<ConstraintId> {
        let l = self.agents.len();
        if agent >= l {
            return Err(LteError::IndexOutOfRange { what: "constrained agent", index: agent, len: l });
        }
        c.coefficients(self.constraints.len(), &self.agents[agent])?;
        let same: Vec<Constraint> = self.constraints.iter().filter(|(a, _)| *a == agent).map(|(_, c)| c.clone()).collect();
        check_conflicts(&same, &c)?;
        self.constraints.push((agent, c));
        Ok(ConstraintId(self.constraints.len() - 1))
    }

    /// Convenience: positional constraint on one agent.
    pub fn pin(&mut self, agent: usize, index: usize, target: &[f64]) -> Result<ConstraintId> {
        self.add(agent, Constraint::Position { index, target: target.to_vec() })
    }

    /// The agents' reference trajectories.
    pub fn agents(&self) -> &[Trajectory] {
        &self.agents
    }

    /// Factorizes the weighted coupled system with constraint weight `omega`.
    pub fn weighted(&self, omega: f64) -> Result<CoopSolver> {
        check_weight("omega", omega)?;
        let l = self.agents.len();
        let (n, m) = (self.agents[0].len(), self.agents[0].dim());
        let mut sys = RowSystem::new(n * l, m);
        let mut spans = Vec::new();
        for (a, traj) in self.agents.iter().enumerate() {
            self.operator.append_rows(traj, |i| i * l + a, &mut sys, &mut spans)?;
        }
        let mut d = vec![0.0; m];
        for c in &self.couplings {
            let (lo, hi, sign) = if c.a < c.b { (c.a, c.b, 1.0) } else { (c.b, c.a, -1.0) };
            for i in 0..n {
                for (k, dd) in d.iter_mut().enumerate() {
                    *dd = c.weight * (self.agents[c.a].point(i)[k] - self.agents[c.b].point(i)[k]);
                }
                sys.push([(i * l + lo, sign * c.weight), (i * l + hi, -sign * c.weight)], &d);
            }
        }
        let first_constraint_row = sys.nrows();
        for (id, (a, c)) in self.constraints.iter().enumerate() {
            let coeffs = c.coefficients(id, &self.agents[*a])?;
            let t: Vec<f64> = c.target().iter().map(|v| omega * v).collect();
            sys.push(coeffs.into_iter().map(|(i, v)| (i * l + a, omega * v)), &t);
        }
        let qr = LsqFactor::factor(&sys, QrBackend::Auto, &|c| c / l)?;
        Ok(CoopSolver { agents: self.agents.clone(), qr, rhs: sys.rhs, first_constraint_row, omega, x: vec![0.0; n * l * m] })
    }
}

/// Factorized coupled system; replanning reuses the factorization.
#[derive(Debug)]
pub struct CoopSolver {
    agents: Vec<Trajectory>,
    qr: LsqFactor,
    rhs: Vec<f64>,
    first_constraint_row: usize,
    omega: f64,
    x: Vec<f64>,
}

impl CoopSolver {
    /// Replaces the target of constraint `id`.
    pub fn set_target(&mut self, id: ConstraintId, target: &[f64]) -> Result<()> {
        let m = self.agents[0].dim();
        let count = self.rhs.len() / m - self.first_constraint_row;
        if id.0 >= count {
            return Err(LteError::UnknownConstraint { id: id.0, count });
        }
        check_target(target, m)?;
        let row = self.first_constraint_row + id.0;
        for (dst, &v) in self.rhs[row * m..(row + 1) * m].iter_mut().zip(target) {
            *dst = self.omega * v;
        }
        Ok(())
    }

    /// Solves into `out`, agent-major `(l, n, m)` row-major. Allocation free.
    pub fn solve_into(&mut self, out: &mut [f64]) -> Result<()> {
        let l = self.agents.len();
        let (n, m) = (self.agents[0].len(), self.agents[0].dim());
        check_out(out, l * n * m)?;
        self.qr.solve(&self.rhs, &mut self.x)?;
        for i in 0..n {
            for a in 0..l {
                let src = &self.x[(i * l + a) * m..(i * l + a + 1) * m];
                out[(a * n + i) * m..(a * n + i + 1) * m].copy_from_slice(src);
            }
        }
        Ok(())
    }

    /// Solves and returns one trajectory per agent.
    pub fn solve(&mut self) -> Result<Vec<Trajectory>> {
        let l = self.agents.len();
        let (n, m) = (self.agents[0].len(), self.agents[0].dim());
        let mut out = vec![0.0; l * n * m];
        self.solve_into(&mut out)?;
        Ok((0..l).map(|a| self.agents[a].with_points(out[a * n * m..(a + 1) * n * m].to_vec())).collect())
    }
}
