//! Sampling-based planning (thesis Sec. 2.9.3): RRT* (Alg. 1-3) and Laplacian-RRT*
//! (Alg. 4-6) with the LTE metric (2.36)-(2.38), the task-space bias (2.39), task-space
//! nearest neighbours on a kd-tree, the growing exploration ratio, multiple sampling point
//! expansion and reduced rewiring. Seeded (ChaCha8) and reproducible: the same inputs and
//! seed give the same tree bit for bit.

pub mod kdtree;
pub mod laplacian;
pub mod metric;
pub mod rrt_star;
pub mod scene;
pub mod tree;

pub use laplacian::{LaplacianParams, LaplacianResult, Rewiring, laplacian_rrt_star};
pub use metric::LteMetric;
pub use rrt_star::{RrtStarParams, RrtStarResult, rrt_star};
pub use scene::Scene;
pub use tree::Tree;

/// A user veto on tree segments (IK feasibility, joint limits, balance, Sec. 2.10.3): a
/// segment `from -> to` ending at sampling index `index` is discarded when `valid` is false.
/// Closures `FnMut(&[f64], &[f64], usize) -> bool` implement it.
pub trait Validity {
    /// Whether the segment may enter the tree.
    fn valid(&mut self, from: &[f64], to: &[f64], index: usize) -> bool;
}

impl<F: FnMut(&[f64], &[f64], usize) -> bool> Validity for F {
    fn valid(&mut self, from: &[f64], to: &[f64], index: usize) -> bool {
        self(from, to, index)
    }
}

/// Accepts every segment.
#[derive(Debug, Clone, Copy, Default)]
pub struct AlwaysValid;

impl Validity for AlwaysValid {
    fn valid(&mut self, _: &[f64], _: &[f64], _: usize) -> bool {
        true
    }
}

/// CPU time of the calling thread in seconds (Linux: the first field of
/// `/proc/thread-self/schedstat`, nanoseconds on a CPU), `None` where unavailable.
pub fn thread_cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Counters of one planner run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanStats {
    /// Nodes added to the tree (`p_new`, goal included).
    pub nodes_added: usize,
    /// `Parent(-Id)` picked a parent other than the nearest node.
    pub parent_rewires: usize,
    /// `Rewire(-Id)` moved an existing node (goal re-parenting included).
    pub rewires: usize,
    /// Segment checks (`CollisionFree` and validity).
    pub collision_checks: usize,
    /// First iteration (1-based) with a path to the goal.
    pub first_solution_iteration: Option<usize>,
    /// Wall time to the first solution.
    pub first_solution_seconds: Option<f64>,
    /// Best cost after every iteration (`inf` before the first solution).
    pub cost_history: Vec<f64>,
    /// `(tree size, elapsed seconds)` after every 1000th iteration (Fig. 2.19).
    pub time_at_1000: Vec<(usize, f64)>,
    /// CPU time of the planning thread (seconds since the start) after every 1000th
    /// iteration, where the OS reports it (Linux `/proc/thread-self/schedstat`; empty
    /// elsewhere). Unlike the wall time it does not count time the thread waited for a core.
    pub cpu_at_1000: Vec<f64>,
    /// Final tree size.
    pub tree_nodes: usize,
    /// Total wall time.
    pub seconds: f64,
}

impl PlanStats {
    /// Rewiring operations (Parent + Rewire) per new node (Fig. 2.18).
    pub fn rewiring_share(&self) -> f64 {
        (self.parent_rewires + self.rewires) as f64 / self.nodes_added.max(1) as f64
    }
}
