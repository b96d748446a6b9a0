//! The particle with friction of thesis (3.19), the test plant of Fig. 3.5 / Table 3.3:
//!
//! ```text
//! [x_{k+1}]   [1        dt        ] [x_k]   [   0   ]
//! [v_{k+1}] = [0  1 - D_p dt / M_p] [v_k] + [dt / M_p] u_k,      (x_0, v_0) = (0, 1)   (3.19)
//! ```
//!
//! Table 3.3: `dt = 0.01`, `M_p = 20`, `D_p = 5`.

use crate::error::{ControlError, Result};
use nalgebra::DMatrix;

/// Parameters of (3.19).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particle {
    /// Sampling time `dt` (s).
    pub dt: f64,
    /// Mass `M_p` (kg).
    pub mass: f64,
    /// Viscous friction `D_p` (N s / m).
    pub damping: f64,
}

impl Default for Particle {
    /// Table 3.3: `dt = 0.01`, `M_p = 20`, `D_p = 5`.
    fn default() -> Self {
        Particle { dt: 0.01, mass: 20.0, damping: 5.0 }
    }
}

impl Particle {
    /// Checked constructor: `dt > 0`, `M_p > 0`, `D_p >= 0`, all finite.
    pub fn new(dt: f64, mass: f64, damping: f64) -> Result<Particle> {
        let ok = dt > 0.0 && mass > 0.0 && damping >= 0.0;
        if !(ok && dt.is_finite() && mass.is_finite() && damping.is_finite()) {
            return Err(ControlError::Parameter(format!(
                "particle (3.19) needs dt > 0, M_p > 0, D_p >= 0 (got dt = {dt}, M_p = {mass}, D_p = {damping})"
            )));
        }
        Ok(Particle { dt, mass, damping })
    }

    /// Velocity factor `1 - D_p dt / M_p`.
    pub fn decay(&self) -> f64 {
        1.0 - self.damping * self.dt / self.mass
    }

    /// System matrix `A` of (3.19) (2 x 2).
    pub fn a(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[1.0, self.dt, 0.0, self.decay()])
    }

    /// Input matrix `B` of (3.19) (2 x 1).
    pub fn b(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 1, &[0.0, self.dt / self.mass])
    }

    /// One step of (3.19): `(x, v) <- A (x, v) + B u`.
    pub fn step(&self, state: [f64; 2], u: f64) -> [f64; 2] {
        [state[0] + self.dt * state[1], self.decay() * state[1] + self.dt / self.mass * u]
    }

    /// A dynamically consistent state and input reference from positions `x` (n >= 2):
    /// `v_i = (x_{i+1} - x_i) / dt`, `u_i = M_p (v_{i+1} - (1 - D_p dt / M_p) v_i) / dt`, so
    /// that `(x, v)_{i+1} = A (x, v)_i + B u_i` holds exactly; the last velocity repeats the one
    /// before it and the last input holds it. `states` gets `2 n` values (x, v interleaved),
    /// `inputs` `n`. No allocation.
    pub fn reference_from_positions(&self, x: &[f64], states: &mut [f64], inputs: &mut [f64]) -> Result<()> {
        let n = x.len();
        if n < 2 || states.len() != 2 * n || inputs.len() != n {
            return Err(crate::error::dim(
                "positions / states / inputs",
                "n >= 2 / 2 n / n",
                format!("{n} / {} / {}", states.len(), inputs.len()),
            ));
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::NonFinite("reference positions"));
        }
        for i in 0..n {
            let v = if i + 1 < n { (x[i + 1] - x[i]) / self.dt } else { (x[n - 1] - x[n - 2]) / self.dt };
            states[2 * i] = x[i];
            states[2 * i + 1] = v;
        }
        for i in 0..n {
            let (v, vn) = if i + 1 < n { (states[2 * i + 1], states[2 * i + 3]) } else { (states[2 * i + 1], states[2 * i + 1]) };
            inputs[i] = self.mass * (vn - self.decay() * v) / self.dt;
        }
        Ok(())
    }
}
