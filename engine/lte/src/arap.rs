//! As-rigid-as-possible LTE (Sec. 2.5, after Sorkine & Alexa, thesis ref. \[280\]): alternate the linear
//! solve (2.4) with per-point rotations `R_i` (Arun's best rotation between the edges
//! `[p_i - p_{i-1}, p_i - p_{i+1}]` of the reference and of the current deformed path).
//!
//! How a row's local coordinate is rotated depends on its support:
//! * rows touching three or more points (graph Laplacian, `L2`, ..) rotate with the centre
//!   point: `delta_hat_i = R_i delta_i`, the thesis' reading (Sec. 2.5). Fast, but this
//!   fixed-point iteration does not minimise a fixed energy and may stall or drift for large
//!   rotations of curly paths.
//! * edge rows (`L1`, two points `i, i+1`) rotate with `(R_i + R_{i+1}) / 2`: the global step of
//!   Sorkine & Alexa, which minimises `E2` exactly; every round decreases `E2` monotonically.
//!   [`arap_problem`] builds this "full ARAP optimization" from any problem.

use crate::error::{LteError, Result};
use crate::operator::{Operator, OperatorSpec};
use crate::problem::LteProblem;
use crate::rotation::{apply, best_rotation_into};
use crate::solve::LteSolver;
use crate::trajectory::Trajectory;

/// Iteration controls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArapOptions {
    /// Maximal number of rotate-and-solve rounds.
    pub max_iterations: usize,
    /// Stop when no coordinate moves more than this between rounds.
    pub tolerance: f64,
}

impl Default for ArapOptions {
    fn default() -> Self {
        Self { max_iterations: 50, tolerance: 1e-9 }
    }
}

/// The ARAP result.
#[derive(Debug, Clone)]
pub struct ArapResult {
    pub trajectory: Trajectory,
    /// Per point the rotation reference -> deformed, row-major `(n, m, m)`.
    pub rotations: Vec<f64>,
    /// Rounds performed.
    pub iterations: usize,
    /// Largest coordinate change in the last round.
    pub last_change: f64,
}

/// Per point `i` the best rotation (written row-major `(m, m)` at `out[i*m*m..]`) taking the
/// edges of `from` at `i` onto the edges of `to` at `i`.
pub(crate) fn point_rotations(from: &[f64], to: &[f64], m: usize, out: &mut [f64]) {
    let n = from.len() / m;
    let mut a = vec![0.0; 2 * m];
    let mut b = vec![0.0; 2 * m];
    for i in 0..n {
        let mut k = 0;
        for j in [i.wrapping_sub(1), i + 1] {
            if j < n {
                for d in 0..m {
                    a[k * m + d] = from[i * m + d] - from[j * m + d];
                    b[k * m + d] = to[i * m + d] - to[j * m + d];
                }
                k += 1;
            }
        }
        best_rotation_into(&a[..k * m], &b[..k * m], m, &mut out[i * m * m..(i + 1) * m * m]);
    }
}

/// Runs ARAP on a factorized solver (weighted or eliminated); the factorization is reused for
/// every round. The solver's `Delta` is restored afterwards.
pub fn arap<S: LteSolver + ?Sized>(solver: &mut S, options: ArapOptions) -> Result<ArapResult> {
    if options.max_iterations == 0 {
        return Err(LteError::InvalidParameter { what: "max_iterations", value: 0.0, expected: "at least one ARAP round" });
    }
    let reference = solver.reference().clone();
    let m = reference.dim();
    let n = reference.len();
    let base = solver.delta().to_vec();
    let spans = solver.row_spans().to_vec();
    let mm = m * m;
    let mut avg = vec![0.0; mm];
    let mut x = vec![0.0; n * m];
    let mut next = vec![0.0; n * m];
    let mut rot = vec![0.0; n * m * m];
    solver.solve_into(&mut x)?;
    let mut iterations = 0;
    let mut change = f64::INFINITY;
    while iterations < options.max_iterations {
        point_rotations(reference.points(), &x, m, &mut rot);
        {
            let delta = solver.delta_mut();
            for (r, &(a, b)) in spans.iter().enumerate() {
                let out = &mut delta[r * m..(r + 1) * m];
                if b == a + 1 {
                    for k in 0..mm {
                        avg[k] = 0.5 * (rot[a * mm + k] + rot[b * mm + k]);
                    }
                    apply(&avg, &base[r * m..(r + 1) * m], out);
                } else {
                    let c = (a + b) / 2;
                    apply(&rot[c * mm..(c + 1) * mm], &base[r * m..(r + 1) * m], out);
                }
            }
        }
        solver.solve_into(&mut next)?;
        change = x.iter().zip(&next).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        std::mem::swap(&mut x, &mut next);
        iterations += 1;
        if change <= options.tolerance {
            break;
        }
    }
    point_rotations(reference.points(), &x, m, &mut rot);
    solver.delta_mut().copy_from_slice(&base);
    Ok(ArapResult { trajectory: reference.with_points(x), rotations: rot, iterations, last_change: change })
}

/// The full ARAP optimisation of `problem` (Sorkine & Alexa; minimises `E2` with uniform
/// weights): same reference and constraints, operator `L1`, positional constraints eliminated
/// exactly and other constraints met exactly (see [`crate::LteProblem::eliminated`]).
pub fn arap_problem(problem: &LteProblem, options: ArapOptions) -> Result<ArapResult> {
    let mut edge = LteProblem::new(problem.reference().clone(), OperatorSpec::single(Operator::FiniteDifference { order: 1 }))?;
    for c in problem.constraints() {
        edge.add(c.clone())?;
    }
    let mut solver = edge.eliminated()?;
    arap(&mut solver, options)
}
