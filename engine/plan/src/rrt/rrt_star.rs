//! RRT* (thesis Alg. 1-3, Karaman and Frazzoli [142]) with Euclidean path length as cost:
//! Sample (uniform in the box, goal with probability `goal_bias`), Nearest (kd-tree),
//! Approach (a step of at most `step`), CollisionFree, Parent (least cost among the nodes
//! within `r_N = min(gamma (ln N / N)^(1/m), near_radius)`), Rewire (with cost propagation
//! to the subtree). The goal is reached when a node within `step` of it connects by a free
//! segment; the single goal node keeps the cheapest parent.

#![allow(clippy::needless_range_loop)] // coordinate loops over several buffers read best indexed

use std::time::Instant;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::error::{PlanError, Result};
use crate::rrt::kdtree::{Entry, K, KdTree};
use crate::rrt::scene::Scene;
use crate::rrt::tree::Tree;
use crate::rrt::{PlanStats, Validity};

/// RRT* parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RrtStarParams {
    /// Iterations.
    pub iterations: usize,
    /// Approach step `alpha_r` (largest edge length).
    pub step: f64,
    /// `gamma` of the shrinking Near radius.
    pub gamma: f64,
    /// Upper bound of the Near radius.
    pub near_radius: f64,
    /// Probability of sampling the goal.
    pub goal_bias: f64,
    /// Seed.
    pub seed: u64,
}

impl RrtStarParams {
    fn validate(&self) -> Result<()> {
        let bad = |name, value, reason| Err(PlanError::InvalidParameter { name, value, reason });
        if self.iterations == 0 {
            return bad("iterations", 0.0, "must be >= 1");
        }
        for (name, v) in [("step", self.step), ("gamma", self.gamma), ("near_radius", self.near_radius)] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        if !(0.0..1.0).contains(&self.goal_bias) {
            return bad("goal_bias", self.goal_bias, "must be in [0, 1)");
        }
        Ok(())
    }
}

/// The result: a polyline from start to goal.
#[derive(Debug, Clone)]
pub struct RrtStarResult {
    /// Path points `(k, m)`.
    pub path: Vec<f64>,
    /// Its length.
    pub length: f64,
    /// Counters and the cost history.
    pub stats: PlanStats,
    /// The final tree.
    pub tree: Tree,
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

fn key(p: &[f64]) -> [f64; K] {
    let mut k = [0.0; K];
    k[..p.len()].copy_from_slice(p);
    k
}

/// Plans a shortest path from `start` to `goal`.
pub fn rrt_star(start: &[f64], goal: &[f64], scene: &Scene, params: &RrtStarParams, validity: &mut dyn Validity) -> Result<RrtStarResult> {
    params.validate()?;
    scene.check_endpoint("start", start)?;
    scene.check_endpoint("goal", goal)?;
    let m = scene.dim();
    let t0 = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    let mut tree = Tree::new(start);
    let mut kd = KdTree::new();
    kd.insert(key(start), 0, 0);
    let mut stats = PlanStats::default();
    let mut goal_node: Option<u32> = None;
    let mut near: Vec<Entry> = Vec::new();
    let mut stack = Vec::new();
    let mut p_rand = vec![0.0; m];
    let mut p_new = vec![0.0; m];
    let mut check = |a: &[f64], b: &[f64], stats: &mut PlanStats| {
        stats.collision_checks += 1;
        scene.segment_free(a, b) && validity.valid(a, b, 0)
    };
    for it in 1..=params.iterations {
        if rng.random::<f64>() < params.goal_bias {
            p_rand.copy_from_slice(goal);
        } else {
            for k in 0..m {
                p_rand[k] = rng.random_range(scene.lo()[k]..scene.hi()[k]);
            }
        }
        let (e, _) = kd.nearest(&key(&p_rand), |_| true).expect("root is stored");
        let nearest = e.item;
        let pn = tree.pos(nearest).to_vec();
        let d = dist(&pn, &p_rand);
        let s = if d > params.step { params.step / d } else { 1.0 };
        for k in 0..m {
            p_new[k] = pn[k] + s * (p_rand[k] - pn[k]);
        }
        if check(&pn, &p_new, &mut stats) {
            // Parent (Alg. 2).
            let count = tree.len() as f64 + 1.0;
            let r = (params.gamma * (count.ln() / count).powf(1.0 / m as f64)).min(params.near_radius).max(params.step);
            near.clear();
            kd.within(&key(&p_new), r, |_| true, &mut near);
            let mut best = nearest;
            let mut best_cost = tree.node(nearest).cost + dist(&pn, &p_new);
            for e in &near {
                let y = e.item;
                let c = tree.node(y).cost + dist(tree.pos(y), &p_new);
                if y != nearest && c < best_cost {
                    let py = tree.pos(y).to_vec();
                    if check(&py, &p_new, &mut stats) {
                        best = y;
                        best_cost = c;
                    }
                }
            }
            if best != nearest {
                stats.parent_rewires += 1;
            }
            let depth = tree.node(best).index + 1;
            let new = tree.add(&p_new, depth, best, best_cost);
            stats.nodes_added += 1;
            kd.insert(key(&p_new), new, 0);
            // Rewire (Alg. 3).
            for e in &near {
                let y = e.item;
                if y == best || y == 0 {
                    continue;
                }
                let c = best_cost + dist(&p_new, tree.pos(y));
                let old = tree.node(y).cost;
                if c < old - 1e-12 {
                    let py = tree.pos(y).to_vec();
                    if check(&p_new, &py, &mut stats) {
                        tree.reparent(y, new, c);
                        tree.shift_subtree_costs(y, c - old, &mut stack);
                        stats.rewires += 1;
                    }
                }
            }
            // Goal connection.
            let dg = dist(&p_new, goal);
            if dg <= params.step {
                let c = best_cost + dg;
                let better = goal_node.is_none_or(|g| c < tree.node(g).cost);
                if better && check(&p_new, goal, &mut stats) {
                    match goal_node {
                        Some(g) => {
                            tree.reparent(g, new, c);
                            stats.rewires += 1;
                        }
                        None => {
                            let g = tree.add(goal, depth + 1, new, c);
                            stats.nodes_added += 1;
                            goal_node = Some(g);
                        }
                    }
                }
            }
        }
        let best = goal_node.map_or(f64::INFINITY, |g| tree.node(g).cost);
        if best.is_finite() && stats.first_solution_iteration.is_none() {
            stats.first_solution_iteration = Some(it);
            stats.first_solution_seconds = Some(t0.elapsed().as_secs_f64());
        }
        stats.cost_history.push(best);
        if it % 1000 == 0 {
            stats.time_at_1000.push((tree.len(), t0.elapsed().as_secs_f64()));
        }
    }
    stats.seconds = t0.elapsed().as_secs_f64();
    stats.tree_nodes = tree.len();
    let Some(g) = goal_node else {
        return Err(PlanError::NoSolution { iterations: params.iterations, nodes: tree.len() });
    };
    let ids = tree.path_to(g);
    let mut path = Vec::with_capacity(ids.len() * m);
    for &i in &ids {
        path.extend_from_slice(tree.pos(i));
    }
    let length = path.chunks_exact(m).zip(path.chunks_exact(m).skip(1)).map(|(a, b)| dist(a, b)).sum();
    Ok(RrtStarResult { path, length, stats, tree })
}
