//! # mimic-pool-study
//!
//! The simulation study of thesis Sec. 4.7 as an experiment beside the engine, on the game and
//! the strategist of `mimic-strategy` and the table physics of `mimic-pool`:
//!
//! * [`study`]: the robot (Table 4.5) against the modelled human, many games per setting, both
//!   starting players, paired over settings, wins with the exact McNemar and Welch tests
//!   (Figs. 4.7, 4.8); the binary `pool_study`.
//! * [`decision_change`]: how often the opponent model (rational vs human, issue 19) changes
//!   the robot's decision, and what the change is worth; the binary `pool_decision_change`.
//! * [`depth_study`]: how often the planning depth (0, 1, 2) changes the decision on random
//!   table states (Fig. 4.6); the binary `pool_depth_decisions`.
//!
//! The three binaries are run by `scripts/pool-study.sh` (the full study, then
//! `scripts/plots/pool_study.py` writes the figures and the generated section of
//! `docs/pool.md`) and, at toy size, by `tests/py/test_pool_study_doc.py`. The example
//! `pool_abort_dump` replays study games and dumps the strokes the physics refuses. This crate
//! registers no unit kinds: the `pool_table`, `pool_referee` and `pool_strategist` kinds of
//! `scenarios/pool_duel.toml` are generic and stay in `engine/units`.

pub mod decision_change;
pub mod depth_study;
pub mod study;
