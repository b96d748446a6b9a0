//! The parameters of `bin_litter_planner`, read at once ([`mimic_cosim::Params::typed`]):
//! every key with its type, default and doc (`mimic describe bin_litter_planner --parameters`).
//! Positions are metres in the humanoid's base frame; the defaults are the scene of
//! `scenarios/bin_the_litter.toml`.

use mimic_cosim::params::typed::positive;
use mimic_cosim::{FilePath, ParamError};

/// `mode`: which of the two planned runs the unit plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// The demonstration adapted by LTE to the robot's scene (book avoided, bag raised).
    Adaptation,
    /// The demonstration replayed as recorded (retargeted only): the baseline.
    Imitation,
}

/// `reconstruction`: how the multiresolution LTE fit rebuilds the path between support points.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reconstruction {
    /// Laplacian reconstruction with slerped frames (Sec. 2.6).
    Laplacian,
    /// Affine reconstruction (Sec. 2.6, the cheaper variant).
    Affine,
}

mimic_cosim::typed_params! {
    /// The parameters of `bin_litter_planner` (thesis Sec. 2.10.2).
    #[derive(Debug, Clone)]
    pub struct BinLitterParams {
        /// demonstration: CSV `t,lx,ly,lz,rx,ry,rz,phase`, relative to the system file
        pub demo: FilePath,
        /// `adaptation` (LTE to the robot's scene) or `imitation` (the baseline)
        pub mode: Mode = "adaptation",
        /// slow-down of the demonstration (> 0)
        pub time_scale: f64 = 2.0,
        /// seconds before the plan starts (>= 0)
        pub delay: f64 = 1.0,
        /// left hand at the start (3 numbers)
        pub l_start: Vec<f64> = [0.087, 0.226, 0.692],
        /// right hand at the start (3 numbers)
        pub r_start: Vec<f64> = [0.087, -0.226, 0.692],
        /// bin handle on the stand (3 numbers)
        pub handle_stand: Vec<f64> = [0.24, 0.40, 0.80],
        /// bin handle once the bin is on the table (3 numbers)
        pub handle_table: Vec<f64> = [0.42, 0.0, 1.00],
        /// left grip of the bag (3 numbers)
        pub bag_l: Vec<f64> = [0.37, -0.09, 0.80],
        /// right grip of the bag (3 numbers)
        pub bag_r: Vec<f64> = [0.37, -0.29, 0.80],
        /// left hand when emptying the bag (3 numbers)
        pub dump_l: Vec<f64> = [0.45, 0.10, 1.06],
        /// right hand when emptying the bag (3 numbers)
        pub dump_r: Vec<f64> = [0.45, -0.10, 1.06],
        /// centre of the carried bin's bounding box relative to the grip (3 numbers; the bin hangs 21 deg front-down from its hook)
        pub bin_offset: Vec<f64> = [0.0065, 0.0, -0.217],
        /// half extents of the carried bin's bounding box (3 numbers)
        pub bin_half: Vec<f64> = [0.113, 0.09, 0.107],
        /// book centre (3 numbers)
        pub book_center: Vec<f64> = [0.40, 0.23, 0.735],
        /// book half extents (3 numbers)
        pub book_half: Vec<f64> = [0.07, 0.07, 0.015],
        /// how much higher the adapted run lifts the bag
        pub bag_raise: f64 = 0.40,
        /// force field: alpha of the LTE cost
        pub alpha: f64 = 0.001,
        /// force field: beta of the LTE cost
        pub beta: f64 = 0.001,
        /// force field: gamma (repulsion gain)
        pub gamma: f64 = 3.0,
        /// force field: phi
        pub phi: f64 = 0.001,
        /// force field: zeta
        pub zeta: f64 = 0.0,
        /// LTE positional weight Omega
        pub omega: f64 = 1e6,
        /// clearance kept from the book
        pub margin: f64 = 0.03,
        /// force field: influence distance (> 0)
        pub influence: f64 = 0.10,
        /// force field: largest step (> 0)
        pub field_max_step: f64 = 0.15,
        /// force field: iterations at most
        pub field_iterations: usize = 3000,
        /// multiresolution LTE fit: support points
        pub support_points: usize = 50,
        /// `laplacian` or `affine` reconstruction between support points
        pub reconstruction: Reconstruction = "laplacian",
        /// cooperative coupling weight omega_c between the hands (> 0)
        pub omega_c: f64 = 1e4,
        /// seconds (executed time) a grasp is requested before the planned grasp instant (>= 0)
        pub grasp_lead: f64 = 0.2,
        /// gain of the hands' integral correction, 1/s (>= 0; 0 = off)
        pub correction_gain: f64 = 6.0,
        /// largest integral correction of a hand, m (> 0); errors larger than this are not integrated
        pub correction_max: f64 = 0.03,
        /// Gaussian smoothing of the final plan, sigma in demonstration seconds (>= 0; 0 = off)
        pub smoothing: f64 = 0.025,
    }
}

/// A three-number key as an array.
fn vec3(key: &str, v: &[f64]) -> Result<[f64; 3], ParamError> {
    v.try_into().map_err(|_| ParamError::invalid(key, format!("{v:?}"), "expected 3 numbers"))
}

impl BinLitterParams {
    /// The checks serde cannot make: ranges and the three-number positions.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("time_scale", self.time_scale)?;
        if self.delay < 0.0 {
            return Err(ParamError::invalid("delay", self.delay, "must be >= 0"));
        }
        positive("influence", self.influence)?;
        positive("field_max_step", self.field_max_step)?;
        positive("omega_c", self.omega_c)?;
        positive("correction_max", self.correction_max)?;
        for (key, v) in [("grasp_lead", self.grasp_lead), ("correction_gain", self.correction_gain), ("smoothing", self.smoothing)] {
            if !(v >= 0.0) {
                return Err(ParamError::invalid(key, v, "must be >= 0"));
            }
        }
        for (key, v) in self.positions() {
            vec3(key, v)?;
        }
        Ok(())
    }

    /// The twelve scene positions, by key.
    fn positions(&self) -> [(&'static str, &Vec<f64>); 12] {
        [
            ("l_start", &self.l_start),
            ("r_start", &self.r_start),
            ("handle_stand", &self.handle_stand),
            ("handle_table", &self.handle_table),
            ("bag_l", &self.bag_l),
            ("bag_r", &self.bag_r),
            ("dump_l", &self.dump_l),
            ("dump_r", &self.dump_r),
            ("bin_offset", &self.bin_offset),
            ("bin_half", &self.bin_half),
            ("book_center", &self.book_center),
            ("book_half", &self.book_half),
        ]
    }

    /// A position key as an array (after [`BinLitterParams::validate`]).
    pub fn at(&self, key: &str) -> Result<[f64; 3], ParamError> {
        let (_, v) = self.positions().into_iter().find(|(k, _)| *k == key).expect("a position key");
        vec3(key, v)
    }
}
