//! # mimic-pool: the pool table of thesis appendix C
//!
//! * [`table`]: geometry of a 9-ft table, ball and table states, the stroke, shot events and
//!   the [`ShotSimulator`] trait every table simulator implements (the Rust physics here, and
//!   the strategist's view of any simulator), the standard rack.
//! * [`ThesisPhysics`]: the thesis' physics (stroke, sliding, rolling, spin decay (C.1),
//!   ball-ball and ball-cushion collisions, pockets) with the calibrated coefficients
//!   ([`ThesisParams`]), simulated event by event in closed form; with
//!   [`ThesisPhysics::pooltool_matched`] the same engine runs pooltool's ball physics
//!   ([`ThesisParams::pooltool_matched`], [`ContactModels::pooltool`]: Han 2005 cushions,
//!   Alciatore ball-ball friction), the configuration it is validated against pooltool in.
//! * [`validate_state`] / [`validate_stroke`]: the input checks every simulator shares, and
//!   [`tidy_rest_state`], which makes a rest state valid input for the next shot (a ball
//!   resting in a pocket jaw moves to the nearest free point).

mod error;
mod motion;
mod params;
mod rails;
mod resolve;
mod search;
pub mod table;
mod thesis;
mod tidy;
mod validate;

pub use error::{PoolError, Result};
pub use params::{BallBallFriction, ContactModels, CushionModel, PiecewiseFriction, RegressionPlane, ThesisParams};
pub use resolve::{CONTACT_GAP, RESTING_SPEED, ball_energy};
pub use table::{
    Ball, BallId, BallMotion, N_BALLS, Pocket, RACK_GAP, ShotEvent, ShotOutcome, ShotSimulator, Stroke, TableGeometry, TableState,
};
pub use thesis::{DEFAULT_MAX_EVENTS, Observer, ThesisPhysics};
pub use tidy::{nearest_free_spot, tidy_rest_state};
pub use validate::{POSITION_TOL, validate_state, validate_stroke};
