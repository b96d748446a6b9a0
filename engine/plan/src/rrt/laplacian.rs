//! Laplacian-RRT* (thesis Alg. 4-6, Sec. 2.9.3): a tree of indexed sampling points grown from
//! the start (index 0) towards the goal (index `n - 1`), with the LTE metric (2.38) as cost.
//!
//! One iteration (Alg. 4):
//! * **Sample** `p_rand` uniformly in the scene box (and, unbiased, `id_rand` uniformly in
//!   `1..n`).
//! * **Nearest.** Unbiased: the node of index `id_rand - 1` nearest to `p_rand` in position.
//!   Biased ("task space nearest neighbors"): the node whose optimal continuation `p_hat` is
//!   nearest to `p_rand`, whatever its index (justified by the index-independent sensitivity of
//!   Fig. 2.12); `id_rand` is its index + 1.
//! * **Approach.** Unbiased: a step of at most `step` from the nearest node towards `p_rand`.
//!   Biased (2.39): `p_new = p_hat + alpha_r (p_rand - p_hat)` with the growing exploration
//!   ratio `alpha_r = min(phi_r it^kappa_r, 1)`.
//! * **ParentId** (Alg. 5): among nodes of index `id - 1` within `near_radius` (of `p_new` in
//!   position, unbiased; of `p_new` in `p_hat`, biased) the parent of least
//!   `Cost(y) + dist(y -> p_new)` with a collision-free, valid segment.
//! * **RewireId** (Alg. 6): nodes of index `id + 1` (found near `p_new`, unbiased, or near
//!   `p_hat(new)`, biased: "nearest neighbour search over `p_hat_q`") are moved under the new
//!   node when that lowers their cost; the combination `{p_{i-2}, p_{i-1}, p_i}` is checked for
//!   the node's children too (their acceleration term changes with their grandparent), and a
//!   rewire is taken only if no child gets more expensive, so costs never increase. `Full`
//!   rewiring also tries nodes of index `id + 2` under the new node's children; `Reduced`
//!   stops at `id + 1` over a Near set; `NearestOnly` (the biased default, the thesis'
//!   reduced rewiring read literally, see [`Rewiring`]) considers the single node of least
//!   offset in ParentId and RewireId; `None` skips the step.
//! * **Multiple sampling point expansion**: the new node is extended `sigma_r - 1` more times
//!   by its optimal continuation (no offset), each segment checked.
//!
//! Index `n - 1` is the goal, pinned (2.37): a node of index `n - 2` connects to the goal
//! position when the segment is free, and the single goal node keeps the cheapest parent.

#![allow(clippy::needless_range_loop)] // coordinate loops over several buffers read best indexed

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};
use crate::rrt::kdtree::{Entry, K, KdTree};
use crate::rrt::metric::LteMetric;
use crate::rrt::scene::Scene;
use crate::rrt::tree::{NO_PARENT, Tree};
use crate::rrt::{PlanStats, Validity, thread_cpu_seconds};
use mimic_lte::Trajectory;

/// How much of Alg. 6 runs.
///
/// **Default of the biased planner: [`Rewiring::NearestOnly`].** Sec. 2.9.3, "Reduced
/// rewiring": checking every combination `{p_{i-2}, p_{i-1}, p_i}` is the bottleneck
/// (`O(n_t^2 / n^2)` checks); with `p_q = p_hat_q + dp_q` the cost depends quadratically on the
/// offset `dp_q`, so "the problem is reduced to find the node with minimal offset", "a nearest
/// neighbor search over `p_hat_q` when rewiring", and only index `id_rand + 1` is rewired
/// (`O(n_t / n)`). We read "the node with minimal offset" literally: one nearest neighbour,
/// not a Near set. This reading is the one that reproduces Fig. 2.18 ("barely any rewiring"
/// for the biased planner: measured 0.00 parent changes and 0.14 rewires per node, against
/// 0.68 / 0.35 with k-nearest Near sets, `Reduced`). The unbiased column of Table 2.2 uses
/// neither `p_hat` nor task-space neighbours, so [`LaplacianParams::unbiased`] keeps Alg. 6 as
/// printed ([`Rewiring::Full`], radius Near sets).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rewiring {
    /// Indices `id + 1` and `id + 2` (Alg. 6 as printed).
    Full,
    /// Index `id + 1` only, over a Near set (`k_nearest` / `near_radius`): the first reading
    /// of "Reduced rewiring" (the default before; kept as an option).
    Reduced,
    /// No rewiring (the "optional simplification" after Fig. 2.18).
    None,
    /// Index `id + 1` only, and the Near sets of both ParentId and RewireId cut to the single
    /// node of least offset: one nearest neighbour over `p_hat` (ParentId, biased) or of
    /// `p_hat(new)` (RewireId) instead of a Near set. The literal reading of "Reduced
    /// rewiring" and the default of [`LaplacianParams::biased`]. Applies with `k_nearest`;
    /// the radius Near sets of `k_nearest = false` are left whole.
    NearestOnly,
}

/// Parameters (Table 2.2 / Table 2.4).
#[derive(Debug, Clone, PartialEq)]
pub struct LaplacianParams {
    /// Iterations `n_r`.
    pub iterations: usize,
    /// Velocity weight `omega_1`.
    pub w1: f64,
    /// Acceleration weight `omega_2`.
    pub w2: f64,
    /// Task-space bias (2.39) and task-space nearest neighbours.
    pub biased: bool,
    /// Growing exploration ratio `alpha_r = min(phi_r it^kappa_r, 1)` (biased only).
    pub phi_r: f64,
    /// Exponent `kappa_r`.
    pub kappa_r: f64,
    /// Multiple sampling point expansion `sigma_r >= 1` (biased only; 1 = off).
    pub sigma_r: usize,
    /// Largest step of the unbiased Approach.
    pub step: f64,
    /// Radius of the Near sets (position, or `p_hat` when biased).
    pub near_radius: f64,
    /// Near sets hold at most `k_near(N) = ceil(2 e ln N)` nodes (the k-nearest RRT* of
    /// Karaman and Frazzoli [142]) when true; all nodes within `near_radius` when false.
    /// The biased tree concentrates around the optimum, so a fixed radius alone makes the Near
    /// sets grow with the tree (measured: time per 1000 iterations rising linearly).
    pub k_nearest: bool,
    /// Rewiring variant.
    pub rewiring: Rewiring,
    /// Seed of the sampler.
    pub seed: u64,
}

impl LaplacianParams {
    /// Table 2.2, biased column (`step`, `near_radius` are the scene's scale: set them), with
    /// the literal reading of reduced rewiring ([`Rewiring::NearestOnly`]).
    pub fn biased(iterations: usize, near_radius: f64, seed: u64) -> Self {
        Self {
            iterations,
            w1: 0.1,
            w2: 1.0,
            biased: true,
            phi_r: 2e-4,
            kappa_r: 0.5,
            sigma_r: 3,
            step: near_radius,
            near_radius,
            k_nearest: true,
            rewiring: Rewiring::NearestOnly,
            seed,
        }
    }

    /// Table 2.2, unbiased column: no bias, no task-space nearest neighbours, no growing
    /// exploration, single-point expansion, full rewiring.
    pub fn unbiased(iterations: usize, step: f64, near_radius: f64, seed: u64) -> Self {
        Self {
            iterations,
            w1: 0.1,
            w2: 1.0,
            biased: false,
            phi_r: 0.0,
            kappa_r: 0.0,
            sigma_r: 1,
            step,
            near_radius,
            k_nearest: false,
            rewiring: Rewiring::Full,
            seed,
        }
    }

    fn validate(&self) -> Result<()> {
        let bad = |name, value, reason| Err(PlanError::InvalidParameter { name, value, reason });
        if self.iterations == 0 {
            return bad("iterations", 0.0, "must be >= 1");
        }
        if self.sigma_r == 0 {
            return bad("sigma_r", 0.0, "must be >= 1");
        }
        for (name, v) in [("phi_r", self.phi_r), ("kappa_r", self.kappa_r), ("w1", self.w1), ("w2", self.w2)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be finite and >= 0");
            }
        }
        for (name, v) in [("step", self.step), ("near_radius", self.near_radius)] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        Ok(())
    }
}

/// The result of a successful plan.
#[derive(Debug, Clone)]
pub struct LaplacianResult {
    /// The path `(n, m)` on the reference's timestamps.
    pub path: Trajectory,
    /// Its `d_sum` (2.37).
    pub d_sum: f64,
    /// Counters and the cost history.
    pub stats: PlanStats,
    /// The final tree (for plots).
    pub tree: Tree,
}

/// Plans with Laplacian-RRT* around the scene's obstacles, keeping the shape of `reference`.
/// `validity` can veto any tree segment (IK feasibility, joint limits, balance, Sec. 2.10.3).
///
/// Errors: dimension mismatches, bad parameters, start or goal in collision, and
/// [`PlanError::NoSolution`] when no path reached the goal within the iterations.
pub fn laplacian_rrt_star(
    reference: &Trajectory,
    scene: &Scene,
    params: &LaplacianParams,
    validity: &mut dyn Validity,
) -> Result<LaplacianResult> {
    params.validate()?;
    let m = reference.dim();
    if m != scene.dim() {
        return Err(PlanError::DimensionMismatch { expected: scene.dim(), got: m });
    }
    let metric = LteMetric::new(reference, params.w1, params.w2, 1)?;
    let n = metric.len();
    let start = reference.point(0).to_vec();
    let goal = reference.point(n - 1).to_vec();
    scene.check_endpoint("start", &start)?;
    scene.check_endpoint("goal", &goal)?;
    let mut planner = Planner::new(&metric, scene, params, validity, &start);
    let t0 = Instant::now();
    planner.run(params, &goal, t0);
    planner.finish(reference, t0)
}

struct Planner<'a> {
    metric: &'a LteMetric,
    scene: &'a Scene,
    biased: bool,
    rewiring: Rewiring,
    near_radius: f64,
    k_nearest: bool,
    validity: &'a mut dyn Validity,
    rng: ChaCha8Rng,
    tree: Tree,
    /// Position keys `[p, 0]`, one kd-tree per sampling index (`by_pos[i]` holds the nodes of
    /// index `i`).
    by_pos: Vec<KdTree>,
    /// Continuation keys `[p_hat, 0]` (biased Nearest, any index), stamped with the node's
    /// stamp.
    by_hat_any: KdTree,
    /// Continuation keys `[p_hat, 0]`, one kd-tree per sampling index (biased Near sets of one
    /// index). One tree per index, not one tree with `scale * index` as a fourth key:
    /// there, a subtree holding many nodes of index `i` and a few of `i + 1` keeps splitting on
    /// the index axis at a median of value `i`, every such split sends a query of index `i`
    /// down both sides, and the k-nearest search visited a share of all nodes of the index
    /// (measured: time per 1000 iterations grew about linearly with the tree, Fig. 2.19).
    by_hat: Vec<KdTree>,
    goal_node: Option<u32>,
    stats: PlanStats,
    // scratch
    near: Vec<Entry>,
    knn: Vec<(f64, Entry)>,
    stack: Vec<u32>,
    hat: Vec<f64>,
    p_new: Vec<f64>,
    p_rand: Vec<f64>,
}

impl<'a> Planner<'a> {
    fn new(metric: &'a LteMetric, scene: &'a Scene, params: &LaplacianParams, validity: &'a mut dyn Validity, start: &[f64]) -> Self {
        let m = start.len();
        let mut p = Self {
            metric,
            scene,
            biased: params.biased,
            rewiring: params.rewiring,
            near_radius: params.near_radius,
            k_nearest: params.k_nearest,
            validity,
            rng: ChaCha8Rng::seed_from_u64(params.seed),
            tree: Tree::new(start),
            by_pos: vec![KdTree::new(); metric.len()],
            by_hat_any: KdTree::new(),
            by_hat: vec![KdTree::new(); metric.len()],
            goal_node: None,
            stats: PlanStats::default(),
            near: Vec::new(),
            knn: Vec::new(),
            stack: Vec::new(),
            hat: vec![0.0; m],
            p_new: vec![0.0; m],
            p_rand: vec![0.0; m],
        };
        p.index_node(0);
        p
    }

    /// The kd key of a position (`[p, 0..]`: the index selects the tree, not a coordinate).
    fn key(p: &[f64]) -> [f64; K] {
        let mut k = [0.0; K];
        k[..p.len()].copy_from_slice(p);
        k
    }

    /// `p_hat` of node `i` (its optimal next point) into `out`.
    fn continuation(&self, i: u32, out: &mut [f64]) {
        let node = self.tree.node(i);
        let prev = self.tree.parent(i).map(|q| self.tree.pos(q));
        self.metric.continuation(node.index, 1, self.tree.pos(i), prev, out);
    }

    /// Inserts node `i` into the position tree and (biased) its continuation key.
    fn index_node(&mut self, i: u32) {
        let node = *self.tree.node(i);
        let key = Self::key(self.tree.pos(i));
        self.by_pos[node.index].insert(key, i, 0);
        self.refresh_hat(i);
    }

    fn refresh_hat(&mut self, i: u32) {
        let node = *self.tree.node(i);
        if self.biased && node.index + 1 < self.metric.len() {
            let mut hat = std::mem::take(&mut self.hat);
            self.continuation(i, &mut hat);
            let key = Self::key(&hat);
            self.by_hat_any.insert(key, i, node.stamp);
            self.by_hat[node.index].insert(key, i, node.stamp);
            self.hat = hat;
        }
    }

    /// Edge cost of a point `p` at `index` under `parent`.
    fn edge(&self, index: usize, p: &[f64], parent: u32) -> f64 {
        let g = self.tree.parent(parent).map(|g| self.tree.pos(g));
        self.metric.edge_cost(index, p, self.tree.pos(parent), g)
    }

    fn segment_ok(&mut self, from: &[f64], to: &[f64], index: usize) -> bool {
        self.stats.collision_checks += 1;
        self.scene.segment_free(from, to) && self.validity.valid(from, to, index)
    }

    fn run(&mut self, params: &LaplacianParams, goal: &[f64], t0: Instant) {
        let n = self.metric.len();
        let m = self.metric.dim();
        let (lo, hi) = (self.scene.lo().to_vec(), self.scene.hi().to_vec());
        let cpu0 = thread_cpu_seconds();
        for it in 1..=params.iterations {
            for k in 0..m {
                self.p_rand[k] = self.rng.random_range(lo[k]..hi[k]);
            }
            let nearest = if self.biased {
                let tree = &self.tree;
                let q = Self::key(&self.p_rand);
                self.by_hat_any.nearest(&q, |e| e.stamp == tree.node(e.item).stamp).map(|(e, _)| e.item)
            } else {
                let id_rand = self.rng.random_range(1..n);
                let q = Self::key(&self.p_rand);
                // `by_pos[i]` holds only nodes of index `i` (indices never change).
                self.by_pos[id_rand - 1].nearest(&q, |_| true).map(|(e, _)| e.item)
            };
            if let Some(mut from) = nearest {
                // Approach.
                if self.biased {
                    let alpha = (params.phi_r * (it as f64).powf(params.kappa_r)).min(1.0);
                    let mut hat = std::mem::take(&mut self.hat);
                    self.continuation(from, &mut hat);
                    for k in 0..m {
                        self.p_new[k] = hat[k] + alpha * (self.p_rand[k] - hat[k]);
                    }
                    self.hat = hat;
                } else {
                    let p = self.tree.pos(from);
                    let d: f64 = (0..m).map(|k| (self.p_rand[k] - p[k]).powi(2)).sum::<f64>().sqrt();
                    let s = if d > params.step { params.step / d } else { 1.0 };
                    for k in 0..m {
                        self.p_new[k] = p[k] + s * (self.p_rand[k] - p[k]);
                    }
                }
                let sigma = if self.biased { params.sigma_r } else { 1 };
                for s in 0..sigma {
                    let index = self.tree.node(from).index + 1;
                    if index == n - 1 {
                        self.connect_goal(from, goal);
                        break;
                    }
                    let p_new = std::mem::take(&mut self.p_new);
                    let added = self.extend(from, &p_new, index);
                    self.p_new = p_new;
                    let Some(new) = added else { break };
                    if index == n - 2 {
                        self.connect_goal(new, goal);
                        break;
                    }
                    from = new;
                    if s + 1 < sigma {
                        let mut p_new = std::mem::take(&mut self.p_new);
                        self.continuation(from, &mut p_new);
                        self.p_new = p_new;
                    }
                }
            }
            let best = self.goal_node.map_or(f64::INFINITY, |g| self.tree.node(g).cost);
            if best.is_finite() && self.stats.first_solution_iteration.is_none() {
                self.stats.first_solution_iteration = Some(it);
                self.stats.first_solution_seconds = Some(t0.elapsed().as_secs_f64());
            }
            self.stats.cost_history.push(best);
            if it % 1000 == 0 {
                self.stats.time_at_1000.push((self.tree.len(), t0.elapsed().as_secs_f64()));
                if let (Some(c0), Some(c)) = (cpu0, thread_cpu_seconds()) {
                    self.stats.cpu_at_1000.push(c - c0);
                }
            }
        }
    }

    /// `CollisionFree` + `ParentId` + `RewireId` for a new point at `index` reached from
    /// `nearest`; returns the new node.
    fn extend(&mut self, nearest: u32, p_new: &[f64], index: usize) -> Option<u32> {
        let from = self.tree.pos(nearest).to_vec();
        if !self.segment_ok(&from, p_new, index) {
            return None;
        }
        // ParentId (Alg. 5).
        let mut best = nearest;
        let mut best_cost = self.tree.node(nearest).cost + self.edge(index, p_new, nearest);
        self.collect_near(p_new, index - 1, self.biased);
        let near = std::mem::take(&mut self.near);
        for e in &near {
            let y = e.item;
            if y == nearest {
                continue;
            }
            let c = self.tree.node(y).cost + self.edge(index, p_new, y);
            if c < best_cost {
                let py = self.tree.pos(y).to_vec();
                if self.segment_ok(&py, p_new, index) {
                    best = y;
                    best_cost = c;
                }
            }
        }
        self.near = near;
        if best != nearest {
            self.stats.parent_rewires += 1;
        }
        let new = self.tree.add(p_new, index, best, best_cost);
        self.stats.nodes_added += 1;
        self.index_node(new);
        // RewireId (Alg. 6).
        if self.rewiring != Rewiring::None && index + 1 < self.metric.len() - 1 {
            let mut hat = std::mem::take(&mut self.hat);
            let centre = if self.biased {
                self.continuation(new, &mut hat);
                hat.clone()
            } else {
                p_new.to_vec()
            };
            self.hat = hat;
            self.collect_near(&centre, index + 1, false);
            let near = std::mem::take(&mut self.near);
            for e in &near {
                self.try_rewire(e.item, new);
            }
            self.near = near;
            if self.rewiring == Rewiring::Full && index + 2 < self.metric.len() - 1 {
                let kids: Vec<u32> = self.tree.children(new).to_vec();
                for y in kids {
                    let py = self.tree.pos(y).to_vec();
                    self.collect_near(&py, index + 2, false);
                    let near = std::mem::take(&mut self.near);
                    for e in &near {
                        self.try_rewire(e.item, y);
                    }
                    self.near = near;
                }
            }
        }
        Some(new)
    }

    /// Fills `self.near` with nodes of `index` near `centre` (in `p_hat` keys if `by_hat`).
    fn collect_near(&mut self, centre: &[f64], index: usize, by_hat: bool) {
        self.near.clear();
        let tree = &self.tree;
        if self.k_nearest {
            let k = if self.rewiring == Rewiring::NearestOnly {
                1
            } else {
                (2.0 * std::f64::consts::E * (tree.len() as f64).ln()).ceil() as usize
            };
            let k = k.max(1);
            let tree_of_index = if by_hat { &self.by_hat[index] } else { &self.by_pos[index] };
            let q = Self::key(centre);
            tree_of_index.k_nearest(
                &q,
                k,
                self.near_radius,
                // One tree per index: only the stamps of `p_hat` keys need checking.
                |e| !by_hat || e.stamp == tree.node(e.item).stamp,
                &mut self.knn,
            );
            self.near.extend(self.knn.iter().map(|(_, e)| *e));
            return;
        }
        if by_hat {
            let q = Self::key(centre);
            self.by_hat[index].within(&q, self.near_radius, |e| e.stamp == tree.node(e.item).stamp, &mut self.near);
        } else {
            let q = Self::key(centre);
            self.by_pos[index].within(&q, self.near_radius, |_| true, &mut self.near);
        }
    }

    /// Moves `y` under `parent` if that lowers `y`'s cost and no child of `y` gets dearer
    /// (the `{p_{i-2}, p_{i-1}, p_i}` combination check of Alg. 6).
    fn try_rewire(&mut self, y: u32, parent: u32) -> bool {
        if self.tree.parent(y) == Some(parent) || y == parent {
            return false;
        }
        let node = *self.tree.node(y);
        let py = self.tree.pos(y).to_vec();
        let new_cost = self.tree.node(parent).cost + self.edge(node.index, &py, parent);
        if new_cost >= node.cost - 1e-12 * node.cost.abs().max(1e-300) {
            return false;
        }
        // Children: their acceleration term sees the new grandparent.
        let pp = self.tree.pos(parent).to_vec();
        let mut child_costs = Vec::with_capacity(self.tree.children(y).len());
        for &z in self.tree.children(y) {
            let zn = self.tree.node(z);
            let c = new_cost + self.metric.edge_cost(zn.index, self.tree.pos(z), &py, Some(&pp));
            if c > zn.cost {
                return false;
            }
            child_costs.push((z, c));
        }
        if !self.segment_ok(&pp, &py, node.index) {
            return false;
        }
        self.tree.reparent(y, parent, new_cost);
        self.stats.rewires += 1;
        for (z, c) in child_costs {
            let delta = c - self.tree.node(z).cost;
            self.tree.set_cost(z, c);
            let mut stack = std::mem::take(&mut self.stack);
            self.tree.shift_subtree_costs(z, delta, &mut stack);
            self.stack = stack;
        }
        self.refresh_hat(y);
        true
    }

    /// Connects node `from` (index `n - 2`) to the pinned goal if the segment is free and the
    /// cost beats the current goal parent.
    fn connect_goal(&mut self, from: u32, goal: &[f64]) {
        let n = self.metric.len();
        let cost = self.tree.node(from).cost + self.edge(n - 1, goal, from);
        if let Some(g) = self.goal_node
            && cost >= self.tree.node(g).cost
        {
            return;
        }
        let pf = self.tree.pos(from).to_vec();
        if !self.segment_ok(&pf, goal, n - 1) {
            return;
        }
        match self.goal_node {
            Some(g) => {
                self.tree.reparent(g, from, cost);
                self.stats.rewires += 1;
            }
            None => {
                let g = self.tree.add(goal, n - 1, from, cost);
                self.stats.nodes_added += 1;
                self.goal_node = Some(g);
            }
        }
    }

    fn finish(mut self, reference: &Trajectory, t0: Instant) -> Result<LaplacianResult> {
        self.stats.seconds = t0.elapsed().as_secs_f64();
        self.stats.tree_nodes = self.tree.len();
        let Some(g) = self.goal_node else {
            return Err(PlanError::NoSolution { iterations: self.stats.cost_history.len(), nodes: self.tree.len() });
        };
        let ids = self.tree.path_to(g);
        debug_assert_eq!(ids.len(), self.metric.len());
        debug_assert!(ids.iter().all(|&i| self.tree.node(i).parent != NO_PARENT || i == 0));
        let m = self.metric.dim();
        let mut pts = Vec::with_capacity(ids.len() * m);
        for &i in &ids {
            pts.extend_from_slice(self.tree.pos(i));
        }
        let d_sum = self.metric.d_sum(&pts)?;
        let path = Trajectory::new(pts, reference.times().to_vec(), m)?;
        Ok(LaplacianResult { path, d_sum, stats: self.stats, tree: self.tree })
    }
}
