//! # mimic-strategy: rules and reasoning at pool (thesis chapter 4)
//!
//! * [`rules`]: 8-ball (open table, groups, fouls, ball in hand, the 8) as a state machine.
//! * [`geometry`], [`candidates`]: direct shots (ghost ball, cut angle, d1, d2, blocked paths).
//! * [`difficulty`]: AAD (4.3) with the simulator, expert measure (4.4), kappa (Table 4.2)
//!   and its model selection, objective difficulty P_o, pocket probability (4.5).
//! * [`search`]: the MAXPROB MDP strategist, rewards (4.6)-(4.7), value (4.8), expectiminimax
//!   with per-node optimisation of (mu_p, mu_theta) and the opponent's turn as a node under a
//!   rational or the human opponent model (Sec. 4.6), depth 0-2, parallel with rayon.
//! * [`human`]: the human model of Sec. 4.6 (kappa choice, P_o success, gamma_h), the MLE of
//!   gamma_h.
//! * [`constraints`]: the robot's reach (Fig. 4.3: the hand on the cushion, the fifth-order
//!   cue motion, the largest executable impulse) and its three variants.
//! * [`game`], [`stats`]: full games with execution noise, Welch's t and the exact McNemar
//!   test of the Sec. 4.7 study (the study itself, `pool_study`, is the experiment crate
//!   `experiments/pool_study`, `mimic-pool-study`).
//! * [`testing`]: a straight-line test double of a table simulator (not the thesis physics).
//!
//! Everything works on any [`mimic_pool::ShotSimulator`].

pub mod candidates;
pub mod constraints;
pub mod difficulty;
mod error;
pub mod game;
pub mod geometry;
pub mod human;
pub mod normal;
pub mod rules;
pub mod search;
pub mod skill;
pub mod stats;
pub mod testing;

pub use constraints::{ConstraintMode, ReachMap, RobotModel};
pub use error::{Result, StrategyError};
pub use game::{GameRecord, Match, PlayerSpec};
pub use human::HumanPlayer;
pub use rules::{Foul, Game, Group, Verdict};
pub use search::{OpponentModel, Plan, PlanKind, Planner, SearchConfig};
pub use skill::Skill;
