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

/// Ball radius of pooltool's default ball (`pooltool.objects.ball.params.BallParams.R`, the
/// same 57.15 mm ball as [`crate::TableGeometry::default`]), m: the matched spin-decay radius
/// and cushion height are derived from it.
const POOLTOOL_R: f64 = 0.028575;

impl ThesisParams {
    /// The coefficients that make [`crate::ThesisPhysics`] follow pooltool's (pooltool-billiards
    /// 0.6.0) default ball physics, for validating the event engine against it (the thesis'
    /// calibrated [`ThesisParams::default`] stays the default everywhere else). Use it with
    /// [`ContactModels::pooltool`] (or [`crate::ThesisPhysics::pooltool_matched`], which takes
    /// both). Each value and its pooltool source (`pooltool.objects.ball.params.BallParams`
    /// defaults; motion laws in `pooltool.physics.evolve`):
    ///
    /// * `g` = 9.81 m/s^2 (`BallParams.g`).
    /// * rolling: a constant `u_r` = 0.01 (`BallParams.u_r`). pooltool's rolling law
    ///   (`physics.evolve._evolve_roll_state`) decelerates the centre by `u_r g`, the thesis'
    ///   rolling law with `lambda_ra = u_r`, `lambda_rr = 0`; both branches equal, the branch
    ///   threshold (1000 m/s) is never reached.
    /// * sliding: a constant `u_s` = 0.2 (`BallParams.u_s`). pooltool's sliding law
    ///   (`physics.evolve._evolve_slide_state`, slide time `2 |u| / (7 u_s g)` in
    ///   `ptmath.get_slide_time`) is the thesis' with `lambda_sa = u_s`, `lambda_sr = 0`: the
    ///   friction force `u_s m g` against the slip, whose direction is constant.
    /// * `rho` = 3/2 r_B^2 u_sp' / u_s = 2.7216 mm: pooltool decays omega_z at
    ///   `5 u_sp g / (2 r_B)` with `u_sp = u_sp' r_B`, `u_sp'` = `BallParams.u_sp_proportionality`
    ///   = 10 * 2/5 / 9 (`physics.evolve._evolve_perpendicular_spin_component`), 10.9 rad/s^2;
    ///   (C.1) gives `5 g rho lambda_sa / (3 r_B^2)` with `lambda_sa = u_s`. Equal for this rho.
    /// * `e_bb` = 0.95 (`BallParams.e_b`). `lambda_bb` = 0.05 (`BallParams.u_b`) is used only by
    ///   [`BallBallFriction::Thesis`]; pooltool's default friction is
    ///   [`BallBallFriction::Alciatore`] (in [`ContactModels::pooltool`]).
    /// * The cushion planes `e_bc`, `delta_v` keep the thesis' values: pooltool's cushion is
    ///   [`CushionModel::Han2005`] (in [`ContactModels::pooltool`]), they are unused there.
    /// * `cushion_fit_speed`, `max_cue_speed`: the thesis' guards (pooltool has none).
    pub fn pooltool_matched() -> Self {
        let (u_s, u_r, u_sp_prop) = (0.2, 0.01, 10.0 * 2.0 / 5.0 / 9.0);
        let constant = |mu: f64| PiecewiseFriction { threshold: 1e3, c_low: mu, k_low: 0.0, c_high: mu, k_high: 0.0 };
        Self {
            g: 9.81,
            rolling: constant(u_r),
            sliding: constant(u_s),
            rho: 1.5 * POOLTOOL_R * POOLTOOL_R * u_sp_prop / u_s,
            e_bb: 0.95,
            lambda_bb: 0.05,
            ..Self::default()
        }
    }
}

/// The ball-cushion (and ball-jaw) collision law of [`crate::ThesisPhysics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CushionModel {
    /// The thesis' model (App. C "Ball-Cushion Collision"): the regression planes
    /// [`ThesisParams::e_bc`] and [`ThesisParams::delta_v`], rolling right after the contact.
    ThesisPlanes,
    /// Han (2005), "Dynamics in carom and three cushion billiards" (J. Mech. Sci. Technol. 19),
    /// eqs. 14-23, as pooltool uses it (`pooltool.physics.resolve.ball_cushion.han_2005`, its
    /// fastest physical cushion model): one impulse at the contact point on the cushion nose,
    /// which lies `height` above the cloth, at `theta = asin(height / r_B - 1)` above the
    /// ball's equator; the normal impulse gives the relative normal speed the restitution
    /// `restitution`, the tangential one is Coulomb friction `friction` against the slip of the
    /// contact point, capped at the impulse that stops the slip. The ball keeps the spin the
    /// impulse leaves (usually sliding afterwards); the vertical part of the impulse changes
    /// only the spin (the cloth holds the ball down).
    Han2005 {
        /// Height of the cushion nose above the cloth, m (must lie in (r_B, 2 r_B)).
        height: f64,
        /// Coefficient of restitution e_c.
        restitution: f64,
        /// Coefficient of friction f_c between ball and cushion.
        friction: f64,
    },
}

/// The tangential (friction) impulse of a ball-ball collision of [`crate::ThesisPhysics`].
/// Both cap it at `m |v_Dt| / 7`, the impulse that stops the contact points' relative slip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BallBallFriction {
    /// The thesis (App. C "Ball-Ball Collision"): `|p_t| = lambda_bb |p_n|` with the normal
    /// impulse `|p_n| = (1 + e_bb)/2 m |v_Dn|`.
    Thesis,
    /// pooltool's `FrictionalInelastic` ball-ball model with `AlciatoreBallBallFriction`
    /// (`pooltool.physics.resolve.ball_ball.frictional_inelastic`, `...ball_ball.friction`):
    /// the tangential velocity change of each ball is `mu e_bb |v_Dn|` (pooltool scales the
    /// friction with the normal *separation* speed, not with the normal impulse: a factor
    /// `2 e_bb / (1 + e_bb)` = 0.974 below the thesis' form), with Alciatore's fit (TP A-14)
    /// `mu = a + b exp(-c |v_Dt|)` of the relative tangential speed of the contact points
    /// (`b = 0` gives a constant `mu = a`, pooltool's `AverageBallBallFriction`).
    Alciatore {
        /// Constant term.
        a: f64,
        /// Amplitude of the exponential term.
        b: f64,
        /// Decay rate of the exponential term, s/m.
        c: f64,
    },
}

/// The contact laws [`crate::ThesisPhysics`] uses; `Default` is the thesis' (App. C).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactModels {
    /// Ball-cushion and ball-jaw collisions.
    pub cushion: CushionModel,
    /// Friction of ball-ball collisions.
    pub ball_ball: BallBallFriction,
}

impl Default for ContactModels {
    fn default() -> Self {
        Self { cushion: CushionModel::ThesisPlanes, ball_ball: BallBallFriction::Thesis }
    }
}

impl ContactModels {
    /// pooltool 0.6.0's contact laws, as near as they can be matched (see
    /// [`ThesisParams::pooltool_matched`] for the rest):
    ///
    /// * ball-ball: `FrictionalInelastic` with `AlciatoreBallBallFriction(a = 0.009951,
    ///   b = 0.108, c = 1.088)`, pooltool's default (`pooltool.physics.resolve.resolver.
    ///   default_resolver`); restitution `e_b` = 0.95 is [`ThesisParams::e_bb`].
    /// * cushions and jaws: [`CushionModel::Han2005`] with `e_c` = 0.85 and `f_c` = 0.2
    ///   (`BallParams.e_c`, `BallParams.f_c`) and the nose at 0.64 ball diameters,
    ///   36.58 mm (`pooltool.objects.table.specs.PocketTableSpecs.cushion_height`).
    ///   pooltool's *default* cushion is `StrongeCompliant` (a compliant contact with a
    ///   stick-slip history through the impact, `omega_ratio` 1.8), which this engine does
    ///   not implement; Han 2005 is pooltool's fastest physical cushion model
    ///   (`pooltool.physics.resolve.ball_cushion.han_2005`).
    pub fn pooltool() -> Self {
        Self {
            cushion: CushionModel::Han2005 { height: 0.64 * 2.0 * POOLTOOL_R, restitution: 0.85, friction: 0.2 },
            ball_ball: BallBallFriction::Alciatore { a: 9.951e-3, b: 0.108, c: 1.088 },
        }
    }

    /// Checks that every coefficient is finite and in its physical range for balls of
    /// radius `r` (m).
    pub fn validate(&self, r: f64) -> Result<()> {
        let bad = |name: &'static str, value: f64| Err(PoolError::InvalidParameter { name, value });
        if let CushionModel::Han2005 { height, restitution, friction } = self.cushion {
            if !(height.is_finite() && height > r && height < 2.0 * r) {
                return bad("cushion.height", height);
            }
            if !(0.0..=1.0).contains(&restitution) {
                return bad("cushion.restitution", restitution);
            }
            if !(friction.is_finite() && friction >= 0.0) {
                return bad("cushion.friction", friction);
            }
        }
        if let BallBallFriction::Alciatore { a, b, c } = self.ball_ball {
            for (name, v) in [("ball_ball.a", a), ("ball_ball.b", b), ("ball_ball.c", c)] {
                if !(v.is_finite() && v >= 0.0) {
                    return bad(name, v);
                }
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
