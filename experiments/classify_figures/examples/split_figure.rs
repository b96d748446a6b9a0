//! Writes the data behind the shape-tree figure of docs/classify.md: the points of one
//! gesture and the `(depth, start, split, end)` of every shape-tree node down to depth 4.
//! `examples/plot_split.py` turns the two CSV files into a PNG.
//!
//! ```text
//! cargo run --release -p mimic-classify-figures --example split_figure -- /tmp/split
//! /work/main/.venv-classify/bin/python experiments/classify_figures/examples/plot_split.py /tmp/split docs/img/classify/shape_tree_split.png
//! ```

use mimic_classify::dataset::{BASE_SHAPE_NAMES, base_shape};
use mimic_classify::{Path, Result, ShapeTree};
use std::fmt::Write as _;

const CLASS: usize = 6; // heart
const N: usize = 180;

fn main() -> Result<()> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "/tmp/split".to_string());
    std::fs::create_dir_all(&dir).expect("output directory can be created");
    // a hand that starts slowly (phi(t) = t^1.6): samples are dense on the first lobe, so
    // the split trades the even index split against the arc-length split of (3.37)
    let data: Vec<f64> = (0..N).flat_map(|k| base_shape(CLASS, (k as f64 / (N - 1) as f64).powf(1.6))).collect();
    let path = Path::new(data, 3)?;
    let tree = ShapeTree::build(path.view(), 4)?;

    let mut points = String::from("index,x,y,z\n");
    for k in 0..path.n_points() {
        let p = path.point(k);
        writeln!(points, "{k},{},{},{}", p[0], p[1], p[2]).expect("write to string");
    }
    let mut nodes = String::from("depth,start,split,end,r_mid\n");
    for n in tree.nodes() {
        writeln!(nodes, "{},{},{},{},{}", n.depth, n.start, n.split, n.end, n.r[1]).expect("write to string");
    }
    std::fs::write(format!("{dir}/points.csv"), points).expect("points.csv is writable");
    std::fs::write(format!("{dir}/nodes.csv"), nodes).expect("nodes.csv is writable");
    println!("{} ({} points, {} nodes) written to {dir}", BASE_SHAPE_NAMES[CLASS], N, tree.nodes().len());
    Ok(())
}
