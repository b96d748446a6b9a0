//! Fig. 2.19 alone: time per 1000 iterations of the biased Laplacian-RRT* as the tree grows
//! (2D scene of Fig. 2.14, `sigma_r = 3`, Table 2.2 biased column, seed 0), printed as CSV
//! `iterations,nodes,seconds,ms_per_1000,cpu_ms_per_1000` (read by
//! `scripts/plots/plan_scaling.py`).
//!
//! The planner is deterministic, so the run is repeated `REPEATS` times and each
//! 1000-iteration bucket keeps its fastest wall time and its fastest thread CPU time (this
//! machine is shared; the minimum filters other load); `seconds` is the cumulative sum of the
//! wall minima.
//!
//! `cargo run --release -p mimic-trajectory-figures --example plan_scaling [-- ITERATIONS [REPEATS [reduced]]]`
//! (`reduced`: `Rewiring::Reduced`, k-nearest Near sets, instead of the default
//! `Rewiring::NearestOnly`).

// the scenes of the mimic-plan tests
#[path = "../../../engine/plan/tests/common/mod.rs"]
mod common;

use mimic_plan::rrt::{AlwaysValid, LaplacianParams, laplacian_rrt_star};

/// Per-bucket differences of a cumulative series.
fn buckets(cumulative: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut prev = 0.0;
    cumulative
        .map(|c| {
            let d = c - prev;
            prev = c;
            d
        })
        .collect()
}

fn main() {
    let arg = |k: usize, default: usize| std::env::args().nth(k).map_or(default, |s| s.parse().expect("arguments must be integers"));
    let iterations = arg(1, 40_000);
    let repeats = arg(2, 3).max(1);
    let (reference, scene) = common::sinusoid_scene();
    let mut params = LaplacianParams::biased(iterations, 0.05, 0);
    if std::env::args().nth(3).as_deref() == Some("reduced") {
        params.rewiring = mimic_plan::rrt::Rewiring::Reduced;
    }
    let mut wall: Vec<f64> = Vec::new();
    let mut cpu: Vec<f64> = Vec::new();
    let mut nodes: Vec<usize> = Vec::new();
    for rep in 0..repeats {
        let r = laplacian_rrt_star(&reference, &scene, &params, &mut AlwaysValid).unwrap();
        let w = buckets(r.stats.time_at_1000.iter().map(|&(_, s)| s));
        let c = buckets(r.stats.cpu_at_1000.iter().copied());
        if rep == 0 {
            wall = w;
            cpu = c;
            nodes = r.stats.time_at_1000.iter().map(|&(n, _)| n).collect();
        } else {
            wall.iter_mut().zip(&w).for_each(|(a, b)| *a = a.min(*b));
            cpu.iter_mut().zip(&c).for_each(|(a, b)| *a = a.min(*b));
        }
        eprintln!(
            "run {rep}: {iterations} iterations, {} nodes, {:.2} s wall, {:.2} s CPU, d_sum {:.4e}, per new node: rewires {:.3}, parent changes {:.3}",
            r.stats.tree_nodes,
            r.stats.seconds,
            r.stats.cpu_at_1000.last().copied().unwrap_or(f64::NAN),
            r.d_sum,
            r.stats.rewires as f64 / r.stats.nodes_added as f64,
            r.stats.parent_rewires as f64 / r.stats.nodes_added as f64
        );
    }
    println!("iterations,nodes,seconds,ms_per_1000,cpu_ms_per_1000");
    let mut total = 0.0;
    for (k, (dt, n)) in wall.iter().zip(&nodes).enumerate() {
        total += dt;
        let c = cpu.get(k).map_or(f64::NAN, |c| c * 1e3);
        println!("{},{n},{total:.6},{:.3},{c:.3}", (k + 1) * 1000, dt * 1e3);
    }
}
