//! Adapting the prototype to a moved environment by Laplacian trajectory editing (thesis
//! Sec. 3.9.2: "by deforming the trajectory through LTE"; (2.4), graph Laplacian, pins
//! eliminated exactly).
//!
//! The pins are chosen once, in the demonstrations' frame: the start (fixed), every prototype
//! point inside the obstacle's box `obstacle_demo +- half_extent` (moves rigidly with the
//! obstacle) and every point within `goal_radius` of the prototype's end (moves rigidly
//! with the goal). A moved obstacle or goal then only moves pin targets: `set_target` +
//! `solve_into` on the kept factorization, no allocation.

use mimic_lte::{ConstraintId, EliminatedSolver, LteError, LteProblem, LteSolver, OperatorSpec, Trajectory};

/// What a pin follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Obstacle,
    Goal,
}

/// The prototype, its pins and the factorized LTE problem.
pub struct Adaptation {
    m: usize,
    reference: Vec<f64>,
    pins: Vec<(usize, Anchor, ConstraintId)>,
    solver: EliminatedSolver,
    target: Vec<f64>,
}

impl Adaptation {
    /// Pins of `points` `(n, m)` (see the module doc).
    pub fn new(
        points: &[f64],
        times: &[f64],
        m: usize,
        obstacle_demo: &[f64],
        half_extent: &[f64],
        goal_radius: f64,
    ) -> Result<Self, LteError> {
        let n = times.len();
        let end = &points[(n - 1) * m..];
        let mut anchors = vec![(0, Anchor::Start)];
        for i in 1..n {
            let p = &points[i * m..(i + 1) * m];
            let in_box = (0..m).all(|d| (p[d] - obstacle_demo[d]).abs() <= half_extent[d]);
            let near_goal = p.iter().zip(end).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt() <= goal_radius;
            if near_goal || i == n - 1 {
                anchors.push((i, Anchor::Goal));
            } else if in_box {
                anchors.push((i, Anchor::Obstacle));
            }
        }
        let mut problem = LteProblem::new(Trajectory::new(points.to_vec(), times.to_vec(), m)?, OperatorSpec::laplacian())?;
        let mut pins = Vec::with_capacity(anchors.len());
        for (i, a) in anchors {
            pins.push((i, a, problem.pin(i, &points[i * m..(i + 1) * m])?));
        }
        let solver = problem.eliminated()?;
        Ok(Adaptation { m, reference: points.to_vec(), pins, solver, target: vec![0.0; m] })
    }

    /// How many points follow each anchor: `(start, obstacle, goal)`.
    pub fn pin_counts(&self) -> (usize, usize, usize) {
        let count = |a: Anchor| self.pins.iter().filter(|p| p.1 == a).count();
        (count(Anchor::Start), count(Anchor::Obstacle), count(Anchor::Goal))
    }

    /// The deformed prototype into `out` `(n, m)` for obstacle and goal displacements.
    /// Allocation free.
    pub fn solve(&mut self, obstacle_shift: &[f64], goal_shift: &[f64], out: &mut [f64]) -> Result<(), LteError> {
        let m = self.m;
        for &(i, anchor, id) in &self.pins {
            for d in 0..m {
                let shift = match anchor {
                    Anchor::Start => 0.0,
                    Anchor::Obstacle => obstacle_shift[d],
                    Anchor::Goal => goal_shift[d],
                };
                self.target[d] = self.reference[i * m + d] + shift;
            }
            self.solver.set_target(id, &self.target)?;
        }
        self.solver.solve_into(out)
    }
}
