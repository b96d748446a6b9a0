//! Writes the data of the Sec. 2.9.3 / 2.10.3 figures as CSV files into a folder (default
//! `docs/img/planning/data`); `scripts/plots/planning_figures.py` plots them.
//!
//! `cargo run --release -p mimic-trajectory-figures --example planning_figures [-- OUT_DIR]`
//!
//! * `fig2_14_{biased,unbiased}_{tree,path}.csv`, `reference_sinusoid.csv`, `obstacles_*.csv`
//! * `fig2_15_cost.csv`: best `d_sum` per iteration for 30 seeds of each version
//! * `fig2_17_{rrt,lap}_path.csv` (+ trees), `reference_straight.csv`
//! * `fig2_18_rewiring.csv`
//! * `fig2_19_scaling.csv`: time per 1000 iterations as the tree grows to 1e5 nodes
//! * `fig2_27_{reference,lap,pf}.csv`: lift-the-cup hand paths

// the scenes of the mimic-plan tests
#[path = "../../../engine/plan/tests/common/mod.rs"]
mod common;

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

use mimic_plan::Obstacle;
use mimic_plan::potential::{PotentialParams, potential_field};
use mimic_plan::rrt::{AlwaysValid, LaplacianParams, LteMetric, Rewiring, RrtStarParams, Tree, laplacian_rrt_star, rrt_star};

fn write_points(dir: &Path, name: &str, pts: &[f64], m: usize) {
    let mut s = String::from(if m == 2 { "x,y\n" } else { "x,y,z\n" });
    for p in pts.chunks_exact(m) {
        let row: Vec<String> = p.iter().map(|v| format!("{v:.6}")).collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    fs::write(dir.join(name), s).unwrap();
}

fn write_tree(dir: &Path, name: &str, tree: &Tree) {
    let mut s = String::from("x,y,parent\n");
    for (p, parent) in tree.positions().chunks_exact(2).zip(tree.parents()) {
        writeln!(s, "{:.5},{:.5},{parent}", p[0], p[1]).unwrap();
    }
    fs::write(dir.join(name), s).unwrap();
}

fn write_obstacles(dir: &Path, name: &str, obstacles: &[Obstacle]) {
    let mut s = String::from("kind,cx,cy,cz,a,b,c\n");
    for o in obstacles {
        match o {
            Obstacle::Sphere { c, r } => {
                writeln!(s, "sphere,{},{},{},{r},{r},{r}", c[0], c[1], c.get(2).unwrap_or(&0.0))
            }
            Obstacle::Box { c, h } => {
                writeln!(s, "box,{},{},{},{},{},{}", c[0], c[1], c.get(2).unwrap_or(&0.0), h[0], h[1], h.get(2).unwrap_or(&0.0))
            }
            _ => Ok(()),
        }
        .unwrap();
    }
    fs::write(dir.join(name), s).unwrap();
}

fn main() {
    let out = std::env::args().nth(1).unwrap_or_else(|| "docs/img/planning/data".into());
    let dir = Path::new(&out);
    fs::create_dir_all(dir).unwrap();

    // Fig. 2.14 / 2.15 / Table 2.2: 30 seeds each.
    let (reference, scene) = common::sinusoid_scene();
    write_points(dir, "reference_sinusoid.csv", reference.points(), 2);
    write_obstacles(dir, "obstacles_sinusoid.csv", scene.obstacles());
    let mut cost = String::from("version,seed,iteration,d_sum\n");
    let mut summary = String::from("version,seed,d_sum,first_iteration,seconds\n");
    for seed in 0..30u64 {
        for (name, params) in
            [("biased", LaplacianParams::biased(10_000, 0.05, seed)), ("unbiased", LaplacianParams::unbiased(5000, 0.05, 0.08, seed))]
        {
            let r = match laplacian_rrt_star(&reference, &scene, &params, &mut AlwaysValid) {
                Ok(r) => r,
                Err(e) => {
                    writeln!(summary, "{name},{seed},nan,nan,nan").unwrap();
                    eprintln!("{name} seed {seed}: {e}");
                    continue;
                }
            };
            for (it, c) in r.stats.cost_history.iter().enumerate() {
                if c.is_finite() && (it % 50 == 0 || it + 1 == r.stats.cost_history.len()) {
                    writeln!(cost, "{name},{seed},{},{c:.6e}", it + 1).unwrap();
                }
            }
            writeln!(summary, "{name},{seed},{:.6e},{},{:.4}", r.d_sum, r.stats.first_solution_iteration.unwrap(), r.stats.seconds)
                .unwrap();
            if seed == 0 {
                write_tree(dir, &format!("fig2_14_{name}_tree.csv"), &r.tree);
                write_points(dir, &format!("fig2_14_{name}_path.csv"), r.path.points(), 2);
            }
        }
    }
    fs::write(dir.join("fig2_15_cost.csv"), cost).unwrap();
    fs::write(dir.join("fig2_15_summary.csv"), summary).unwrap();

    // Fig. 2.18: rewiring share, 10 seeds each.
    let rrt_params = |seed| RrtStarParams { iterations: 5000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed };
    let mut rew = String::from("algorithm,seed,parent_share,rewire_share\n");
    for seed in 0..10u64 {
        let stats = [
            ("RRT*", rrt_star(reference.point(0), reference.point(59), &scene, &rrt_params(seed), &mut AlwaysValid).map(|r| r.stats)),
            (
                "unbiased",
                laplacian_rrt_star(&reference, &scene, &LaplacianParams::unbiased(5000, 0.05, 0.08, seed), &mut AlwaysValid)
                    .map(|r| r.stats),
            ),
            (
                "biased",
                laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, seed), &mut AlwaysValid).map(|r| r.stats),
            ),
            (
                "biased Near sets",
                laplacian_rrt_star(
                    &reference,
                    &scene,
                    &LaplacianParams { rewiring: Rewiring::Reduced, ..LaplacianParams::biased(10_000, 0.05, seed) },
                    &mut AlwaysValid,
                )
                .map(|r| r.stats),
            ),
        ];
        for (name, st) in stats {
            if let Ok(st) = st {
                let n = st.nodes_added.max(1) as f64;
                writeln!(rew, "{name},{seed},{:.5},{:.5}", st.parent_rewires as f64 / n, st.rewires as f64 / n).unwrap();
            }
        }
    }
    fs::write(dir.join("fig2_18_rewiring.csv"), rew).unwrap();

    // Fig. 2.17: straight reference.
    let (straight, sscene) = common::straight_scene();
    write_points(dir, "reference_straight.csv", straight.points(), 2);
    write_obstacles(dir, "obstacles_straight.csv", sscene.obstacles());
    let lap = laplacian_rrt_star(&straight, &sscene, &LaplacianParams::biased(10_000, 0.05, 3), &mut AlwaysValid).unwrap();
    let mut rp = rrt_params(3);
    rp.iterations = 10_000;
    let rrt = rrt_star(straight.point(0), straight.point(49), &sscene, &rp, &mut AlwaysValid).unwrap();
    write_points(dir, "fig2_17_lap_path.csv", lap.path.points(), 2);
    write_points(dir, "fig2_17_rrt_path.csv", &rrt.path, 2);
    write_tree(dir, "fig2_17_lap_tree.csv", &lap.tree);
    write_tree(dir, "fig2_17_rrt_tree.csv", &rrt.tree);

    // Fig. 2.19: the `plan_scaling` example.

    // Fig. 2.27 / 2.28: lift the cup.
    let (cup, cscene) = common::cup_scene();
    let mut params = LaplacianParams::biased(1000, 0.02, 0);
    params.phi_r = 1e-4;
    params.kappa_r = 0.6;
    params.sigma_r = 10;
    let lap = laplacian_rrt_star(&cup, &cscene, &params, &mut AlwaysValid).unwrap();
    let pf = potential_field(&cup, cscene.obstacles(), &PotentialParams { kr: 1.0, d0: 0.05, ka: 0.2, max_step: 0.05 }).unwrap();
    let metric = LteMetric::new(&cup, 0.1, 1.0, 1).unwrap();
    write_points(dir, "fig2_27_reference.csv", cup.points(), 3);
    write_points(dir, "fig2_27_lap.csv", lap.path.points(), 3);
    write_points(dir, "fig2_27_pf.csv", pf.path.points(), 3);
    write_obstacles(dir, "obstacles_cup.csv", cscene.obstacles());
    fs::write(
        dir.join("fig2_27_dsum.csv"),
        format!(
            "method,d_sum,end_error\nLaplacian-RRT*,{:.6e},0\npotential field,{:.6e},{:.4}\n",
            lap.d_sum,
            metric.d_sum(pf.path.points()).unwrap(),
            pf.end_error
        ),
    )
    .unwrap();
    println!("wrote {}", dir.display());
}
