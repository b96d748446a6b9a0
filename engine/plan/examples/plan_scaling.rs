//! Fig. 2.19 alone: time per 1000 iterations of the biased Laplacian-RRT* as the tree grows
//! (2D scene of Fig. 2.14, `sigma_r = 3`, Table 2.2 biased column, seed 0), printed as CSV
//! `iterations,nodes,seconds,ms_per_1000` (the format `scripts/plots/planning_figures.py`
//! reads as `fig2_19_scaling.csv`).
//!
//! The planner is deterministic, so the run is repeated `REPEATS` times and each 1000-iteration
//! bucket keeps its fastest time (this machine is shared; the minimum filters other load);
//! `seconds` is the cumulative sum of those minima.
//!
//! `cargo run --release -p mimic-plan --example plan_scaling [-- ITERATIONS [REPEATS [nearest]]]`
//! (`nearest`: `Rewiring::NearestOnly` instead of the default `Reduced`).

#[path = "../tests/common/mod.rs"]
mod common;

use mimic_plan::rrt::{AlwaysValid, LaplacianParams, laplacian_rrt_star};

fn main() {
    let arg = |k: usize, default: usize| {
        std::env::args()
            .nth(k)
            .map_or(default, |s| s.parse().expect("arguments must be integers"))
    };
    let iterations = arg(1, 40_000);
    let repeats = arg(2, 3).max(1);
    let (reference, scene) = common::sinusoid_scene();
    let mut params = LaplacianParams::biased(iterations, 0.05, 0);
    if std::env::args().nth(3).as_deref() == Some("nearest") {
        params.rewiring = mimic_plan::rrt::Rewiring::NearestOnly;
    }
    let mut best: Vec<f64> = Vec::new();
    let mut nodes: Vec<usize> = Vec::new();
    for rep in 0..repeats {
        let r = laplacian_rrt_star(&reference, &scene, &params, &mut AlwaysValid).unwrap();
        let mut prev = 0.0;
        for (k, &(n, secs)) in r.stats.time_at_1000.iter().enumerate() {
            let dt = secs - prev;
            prev = secs;
            if rep == 0 {
                best.push(dt);
                nodes.push(n);
            } else {
                best[k] = best[k].min(dt);
            }
        }
        eprintln!(
            "run {rep}: {iterations} iterations, {} nodes, {:.2} s, d_sum {:.4e}, per new node: rewires {:.3}, parent changes {:.3}",
            r.stats.tree_nodes,
            r.stats.seconds,
            r.d_sum,
            r.stats.rewires as f64 / r.stats.nodes_added as f64,
            r.stats.parent_rewires as f64 / r.stats.nodes_added as f64
        );
    }
    println!("iterations,nodes,seconds,ms_per_1000");
    let mut total = 0.0;
    for (k, (dt, n)) in best.iter().zip(&nodes).enumerate() {
        total += dt;
        println!("{},{n},{total:.6},{:.3}", (k + 1) * 1000, dt * 1e3);
    }
}
