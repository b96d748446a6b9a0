//! The replanned trajectory: LTE (thesis (2.4)) with the start pinned to the reference start,
//! the end pinned to the goal and an optional via point; targets move without refactorizing.

use mimic_lte::{
    ConstraintId, EliminatedSolver, LteProblem, LteSolver, OperatorSpec, Result, Trajectory,
    WeightedSolver,
};

/// How the constraints enter (2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Weighted rows `Omega P_bar`, banded Givens QR.
    Weighted { omega: f64 },
    /// The exact limit `Omega -> infinity` (constraints eliminated).
    Eliminated,
}

enum Solver {
    Weighted(WeightedSolver),
    Eliminated(EliminatedSolver),
}

impl Solver {
    fn get(&mut self) -> &mut dyn LteSolver {
        match self {
            Solver::Weighted(s) => s,
            Solver::Eliminated(s) => s,
        }
    }
}

/// A factorized plan and its current solution.
pub struct Plan {
    reference: Trajectory,
    method: Method,
    solver: Solver,
    goal: ConstraintId,
    via: Option<(usize, ConstraintId)>,
    points: Vec<f64>,
}

/// A constraint set: the problem, the goal pin and the via pin.
type Pinned = (LteProblem, ConstraintId, Option<(usize, ConstraintId)>);

/// The problem with pins `0 -> reference start`, `n-1 -> goal` and optionally `(i, via)`.
fn problem(reference: &Trajectory, goal: &[f64], via: Option<(usize, &[f64])>) -> Result<Pinned> {
    let mut p = LteProblem::new(reference.clone(), OperatorSpec::laplacian())?;
    p.pin(0, reference.point(0))?;
    let g = p.pin(reference.len() - 1, goal)?;
    let v = match via {
        Some((i, c)) => Some((i, p.pin(i, c)?)),
        None => None,
    };
    Ok((p, g, v))
}

impl Plan {
    /// Factorizes and solves with the reference's own end as goal (the plan is the reference).
    pub fn new(reference: Trajectory, method: Method) -> Result<Self> {
        let end = reference.point(reference.len() - 1).to_vec();
        let (p, goal, via) = problem(&reference, &end, None)?;
        let solver = match method {
            Method::Weighted { omega } => Solver::Weighted(p.weighted(omega)?),
            Method::Eliminated => Solver::Eliminated(p.eliminated()?),
        };
        let points = vec![0.0; reference.points().len()];
        let mut plan = Plan {
            reference,
            method,
            solver,
            goal,
            via,
            points,
        };
        plan.solver.get().solve_into(&mut plan.points)?;
        Ok(plan)
    }

    pub fn reference(&self) -> &Trajectory {
        &self.reference
    }

    /// The current plan, row-major `(n, m)`.
    pub fn points(&self) -> &[f64] {
        &self.points
    }

    /// Replans for `goal` and `via = (index, target)`. When the via index is unchanged only
    /// the targets move (`set_target` + `solve_into`: no allocation); a new via index is a new
    /// constraint set (weighted: refactorized in place; eliminated: factorized anew).
    pub fn retarget(&mut self, goal: &[f64], via: Option<(usize, &[f64])>) -> Result<()> {
        if via.map(|v| v.0) != self.via.map(|v| v.0) {
            let (p, g, v) = problem(&self.reference, goal, via)?;
            match (&mut self.solver, self.method) {
                (Solver::Weighted(s), Method::Weighted { omega }) => s.refactor(&p, omega)?,
                _ => self.solver = Solver::Eliminated(p.eliminated()?),
            }
            (self.goal, self.via) = (g, v);
        } else {
            let s = self.solver.get();
            s.set_target(self.goal, goal)?;
            if let (Some((_, id)), Some((_, c))) = (self.via, via) {
                s.set_target(id, c)?;
            }
        }
        self.solver.get().solve_into(&mut self.points)
    }

    /// The plan at time `t`, linearly interpolated between samples, held at the ends.
    pub fn sample(&self, t: f64, out: &mut [f64]) {
        let (times, m) = (self.reference.times(), self.reference.dim());
        let k = times.partition_point(|&tk| tk <= t);
        if k == 0 || k == times.len() {
            let i = if k == 0 { 0 } else { times.len() - 1 };
            out.copy_from_slice(&self.points[i * m..(i + 1) * m]);
            return;
        }
        let s = (t - times[k - 1]) / (times[k] - times[k - 1]);
        let (a, b) = (
            &self.points[(k - 1) * m..k * m],
            &self.points[k * m..(k + 1) * m],
        );
        for d in 0..m {
            out[d] = a[d] + s * (b[d] - a[d]);
        }
    }

    /// The `out.len() / m` plan samples after time `t` (the last sample repeated past the end).
    pub fn window(&self, t: f64, out: &mut [f64]) {
        let (times, m) = (self.reference.times(), self.reference.dim());
        let first = times.partition_point(|&tk| tk <= t);
        for (j, row) in out.chunks_exact_mut(m).enumerate() {
            let i = (first + j).min(times.len() - 1);
            row.copy_from_slice(&self.points[i * m..(i + 1) * m]);
        }
    }
}
