//! Kinematics of the planar 3-DOF arm (`py-sims/models/planar3.xml`) in task coordinates
//! `p = (x, y, psi)` of the plate site `p3_ee`: `psi = q1 + q2 + q3` is the direction of the
//! plate normal (the last link's axis), and
//!
//! ```text
//! x = a1 cos q1 + a2 cos(q1 + q2) + a3 cos psi,   y = a1 sin q1 + a2 sin(q1 + q2) + a3 sin psi
//! ```
//!
//! with `a1 = 0.35`, `a2 = 0.30` (link lengths) and `a3 = 0.11` (site offset along link 3).
//! Inverse kinematics is closed-form with a fixed elbow branch (`elbow = +1`: `q2 >= 0`).
//! Checked against mimic-kin's MJCF forward kinematics in `tests/volleyball_plan.rs`.

use crate::error::{Result, VolleyError, finite};

/// Why inverse kinematics failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IkFailure {
    /// The wrist point is out of reach (`|cos q2| > 1`).
    OutOfReach,
    /// Joint `joint` (0-based) leaves its range.
    JointLimit { joint: usize },
}

/// The arm's geometry, elbow branch and joint ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    pub a1: f64,
    pub a2: f64,
    pub a3: f64,
    /// `+1`: elbow branch with `q2 >= 0`; `-1`: `q2 <= 0`.
    pub elbow: f64,
    pub q_min: [f64; 3],
    pub q_max: [f64; 3],
}

impl Default for Arm {
    /// The values of planar3.xml.
    fn default() -> Self {
        Arm {
            a1: 0.35,
            a2: 0.30,
            a3: 0.11,
            elbow: 1.0,
            q_min: [-2.6179939, -2.6179939, -2.0943951],
            q_max: [2.6179939, 2.6179939, 2.0943951],
        }
    }
}

impl Arm {
    /// Validates the geometry (positive finite lengths, ordered finite ranges, elbow +-1).
    pub fn new(links: [f64; 3], elbow: f64, q_min: [f64; 3], q_max: [f64; 3]) -> Result<Self> {
        for a in links {
            if !(finite("arm link length", a)? > 0.0) {
                return Err(VolleyError::OutOfRange { what: "arm link length", expected: "> 0", value: a });
            }
        }
        if elbow != 1.0 && elbow != -1.0 {
            return Err(VolleyError::OutOfRange { what: "elbow", expected: "+1 or -1", value: elbow });
        }
        for j in 0..3 {
            finite("joint range", q_min[j])?;
            finite("joint range", q_max[j])?;
            if q_min[j] >= q_max[j] {
                return Err(VolleyError::OutOfRange { what: "joint range", expected: "q_min < q_max", value: q_min[j] });
            }
        }
        Ok(Arm { a1: links[0], a2: links[1], a3: links[2], elbow, q_min, q_max })
    }

    /// Forward kinematics `q -> (x, y, psi)`.
    pub fn forward(&self, q: &[f64; 3]) -> [f64; 3] {
        let (s1, s12, psi) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        [
            self.a1 * s1.cos() + self.a2 * s12.cos() + self.a3 * psi.cos(),
            self.a1 * s1.sin() + self.a2 * s12.sin() + self.a3 * psi.sin(),
            psi,
        ]
    }

    /// Closed-form inverse kinematics on the configured elbow branch, checked against the
    /// joint ranges (shrunk by `margin` rad).
    pub fn inverse(&self, p: &[f64; 3], margin: f64) -> std::result::Result<[f64; 3], IkFailure> {
        let psi = p[2];
        let (wx, wy) = (p[0] - self.a3 * psi.cos(), p[1] - self.a3 * psi.sin());
        let c2 = (wx * wx + wy * wy - self.a1 * self.a1 - self.a2 * self.a2) / (2.0 * self.a1 * self.a2);
        if !(-1.0..=1.0).contains(&c2) {
            return Err(IkFailure::OutOfReach);
        }
        let q2 = self.elbow * c2.acos();
        let q1 = wy.atan2(wx) - (self.a2 * q2.sin()).atan2(self.a1 + self.a2 * q2.cos());
        let q = [q1, q2, psi - q1 - q2];
        for j in 0..3 {
            if q[j] < self.q_min[j] + margin || q[j] > self.q_max[j] - margin {
                return Err(IkFailure::JointLimit { joint: j });
            }
        }
        Ok(q)
    }

    /// Task Jacobian `d(x, y, psi)/dq`, row-major.
    pub fn jacobian(&self, q: &[f64; 3]) -> [[f64; 3]; 3] {
        let (s1, s12, psi) = (q[0], q[0] + q[1], q[0] + q[1] + q[2]);
        let (x3, y3) = (self.a3 * psi.cos(), self.a3 * psi.sin());
        let (x2, y2) = (self.a2 * s12.cos() + x3, self.a2 * s12.sin() + y3);
        let (x1, y1) = (self.a1 * s1.cos() + x2, self.a1 * s1.sin() + y2);
        [[-y1, -y2, -y3], [x1, x2, x3], [1.0, 1.0, 1.0]]
    }

    /// Joint velocities for the task velocity `pd` (Cramer's rule); `None` near a singularity
    /// (`|det J| < 1e-9`).
    pub fn joint_velocity(&self, q: &[f64; 3], pd: &[f64; 3]) -> Option<[f64; 3]> {
        let j = self.jacobian(q);
        let det = |m: &[[f64; 3]; 3]| {
            m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
        };
        let d = det(&j);
        if d.abs() < 1e-9 {
            return None;
        }
        let mut out = [0.0; 3];
        for (c, o) in out.iter_mut().enumerate() {
            let mut m = j;
            for r in 0..3 {
                m[r][c] = pd[r];
            }
            *o = det(&m) / d;
        }
        Some(out)
    }
}
