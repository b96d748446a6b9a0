//! # mimic-pool: the pool table of thesis appendix C
//!
//! * [`table`]: geometry of a 9-ft table, ball and table states, the stroke, shot events and
//!   the [`ShotSimulator`] trait every table simulator implements (the Rust physics here, and
//!   the strategist's view of any simulator).

mod error;
pub mod table;

pub use error::{PoolError, Result};
pub use table::{
    Ball, BallId, BallMotion, Pocket, ShotEvent, ShotOutcome, ShotSimulator, Stroke, TableGeometry,
    TableState,
};
