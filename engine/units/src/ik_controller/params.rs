//! The parameters of `ik_controller`, read at once ([`mimic_cosim::Params::typed`]).

use mimic_control::ik::{IkParams, Prioritization};
use mimic_cosim::params::typed::positive;
use mimic_cosim::{FilePath, ParamError};

/// `prioritization`: how a lower level is projected (Sec. 3.4.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PrioritizationName {
    Compensated,
    Projected,
}

/// `feedback`: which configuration the IK linearizes about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedback {
    /// Its own reference configuration `q_ref`, integrated (initialized from the inputs).
    Reference,
    /// The measured inputs, before every step.
    Measured,
}

mimic_cosim::typed_params! {
    /// The parameters of `ik_controller` (see the module documentation).
    #[derive(Debug, Clone)]
    pub struct IkControllerParams {
        /// MJCF file of the robot, relative to the system file
        pub model: FilePath,
        /// priority levels separated by `|`, highest first, of tasks `kind[:site]` (see `ik_controller::spec`), e.g. "hold_pose:l_sole | com_xy | position:l_hand"
        pub tasks: String,
        /// fraction of the task error removed per control step, in (0, 1]
        pub gain: f64 = 0.5,
        /// gain per priority level, highest first, each in (0, 1] (empty: `gain` on every level), e.g. Table 3.5's K_f, K_com, K_im
        pub level_gains: Vec<f64> = [],
        /// IK iterations per step (>= 1)
        pub iterations: usize = 1,
        /// damping pi_d of the weighted damped least squares (3.4)
        pub damping: f64 = 1e-4,
        /// manipulability damping w0 of (3.6)
        pub w0: f64 = 0.0,
        /// manipulability damping w1 of (3.6)
        pub w1: f64 = 0.0,
        /// largest joint change per step (rad or m, > 0)
        pub max_step: f64 = 0.05,
        /// clamp the joints to their limits
        pub joint_limits: bool = true,
        /// `compensated` or `projected` null-space prioritization
        pub prioritization: PrioritizationName = "compensated",
        /// linearize about the IK's own `reference` configuration or the `measured` inputs
        pub feedback: Feedback = "reference",
        /// hold_pose foot points: toe/heel offset a and side offset b (m, > 0)
        pub foot_points: Vec<f64> = [0.1, 0.05],
        /// space-separated hinge/slide joints of `q` / `q_cmd`; empty: all of them, model order
        pub joints: String = "",
        /// capsule pairs `GEOM:GEOM ...` kept apart by their own priority level; empty: none
        pub collision: String = "",
        /// priority level the collision level is inserted at (0: above all tasks)
        pub collision_level: usize = 1,
        /// distance (m, > 0) below which the collision level acts
        pub collision_distance: f64 = 0.05,
        /// fraction of the collision level's error removed per step (> 0)
        pub collision_gain: f64 = 0.5,
        /// com_support: margin the COM projection keeps inside the support polygon (m)
        pub support_margin: f64 = 0.02,
        /// com_support: band beyond the margin where an edge's row is active (m, >= 0)
        pub support_band: f64 = 0.02,
    }
}

impl IkControllerParams {
    /// Range checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        let fp = &self.foot_points;
        if fp.len() != 2 || fp.iter().any(|x| *x <= 0.0) {
            return Err(ParamError::invalid("foot_points", format!("{fp:?}"), "expected two lengths > 0 (toe/heel, side)"));
        }
        positive("gain", self.gain)?;
        if self.gain > 1.0 {
            return Err(ParamError::invalid("gain", self.gain, "is the fraction of the error removed per step: (0, 1]"));
        }
        if self.support_band < 0.0 {
            return Err(ParamError::invalid("support_band", self.support_band, "support_margin finite, support_band finite and >= 0"));
        }
        if let Some(g) = self.level_gains.iter().find(|g| !(**g > 0.0 && **g <= 1.0)) {
            return Err(ParamError::invalid("level_gains", g, "each level's gain is the fraction of its error removed per step: (0, 1]"));
        }
        if self.iterations == 0 {
            return Err(ParamError::invalid("iterations", 0, "must be >= 1"));
        }
        positive("max_step", self.max_step)?;
        positive("collision_distance", self.collision_distance)?;
        positive("collision_gain", self.collision_gain)
    }

    /// The solver's parameters.
    pub fn ik(&self) -> IkParams {
        IkParams {
            damping: self.damping,
            joint_weights: Vec::new(),
            w0: self.w0,
            w1: self.w1,
            joint_limits: self.joint_limits,
            prioritization: match self.prioritization {
                PrioritizationName::Compensated => Prioritization::Compensated,
                PrioritizationName::Projected => Prioritization::Projected,
            },
            max_step: self.max_step,
        }
    }

    /// The foot points `(a, b)` of `hold_pose`.
    pub fn foot_points(&self) -> (f64, f64) {
        (self.foot_points[0], self.foot_points[1])
    }
}
