//! The parameters of `pl_field_controller`, read at once ([`mimic_cosim::Params::typed`]).

use mimic_cosim::params::typed::positive;
use mimic_cosim::{FilePath, ParamError};

mimic_cosim::typed_params! {
    /// The parameters of `pl_field_controller` (see the module documentation).
    #[derive(Debug, Clone)]
    pub struct PlFieldParams {
        /// demonstrations: CSV `demo, t, x1..xm`, relative to the system file
        pub demonstrations: FilePath,
        /// points of the prototype
        pub samples: usize = 40,
        /// GMM states
        pub components: usize = 8,
        /// GMM covariance regularization (m^2)
        pub reg: f64 = 1e-6,
        /// smallest strength kappa (1/s, > 0)
        pub kappa_min: f64 = 0.5,
        /// largest strength kappa (1/s, > 0)
        pub kappa_max: f64 = 10.0,
        /// commanded speeds above this are scaled down to it (m/s, > 0)
        pub max_speed: f64 = 0.5,
        /// start offset d_{m,1} of the (3.36) tube output (m, > 0)
        pub tube_start: f64 = 0.05,
        /// prototype points this close to the end follow the goal (m)
        pub goal_radius: f64 = 0.03,
        /// largest distance (m, > 0) the integrated position command `target` may lead `x`
        pub max_lead: f64 = 0.05,
        /// obstacle position during the demonstrations (m, one number per coordinate)
        pub obstacle_demo: Vec<f64>,
        /// half extents of the box around the obstacle whose prototype points follow it (m, one per coordinate)
        pub obstacle_half_extent: Vec<f64>,
        /// goal position during the demonstrations (m, one number per coordinate)
        pub goal_demo: Vec<f64>,
    }
}

impl PlFieldParams {
    /// Range checks.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("kappa_min", self.kappa_min)?;
        positive("kappa_max", self.kappa_max)?;
        positive("max_speed", self.max_speed)?;
        positive("tube_start", self.tube_start)?;
        positive("max_lead", self.max_lead)
    }

    /// The checks that need the demonstrations' dimension `m`.
    pub fn check_dimension(&self, m: usize) -> Result<(), ParamError> {
        for (key, v) in
            [("obstacle_demo", &self.obstacle_demo), ("obstacle_half_extent", &self.obstacle_half_extent), ("goal_demo", &self.goal_demo)]
        {
            if v.len() != m {
                return Err(ParamError::invalid(
                    key,
                    format!("{v:?}"),
                    format!("expected {m} finite numbers (the demonstrations' dimension)"),
                ));
            }
        }
        Ok(())
    }
}
