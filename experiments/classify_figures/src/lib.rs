//! # mimic-classify-figures
//!
//! The trajectory-similarity experiments of the thesis (the shape / curvature tree of
//! Sec. 3.8 and the classification experiments of Sec. 3.9.3) as an experiment beside the
//! engine. The library is empty: each generator is an example of this crate on the
//! algorithms of `mimic-classify`.
//!
//! Generators (`examples/`):
//! * `split_figure`: the shape-tree splitting process (3.37)-(3.38) on one gesture, the figure
//!   of `docs/classify.md` ("How it works", `docs/img/classify/shape_tree_split.png`).
//!   `cargo run --release -p mimic-classify-figures --example split_figure -- OUT`, then
//!   `python experiments/classify_figures/examples/plot_split.py OUT docs/img/classify/shape_tree_split.png`
//!   (plot requirements: `examples/requirements-plot.txt`).
//! * `tables`: Tables 3.6-3.10 (1-NN and dendrogram accuracy, comparison times) of the
//!   curvature tree against DTW, LCSS and discrete Fréchet on the generated data sets,
//!   printed as markdown, shown in `docs/classify.md` ("Tables 3.6-3.10 on the generated
//!   sets"); about 5 minutes on 2 cores.
//!   `cargo run --release -p mimic-classify-figures --example tables`.
