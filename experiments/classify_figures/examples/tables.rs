//! Reproduces Tables 3.6-3.10 of the thesis on the generated data sets and prints them as
//! markdown, curvature tree (parent / neighbour, depths 5..1) next to DTW, LCSS and
//! discrete Fréchet.
//!
//! ```text
//! cargo run --release -p mimic-classify-figures --example tables
//! ```

use mimic_classify::dataset::{Dataset, DatasetConfig};
use mimic_classify::eval::{DistanceMatrix, dendrogram_accuracy, one_nn_accuracy};
use mimic_classify::{BasisMethod, CurvatureTreeMeasure, DtwMeasure, FrechetMeasure, LcssMeasure, Measure, Result, TreeConfig};
use std::time::Duration;

const DEPTHS: [usize; 5] = [5, 4, 3, 2, 1];

fn pct(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

fn us(d: Duration) -> String {
    format!("{:.3}", d.as_secs_f64() * 1e6)
}

struct Row {
    label: String,
    nn: f64,
    dendro: f64,
    total: Duration,
    per_pair: Duration,
    prepare: Duration,
}

/// `repeats` all-pairs loops, fastest kept (1 for the slow baselines).
fn evaluate<M: Measure>(measure: &M, set: &Dataset, repeats: usize) -> Result<Row> {
    let m = DistanceMatrix::compute_best_of(measure, &set.paths, repeats)?;
    Ok(Row {
        label: measure.label(),
        nn: one_nn_accuracy(&m, &set.labels)?,
        dendro: dendrogram_accuracy(&m, &set.labels, set.n_classes)?,
        total: m.compare_time,
        per_pair: m.time_per_comparison(),
        prepare: m.prepare_time,
    })
}

fn table(title: &str, set: &Dataset) -> Result<()> {
    let n = set.len();
    let lens: Vec<usize> = set.paths.iter().map(|p| p.n_points()).collect();
    println!("### {title}\n");
    println!(
        "{} paths, {} classes, {} to {} points, dimension {}.\n",
        n,
        set.n_classes,
        lens.iter().min().unwrap_or(&0),
        lens.iter().max().unwrap_or(&0),
        set.paths[0].dim()
    );
    println!(
        "| proc. d | parent | neighbor | time [s] (parent / neighbor) | time 1:1 [us] (parent / neighbor) | dendrogram (parent / neighbor) |"
    );
    println!("|---|---|---|---|---|---|");
    let mut build = Vec::new();
    for depth in DEPTHS {
        let rows: Vec<Row> = BasisMethod::ALL
            .iter()
            .map(|&method| evaluate(&CurvatureTreeMeasure { config: TreeConfig::new(depth, method), depth }, set, 9))
            .collect::<Result<_>>()?;
        if depth == 5 {
            build = rows.iter().map(|r| r.prepare).collect();
        }
        println!(
            "| {depth} | {} | {} | {:.4} / {:.4} | {} / {} | {} / {} |",
            pct(rows[0].nn),
            pct(rows[1].nn),
            rows[0].total.as_secs_f64(),
            rows[1].total.as_secs_f64(),
            us(rows[0].per_pair),
            us(rows[1].per_pair),
            pct(rows[0].dendro),
            pct(rows[1].dendro),
        );
    }
    println!(
        "\nTree construction (depth 5, all {n} paths, once): parent {:.1} ms, neighbor {:.1} ms.\n",
        build[0].as_secs_f64() * 1e3,
        build[1].as_secs_f64() * 1e3
    );
    println!("| baseline | 1-NN | time [s] | time 1:1 [us] | dendrogram |");
    println!("|---|---|---|---|---|");
    let baselines = [
        evaluate(&DtwMeasure { window: 0.1 }, set, 1)?,
        evaluate(&DtwMeasure { window: 1.0 }, set, 1)?,
        evaluate(&LcssMeasure { epsilon: 0.25, time_window: 0.1 }, set, 1)?,
        evaluate(&FrechetMeasure, set, 1)?,
    ];
    for r in baselines {
        println!("| {} | {} | {:.3} | {} | {} |", r.label, pct(r.nn), r.total.as_secs_f64(), us(r.per_pair), pct(r.dendro));
    }
    println!();
    Ok(())
}

fn main() -> Result<()> {
    let cfg = DatasetConfig::default();
    println!("Data sets: `DatasetConfig::default()` (seed {}).\n", cfg.seed);
    table("Table 3.6: 3D, 32 classes, no noise", &Dataset::base_3d(cfg)?)?;
    table("Table 3.7: 3D, 40 classes (8 paused), no noise", &Dataset::with_pauses(cfg)?)?;
    table("Table 3.8: 6D, 32 classes, no noise", &Dataset::six_d(cfg)?)?;
    table("Table 3.9a: 3D, 32 classes, noise sigma = 0.002 m", &Dataset::noisy(cfg, 0.002)?)?;
    table("Table 3.9b: 3D, 32 classes, noise variance 0.002 m^2 (sigma = 0.0447 m)", &Dataset::noisy(cfg, 0.002f64.sqrt())?)?;
    let any_pose = DatasetConfig { max_rotation_deg: 180.0, ..cfg };
    table("Extra: Table 3.6 set with arbitrary orientation (rotations up to 180 deg)", &Dataset::base_3d(any_pose)?)?;
    Ok(())
}
