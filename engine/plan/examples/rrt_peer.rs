//! Prints, for seeds 0..N, mimic's RRT* and Laplacian-RRT* on the straight-reference scene of
//! Fig. 2.17 as CSV `planner,seed,first_solution_s,first_iteration,cost_10k,length_10k,seconds_10k`
//! (read by `benches/peers/rrt_vs_ompl.py`).
//!
//! `cargo run --release -p mimic-plan --example rrt_peer -- 20`

#[path = "../tests/common/mod.rs"]
mod common;

use mimic_plan::rrt::{AlwaysValid, LaplacianParams, RrtStarParams, laplacian_rrt_star, rrt_star};

fn main() {
    let seeds: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    let (reference, scene) = common::straight_scene();
    println!("planner,seed,first_solution_s,first_iteration,length_10k,seconds_10k");
    for seed in 0..seeds {
        let p = RrtStarParams {
            iterations: 10_000,
            step: 0.05,
            gamma: 1.0,
            near_radius: 0.15,
            goal_bias: 0.05,
            seed,
        };
        let r = rrt_star(
            reference.point(0),
            reference.point(49),
            &scene,
            &p,
            &mut AlwaysValid,
        )
        .unwrap();
        println!(
            "mimic_rrt_star,{seed},{:.6},{},{:.6},{:.6}",
            r.stats.first_solution_seconds.unwrap(),
            r.stats.first_solution_iteration.unwrap(),
            r.length,
            r.stats.seconds
        );
        let l = laplacian_rrt_star(
            &reference,
            &scene,
            &LaplacianParams::biased(10_000, 0.05, seed),
            &mut AlwaysValid,
        )
        .unwrap();
        let len: f64 = l
            .path
            .points()
            .chunks_exact(2)
            .zip(l.path.points().chunks_exact(2).skip(1))
            .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt())
            .sum();
        println!(
            "mimic_laplacian_rrt_star,{seed},{:.6},{},{len:.6},{:.6}",
            l.stats.first_solution_seconds.unwrap(),
            l.stats.first_solution_iteration.unwrap(),
            l.stats.seconds
        );
    }
}
