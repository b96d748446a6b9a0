//! The parameters of `rrt_planner`, read at once ([`mimic_cosim::Params::typed`]).

use mimic_cosim::{FilePath, ParamError};
use mimic_plan::Obstacle;
use mimic_plan::potential::PotentialParams;
use mimic_plan::rrt::LaplacianParams;

/// `method`: the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RrtMethod {
    /// Laplacian-RRT* (Alg. 4-6, biased), planned once at build time.
    LaplacianRrt,
    /// The potential-field baseline of Sec. 2.10.3.
    PotentialField,
}

mimic_cosim::typed_params! {
    /// The parameters of `rrt_planner` (see the module documentation).
    #[derive(Debug, Clone)]
    pub struct RrtParams {
        /// reference path: CSV `t, x1..xm` (m = 2 or 3), relative to the system file
        pub reference: FilePath,
        /// lower corner of the sampling box (m numbers)
        pub lo: Vec<f64>,
        /// upper corner of the sampling box (m numbers)
        pub hi: Vec<f64>,
        /// sphere obstacles, flat `[c_1..c_m, r]*`
        pub spheres: Vec<f64> = [],
        /// axis-aligned box obstacles, flat `[c_1..c_m, h_1..h_m]*` (h: half extents)
        pub boxes: Vec<f64> = [],
        /// clearance kept from the obstacles
        pub margin: f64 = 0.01,
        /// Laplacian-RRT* iterations (Table 2.4)
        pub iterations: usize = 1000,
        /// weight w1 of d_sum (2.37)
        pub w1: f64 = 0.1,
        /// weight w2 of d_sum (2.37)
        pub w2: f64 = 1.0,
        /// task-space bias phi_r (2.39)
        pub phi_r: f64 = 1e-4,
        /// growth of the exploration ratio kappa_r
        pub kappa_r: f64 = 0.6,
        /// sampling points per expansion sigma_r
        pub sigma_r: usize = 10,
        /// rewiring radius
        pub near_radius: f64 = 0.02,
        /// random seed
        pub seed: u64 = 0,
        /// `laplacian_rrt` or the `potential_field` baseline (Sec. 2.10.3)
        pub method: RrtMethod = "laplacian_rrt",
        /// potential field: repulsive gain k_r of V = 1/2 k_r (d_0 - d)^2
        pub kr: f64 = 1.0,
        /// potential field: influence distance d_0
        pub d0: f64 = 0.05,
        /// potential field: attractive gain
        pub ka: f64 = 0.2,
        /// potential field: largest step
        pub pf_step: f64 = 0.05,
        /// reach-sphere veto `[c_1..c_m, r]`: tree segments ending farther than r from c are refused; empty: none
        pub reach: Vec<f64> = [],
        /// time (s, >= 0) the start is held before the path is played
        pub delay: f64 = 0.0,
        /// integral gain (per step, in [0, 1)) of the tracking correction `target = q + c`, `c += track_gain (q - measured)`; 0: `target = q`
        pub track_gain: f64 = 0.0,
        /// largest norm (m, > 0) of the tracking correction c (no wind-up while the robot is blocked)
        pub track_limit: f64 = 0.05,
        /// MJCF of the robot for the full IK veto (3D paths; relative to the system file)
        pub ik_model: Option<FilePath> = None,
        /// IK veto: the site that must reach a segment's end
        pub ik_site: String = "r_hand",
        /// IK veto: distance (m, > 0) that counts as reached
        pub ik_tol: f64 = 0.01,
        /// IK veto: IK steps per check
        pub ik_iterations: usize = 30,
    }
}

impl RrtParams {
    /// Range checks; `given` tells which keys the system file set (the IK veto's own keys
    /// need `ik_model`).
    pub fn validate(&self, given: impl Fn(&str) -> bool) -> Result<(), ParamError> {
        if self.delay < 0.0 {
            return Err(ParamError::invalid("delay", self.delay, "must be finite and >= 0"));
        }
        if !(0.0..1.0).contains(&self.track_gain) {
            return Err(ParamError::invalid(
                "track_gain",
                self.track_gain,
                "is a fraction of the tracking error integrated per step: [0, 1)",
            ));
        }
        mimic_cosim::params::typed::positive("track_limit", self.track_limit)?;
        mimic_cosim::params::typed::positive("ik_tol", self.ik_tol)?;
        if self.ik_model.is_none()
            && let Some(key) = ["ik_site", "ik_tol", "ik_iterations"].into_iter().find(|k| given(k))
        {
            return Err(ParamError::Other(format!("parameter '{key}' configures the IK veto, which needs 'ik_model' (the robot's MJCF)")));
        }
        Ok(())
    }

    /// The checks that need the path's dimension `m` (from the reference); the obstacles.
    pub fn obstacles(&self, m: usize) -> Result<Vec<Obstacle>, ParamError> {
        let mut out = Vec::new();
        for (key, flat, stride) in [("spheres", &self.spheres, m + 1), ("boxes", &self.boxes, 2 * m)] {
            if flat.len() % stride != 0 {
                return Err(ParamError::invalid(
                    key,
                    format!("{} numbers", flat.len()),
                    format!("expected a multiple of {stride} ({key} in {m}D)"),
                ));
            }
            for (k, rec) in flat.chunks_exact(stride).enumerate() {
                let o = if key == "spheres" { Obstacle::sphere(&rec[..m], rec[m]) } else { Obstacle::cuboid(&rec[..m], &rec[m..]) };
                out.push(o.map_err(|e| ParamError::invalid(key, format!("record {k}"), e))?);
            }
        }
        if !self.reach.is_empty() && (self.reach.len() != m + 1 || self.reach[m] <= 0.0) {
            return Err(ParamError::invalid("reach", format!("{:?}", self.reach), format!("expected [c_1..c_{m}, r], finite, r > 0")));
        }
        Ok(out)
    }

    /// The potential field's gains.
    pub fn gains(&self) -> PotentialParams {
        PotentialParams { kr: self.kr, d0: self.d0, ka: self.ka, max_step: self.pf_step }
    }

    /// Laplacian-RRT*'s parameters (the biased defaults with these values).
    pub fn laplacian(&self) -> LaplacianParams {
        let mut params = LaplacianParams::biased(self.iterations, self.near_radius, self.seed);
        params.w1 = self.w1;
        params.w2 = self.w2;
        params.phi_r = self.phi_r;
        params.kappa_r = self.kappa_r;
        params.sigma_r = self.sigma_r;
        params
    }
}
