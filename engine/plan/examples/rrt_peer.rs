//! Prints, for seeds 0..N, mimic's RRT* and Laplacian-RRT* on the straight-reference scene of
//! Fig. 2.17 as CSV
//! `planner,seed,first_solution_s,first_iteration,first_cost,length_10k,cost_10k,seconds_10k`
//! (read by `benches/peers/rrt_vs_ompl.py`). The cost is the planner's own: the path length
//! for RRT*, `d_sum` (2.37) for Laplacian-RRT*; `first_cost` is the best cost in the iteration
//! of the first solution.
//!
//! `cargo run --release -p mimic-plan --example rrt_peer -- 20`

#[path = "../tests/common/mod.rs"]
mod common;

use mimic_plan::rrt::{AlwaysValid, LaplacianParams, RrtStarParams, laplacian_rrt_star, rrt_star};

fn main() {
    let seeds: u64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let (reference, scene) = common::straight_scene();
    println!("planner,seed,first_solution_s,first_iteration,first_cost,length_10k,cost_10k,seconds_10k");
    let first_cost = |h: &[f64], it: usize| h[it - 1];
    for seed in 0..seeds {
        let p = RrtStarParams { iterations: 10_000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed };
        let r = rrt_star(reference.point(0), reference.point(49), &scene, &p, &mut AlwaysValid).unwrap();
        let it = r.stats.first_solution_iteration.unwrap();
        println!(
            "mimic_rrt_star,{seed},{:.6},{it},{:.6},{:.6},{:.6},{:.6}",
            r.stats.first_solution_seconds.unwrap(),
            first_cost(&r.stats.cost_history, it),
            r.length,
            r.length,
            r.stats.seconds
        );
        let l = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, seed), &mut AlwaysValid).unwrap();
        let len: f64 = l
            .path
            .points()
            .chunks_exact(2)
            .zip(l.path.points().chunks_exact(2).skip(1))
            .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt())
            .sum();
        let it = l.stats.first_solution_iteration.unwrap();
        println!(
            "mimic_laplacian_rrt_star,{seed},{:.6},{it},{:.6e},{len:.6},{:.6e},{:.6}",
            l.stats.first_solution_seconds.unwrap(),
            first_cost(&l.stats.cost_history, it),
            l.d_sum,
            l.stats.seconds
        );
    }
}
