//! Calibrated coefficients of the thesis pool model (appendix C, "Calibration").
//!
//! Every default below cites the line of the thesis text file
//! (`shared/seed/000_cad5b6f8f63cdcf7.txt`) it comes from. Three parameters (rho, lambda_bb,
//! e_bb) are not measured in the thesis (line 9919: "cannot be evaluated precisely enough",
//! taken from its refs. [112], [309], whose numbers the extracted text does not give); their
//! defaults are the usual literature values and say so.

use crate::{PoolError, Result};

/// A friction coefficient that is affine in a speed `s` on two branches (thesis C "Rolling
/// friction coefficients" / "Sliding friction coefficients"):
/// `mu(s) = c_low + k_low s` for `s <= threshold`, `mu(s) = c_high + k_high s` above.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiecewiseFriction {
    /// Speed where the branches meet, m/s.
    pub threshold: f64,
    /// Velocity-independent coefficient at or below the threshold.
    pub c_low: f64,
    /// Velocity-dependent coefficient at or below the threshold, s/m.
    pub k_low: f64,
    /// Velocity-independent coefficient above the threshold.
    pub c_high: f64,
    /// Velocity-dependent coefficient above the threshold, s/m.
    pub k_high: f64,
}

impl PiecewiseFriction {
    /// `(c, k)` of the branch that holds at speed `s` (a speed within 1e-9 relative of the
    /// threshold counts as below it: after a branch change the low branch holds).
    pub fn branch(&self, s: f64) -> (f64, f64) {
        if s <= self.threshold * (1.0 + 1e-9) { (self.c_low, self.k_low) } else { (self.c_high, self.k_high) }
    }

    /// The coefficient `mu(s)`.
    pub fn mu(&self, s: f64) -> f64 {
        let (c, k) = self.branch(s);
        c + k * s
    }
}

/// Ball-cushion regression plane `c0 + cv |v_C| + ca Delta` (thesis line 9989-9991).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegressionPlane {
    /// Constant term.
    pub c0: f64,
    /// Coefficient of the speed before contact, s/m.
    pub cv: f64,
    /// Coefficient of the impact angle, 1/rad.
    pub ca: f64,
}

impl RegressionPlane {
    /// Value at speed `v` (m/s) and impact angle `delta` (rad), clamped to [0, 1] so that a
    /// cushion never adds energy (the plane leaves [0, 1] only outside the measured range,
    /// e.g. delta_v = 1.003 at 0 m/s and 90 deg).
    pub fn eval(&self, v: f64, delta: f64) -> f64 {
        (self.c0 + self.cv * v + self.ca * delta).clamp(0.0, 1.0)
    }
}

/// All coefficients of the thesis model. `Default` gives the calibrated values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThesisParams {
    /// Gravitational acceleration, m/s^2.
    pub g: f64,
    /// Rolling friction `lambda_ra + lambda_rr |v_C|` (line 9951-9957): 0.0011 + 0.1350 v for
    /// v <= 0.0473 m/s, 0.0075 - 0.0004 v above (the two branches meet at 0.0473 m/s).
    pub rolling: PiecewiseFriction,
    /// Sliding friction `lambda_sa + lambda_sr |v_Bt|` (line 9973-9979): 0.2014 + 0.4763 v
    /// low, 0.2322 + 0.0180 v high. The extracted text puts the break at 0.672 m/s, where the
    /// branches jump from 0.5215 to 0.2443; at **0.0672 m/s** they meet (0.23341 both, to five
    /// digits), exactly as the rolling branches meet at theirs. We read the break as
    /// 0.0672 m/s (a lost digit in extraction) and test the continuity.
    pub sliding: PiecewiseFriction,
    /// Spin-decay contact radius rho of (C.1), m. Not in the thesis; 2.7 mm makes the spin
    /// deceleration `5 g rho lambda_sa / (3 r_B^2)` = 10.9 rad/s^2, pooltool's default.
    pub rho: f64,
    /// Coefficient of restitution between two balls e_bb. Not in the thesis; 0.95 (the
    /// usual value for phenolic balls, also pooltool's default).
    pub e_bb: f64,
    /// Ball-ball friction coefficient lambda_bb. Not in the thesis; 0.05 (pooltool's default,
    /// inside the 0.03-0.08 range measured by Alciatore).
    pub lambda_bb: f64,
    /// Cushion coefficient of restitution e_bc(v, Delta) = 0.9331 - 0.0278 v - 0.1051 Delta
    /// (line 9989).
    pub e_bc: RegressionPlane,
    /// Cushion speed factor delta_v(v, Delta) = 0.7366 - 0.1094 v + 0.1698 Delta (line 9991).
    pub delta_v: RegressionPlane,
    /// Speed above which the cushion planes are held at their value, m/s. The planes are a
    /// fit over the speeds the 40 Hz camera tracked (the text gives no range); extrapolated,
    /// `delta_v = 0.7366 - 0.1094 v` reaches 0 at 6.7 m/s head-on, so a break ball would stop
    /// dead at the first cushion. We hold them at 2.5 m/s (6 cm per camera frame, the upper
    /// end of play speeds), our assumption, not the thesis'.
    pub cushion_fit_speed: f64,
    /// Largest cue-ball speed a stroke may give, m/s. Above 18.75 m/s the rolling coefficient
    /// 0.0075 - 0.0004 v turns negative, and topspin can raise the speed by 3/7 while sliding;
    /// 12 m/s (a hard break is 8-11 m/s) keeps every ball inside the model's range.
    pub max_cue_speed: f64,
}

impl Default for ThesisParams {
    fn default() -> Self {
        Self {
            g: 9.81,
            rolling: PiecewiseFriction { threshold: 0.0473, c_low: 0.0011, k_low: 0.1350, c_high: 0.0075, k_high: -0.0004 },
            sliding: PiecewiseFriction { threshold: 0.0672, c_low: 0.2014, k_low: 0.4763, c_high: 0.2322, k_high: 0.0180 },
            rho: 0.0027,
            e_bb: 0.95,
            lambda_bb: 0.05,
            e_bc: RegressionPlane { c0: 0.9331, cv: -0.0278, ca: -0.1051 },
            delta_v: RegressionPlane { c0: 0.7366, cv: -0.1094, ca: 0.1698 },
            cushion_fit_speed: 2.5,
            max_cue_speed: 12.0,
        }
    }
}

impl ThesisParams {
    /// Checks that every coefficient is finite and in its physical range.
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &'static str, value: f64| Err(PoolError::InvalidParameter { name, value });
        let all = [
            ("g", self.g),
            ("rolling.threshold", self.rolling.threshold),
            ("sliding.threshold", self.sliding.threshold),
            ("rho", self.rho),
            ("lambda_bb", self.lambda_bb),
            ("max_cue_speed", self.max_cue_speed),
            ("cushion_fit_speed", self.cushion_fit_speed),
        ];
        for (name, value) in all {
            if !value.is_finite() || value <= 0.0 {
                return bad(name, value);
            }
        }
        if !(0.0..=1.0).contains(&self.e_bb) {
            return bad("e_bb", self.e_bb);
        }
        for (name, f) in [("rolling", self.rolling), ("sliding", self.sliding)] {
            // Friction must decelerate over the whole allowed speed range.
            let v_top = self.max_cue_speed * 10.0 / 7.0;
            if f.c_low <= 0.0 || f.mu(f.threshold) <= 0.0 || f.mu(v_top) <= 0.0 {
                return bad(name, f.c_low);
            }
        }
        for (name, p) in [("e_bc", self.e_bc), ("delta_v", self.delta_v)] {
            if !(p.c0.is_finite() && p.cv.is_finite() && p.ca.is_finite()) {
                return bad(name, p.c0);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_branches_meet_at_their_thresholds() {
        let p = ThesisParams::default();
        for f in [p.rolling, p.sliding] {
            let low = f.c_low + f.k_low * f.threshold;
            let high = f.c_high + f.k_high * f.threshold;
            assert!((low - high).abs() < 2e-5, "{low} vs {high}");
        }
    }

    #[test]
    fn defaults_validate_and_bad_values_are_named() {
        ThesisParams::default().validate().unwrap();
        let p = ThesisParams { e_bb: 1.5, ..Default::default() };
        assert_eq!(p.validate(), Err(PoolError::InvalidParameter { name: "e_bb", value: 1.5 }));
        let p = ThesisParams { g: f64::NAN, ..Default::default() };
        assert!(matches!(p.validate(), Err(PoolError::InvalidParameter { name: "g", .. })));
    }
}
