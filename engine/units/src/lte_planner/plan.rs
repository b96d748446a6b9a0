//! The replanned trajectory: LTE (thesis (2.4)) with the start pinned to the reference start,
//! the end pinned to the goal and an optional via point.
//!
//! Continuity on a replan: when the goal or via point changes at time `t` while the plan is
//! being followed, the samples `k` and `k + 1` around `t` (`t_k <= t < t_{k+1}`) are pinned
//! to the current plan ("hold" pins). The commanded reference, linearly interpolated between
//! samples, then keeps its value and its slope on `[t_k, t_{k+1}]`: position and velocity are
//! continuous and the new targets act from `t_{k+2}` on, where LTE bends the remaining
//! reference towards them. The samples before `k` are the past and stay as they were.
//! For the graph Laplacian the displacement `P_s - P_ref` is linear between pins, so the slope
//! changes at `t_{k+1}` by the displacement still to go divided by the remaining samples (small
//! for a goal far ahead; measured in `tests/planner_system.rs`). With
//! fewer than one free sample left before the goal (`k + 2 >= n`) no hold is possible; the
//! plan is then retargeted as a whole.
//!
//! Targets that move with an unchanged constraint set (no hold, same via index) reuse the
//! factorization (`set_target` + `solve_into`, no allocation); a hold or a new via index is a
//! new constraint set: the kept problem is re-pinned in place (`LteProblem::repin`) and
//! refactorized in place (weighted or eliminated alike), reusing the factor storage (no
//! allocation once it has grown).

use mimic_lte::{ConstraintId, EliminatedSolver, LteProblem, LteSolver, OperatorSpec, Result, Trajectory, WeightedSolver};

/// How the constraints enter (2.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Weighted rows `Omega P_bar`, banded Givens QR.
    Weighted { omega: f64 },
    /// The exact limit `Omega -> infinity` (constraints eliminated).
    Eliminated,
}

// One per planner, made once and never moved in a loop: the size difference costs nothing.
#[allow(clippy::large_enum_variant)]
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

/// The constraint set a factorization was built for.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pins {
    goal: ConstraintId,
    via: Option<(usize, ConstraintId)>,
    /// Hold pins at samples `k` and `k + 1`.
    hold: Option<usize>,
}

/// A factorized plan. The plan's samples live in a caller-owned buffer (the unit keeps them in
/// its variable store, so saved states include them).
pub struct Plan {
    reference: Trajectory,
    /// The problem of the current constraint set, re-pinned in place at each new set.
    problem: LteProblem,
    /// Weighted or eliminated, as the method chose (the weight lives in the solver).
    solver: Solver,
    pins: Pins,
    /// Solve target, `(n, m)`: the past is copied back from the current plan after a hold.
    scratch: Vec<f64>,
}

/// At most four pins: the start (or the two hold pins), the goal and a via point.
type PinSet<'a> = ([(usize, &'a [f64]); 4], usize);

/// The pins `0 -> reference start` (or the hold pins), `n-1 -> goal` and optionally
/// `(i, via)`, with their handles (positions in the set, as `LteProblem::repin` numbers
/// them); a via point at or before the held samples is in the past and left out.
fn pin_set<'a>(
    reference: &'a Trajectory,
    goal: &'a [f64],
    via: Option<(usize, &'a [f64])>,
    hold: Option<(usize, &'a [f64])>,
) -> (PinSet<'a>, Pins) {
    let m = reference.dim();
    let mut set: [(usize, &[f64]); 4] = [(0, &[]); 4];
    let mut len = 0;
    let mut push = |pin: (usize, &'a [f64])| {
        set[len] = pin;
        len += 1;
        ConstraintId(len - 1)
    };
    match hold {
        Some((k, plan)) => {
            push((k, &plan[k * m..(k + 1) * m]));
            push((k + 1, &plan[(k + 1) * m..(k + 2) * m]));
        }
        None => {
            push((0, reference.point(0)));
        }
    }
    let goal = push((reference.len() - 1, goal));
    let via = match via {
        Some((i, c)) if hold.is_none_or(|(k, _)| i > k + 1) => Some((i, push((i, c)))),
        _ => None,
    };
    let pins = Pins { goal, via, hold: hold.map(|h| h.0) };
    ((set, len), pins)
}

impl Plan {
    /// Factorizes with the reference's own end as goal and writes the plan (the reference) to
    /// `points` (`(n, m)`).
    pub fn new(reference: Trajectory, operator: OperatorSpec, method: Method, points: &mut [f64]) -> Result<Self> {
        let end = reference.point(reference.len() - 1).to_vec();
        let mut problem = LteProblem::new(reference.clone(), operator)?;
        let ((set, len), pins) = pin_set(&reference, &end, None, None);
        problem.repin(&set[..len])?;
        let solver = match method {
            Method::Weighted { omega } => Solver::Weighted(problem.weighted(omega)?),
            Method::Eliminated => Solver::Eliminated(problem.eliminated()?),
        };
        let scratch = vec![0.0; reference.points().len()];
        let mut plan = Plan { reference, problem, solver, pins, scratch };
        plan.solver.get().solve_into(points)?;
        Ok(plan)
    }

    pub fn reference(&self) -> &Trajectory {
        &self.reference
    }

    /// The sample `k` with `t_k <= t < t_{k+1}` (0 before the start, `n - 1` at the end).
    pub fn sample_index(&self, t: f64) -> usize {
        self.reference.times().partition_point(|&tk| tk <= t).saturating_sub(1)
    }

    /// Replans `points` (`(n, m)`, the current plan on entry) for `goal` and
    /// `via = (index, target)`. `hold = Some(k)` keeps samples `k` and `k + 1` and everything
    /// before them (continuity at the current time, see the module doc).
    pub fn retarget(&mut self, goal: &[f64], via: Option<(usize, &[f64])>, hold: Option<usize>, points: &mut [f64]) -> Result<()> {
        let hold = hold.filter(|&k| k + 2 < self.reference.len());
        let same_set = hold.is_none() && self.pins.hold.is_none() && via.map(|v| v.0) == self.pins.via.map(|v| v.0);
        if same_set {
            let s = self.solver.get();
            s.set_target(self.pins.goal, goal)?;
            if let (Some((_, id)), Some((_, c))) = (self.pins.via, via) {
                s.set_target(id, c)?;
            }
            return self.solver.get().solve_into(points);
        }
        let hold_pins = hold.map(|k| (k, &*points));
        let ((set, len), pins) = pin_set(&self.reference, goal, via, hold_pins);
        self.problem.repin(&set[..len])?;
        // Refactorized in place: no allocation once the storage has grown.
        match &mut self.solver {
            Solver::Weighted(s) => {
                let omega = s.omega();
                s.refactor(&self.problem, omega)?
            }
            Solver::Eliminated(s) => s.refactor(&self.problem)?,
        }
        self.pins = pins;
        self.solver.get().solve_into(&mut self.scratch)?;
        let keep = hold.map_or(0, |k| k * self.reference.dim());
        points[keep..].copy_from_slice(&self.scratch[keep..]);
        Ok(())
    }

    /// The plan `points` at time `t`, linearly interpolated between samples, held at the ends.
    pub fn sample(&self, points: &[f64], t: f64, out: &mut [f64]) {
        let (times, m) = (self.reference.times(), self.reference.dim());
        let k = times.partition_point(|&tk| tk <= t);
        if k == 0 || k == times.len() {
            let i = if k == 0 { 0 } else { times.len() - 1 };
            out.copy_from_slice(&points[i * m..(i + 1) * m]);
            return;
        }
        let s = (t - times[k - 1]) / (times[k] - times[k - 1]);
        let (a, b) = (&points[(k - 1) * m..k * m], &points[k * m..(k + 1) * m]);
        for d in 0..m {
            out[d] = a[d] + s * (b[d] - a[d]);
        }
    }

    /// The `out.len() / m` samples of `points` after time `t` (the last repeated past the end).
    pub fn window(&self, points: &[f64], t: f64, out: &mut [f64]) {
        let (times, m) = (self.reference.times(), self.reference.dim());
        let first = times.partition_point(|&tk| tk <= t);
        for (j, row) in out.chunks_exact_mut(m).enumerate() {
            let i = (first + j).min(times.len() - 1);
            row.copy_from_slice(&points[i * m..(i + 1) * m]);
        }
    }
}
