//! LQR combined with Laplacian trajectory editing (thesis Sec. 3.4.3).
//!
//! - [`state`]: state augmentation (3.15)-(3.16): past states and the local path property
//!   `delta = sum_j E_j p_{k-j}` in the LQR state, weighted by `F`.
//! - [`cost`]: cost-function augmentation (3.17)-(3.18) with the backward recursion of
//!   appendix B: the input blends the fixed reference `P^` and the LTE-replanned `P˘`.
//! - [`replan`]: the LTE replanning of `P˘` (pinned past samples, bounds by an active set).
//! - [`tracker`]: the receding-horizon loop of Fig. 3.4 / 3.5 for the particle (3.19):
//!   replan `P˘` from the measured past at every step (batch or [`crate::rls`]), then apply
//!   the first cost-augmented input.

pub mod cost;
pub mod replan;
pub mod state;
pub mod tracker;

pub use cost::{CostAugmentedLqr, Horizon, InputTerms};
pub use replan::LteReplanner;
pub use state::{StateAugmentedLqr, augment};
pub use tracker::{Replanning, Tracker, TrackerParams};
