//! # mimic-lte: Laplacian trajectory editing
//!
//! Implements Sec. 2.4-2.8 of the thesis: a trajectory `P in R^{n x m}` is deformed so that
//! its local path properties `L P = Delta` (2.2) are kept while constraints `P_bar P = C_bar`
//! hold, solving `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]` (2.4).
//!
//! Layout conventions: every point buffer is row-major `(n, m)` `&[f64]`; every target is
//! `(m,)`. Start with [`Trajectory`], [`OperatorSpec`], [`LteProblem`], then pick a solver:
//! [`LteProblem::weighted`] (banded Givens QR, weight-aware; faer's supernodal sparse QR for
//! row sets that are not banded) or [`LteProblem::eliminated`] (exact limit
//! `Omega -> infinity`). Both implement [`LteSolver`] and reuse their factorization when targets
//! change (replanning).
//!
//! Beyond the linear solve: [`arap()`] (nonlinear deformation, Sec. 2.5), [`similarity`] (E1-E4),
//! [`bounds`] (leader-follower bound, spline LTE of Theorem 1, Bernstein hulls), [`multires`]
//! (Sec. 2.7) and [`coop`] (several agents, Sec. 2.8). Design notes and measurements:
//! `docs/lte.md`.
//!
//! ```
//! use mimic_lte::{LteProblem, LteSolver, OperatorSpec, Trajectory};
//!
//! // A straight line of 50 points in 2D, 10 ms apart.
//! let points: Vec<f64> = (0..50).flat_map(|i| [i as f64 * 0.1, 0.0]).collect();
//! let reference = Trajectory::equitemporal(points, 2, 0.01)?;
//! let mut problem = LteProblem::new(reference, OperatorSpec::laplacian())?;
//! problem.pin(0, &[0.0, 0.0])?;
//! let lift = problem.pin(25, &[2.5, 1.0])?;
//! problem.pin(49, &[4.9, 0.0])?;
//!
//! let mut solver = problem.eliminated()?; // exact limit Omega -> infinity
//! let deformed = solver.solve()?;
//! assert_eq!(deformed.point(25), &[2.5, 1.0]);
//!
//! // Replanning: only the target moves, the factorization is reused, nothing is allocated.
//! let mut out = vec![0.0; 50 * 2];
//! solver.set_target(lift, &[2.5, -1.0])?;
//! solver.solve_into(&mut out)?;
//! assert_eq!(&out[50..52], &[2.5, -1.0]);
//! # Ok::<(), mimic_lte::LteError>(())
//! ```

pub mod arap;
pub mod bounds;
mod constraint;
pub mod coop;
mod error;
pub mod multires;
mod operator;
mod problem;
pub mod rotation;
mod rows;
pub mod similarity;
pub mod solve;
mod trajectory;

pub use arap::{ArapOptions, ArapResult, arap, arap_problem};
pub use constraint::{Constraint, ConstraintId};
pub use coop::{CoopProblem, CoopSolver};
pub use error::{LteError, Result};
pub use operator::{Operator, OperatorSpec, Umbrella};
pub use problem::LteProblem;
pub use solve::{EliminatedSolver, FreeFactor, LteSolver, QrBackend, WeightedSolver};
pub use trajectory::Trajectory;
