//! # mimic-trajectory-figures
//!
//! The figure generators of thesis chapter 2 (Laplacian trajectory editing, collision
//! avoidance and Laplacian-RRT* planning) as an experiment beside the engine. The library is
//! empty: each generator is an example of this crate on the algorithms of `mimic-lte` and
//! `mimic-plan`, writing CSV data that a Python script turns into the PNGs under `docs/img`.
//!
//! Generators (`examples/`):
//! * `figures`: Figs. 2.1, 2.2, 2.6 (with E1-E4) and 2.7 (LTE, ARAP, multiresolution,
//!   cooperative deformation), shown in `docs/lte.md` ("Figures").
//!   `cargo run --release -p mimic-trajectory-figures --example figures -- OUT`, then
//!   `python experiments/trajectory_figures/examples/plot_figures.py OUT docs/img/lte`.
//! * `fig2_9`: Fig. 2.9 (Sec. 2.9.2), the LTE force field against Elastic Strips on a straight
//!   and a sinusoidal reference past a disc, also with the Table 2.3 parameters, shown in
//!   `docs/planning.md`.
//!   `cargo run --release -p mimic-trajectory-figures --example fig2_9 -- OUT`, then
//!   `python scripts/plots/plan_fig2_9.py OUT`.
//! * `planning_figures`: Figs. 2.14, 2.15 (with Table 2.2), 2.17, 2.18 and 2.27 / 2.28
//!   (Secs. 2.9.3, 2.10.3: biased and unbiased Laplacian-RRT*, RRT*, rewiring, lift the cup
//!   against a potential field), shown in `docs/planning.md` ("Figures").
//!   `cargo run --release -p mimic-trajectory-figures --example planning_figures -- OUT`, then
//!   `python scripts/plots/planning_figures.py OUT`.
//! * `plan_scaling`: Fig. 2.19, time per 1000 iterations of the biased Laplacian-RRT* as the
//!   tree grows, printed as CSV, shown in `docs/planning.md` (and timed in
//!   `docs/benchmarks.md`).
//!   `cargo run --release -p mimic-trajectory-figures --example plan_scaling -- [ITERATIONS [REPEATS [reduced]]] > OUT.csv`,
//!   then `python scripts/plots/plan_scaling.py`.
//!
//! The planning generators share the scenes of the `mimic-plan` tests
//! (`engine/plan/tests/common/mod.rs`, included with `#[path]`).
