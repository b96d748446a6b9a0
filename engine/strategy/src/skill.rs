//! A player's execution skill (Sec. 4.5): normal noise on impulse and angle, and the
//! discount factor of (4.8). Presets from Table 4.5.

use crate::error::{Result, check_range};

/// Skill and planning horizon of one player.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Skill {
    /// Standard deviation of the stroke impulse, N s.
    pub sigma_p: f64,
    /// Standard deviation of the stroke angle, rad.
    pub sigma_theta: f64,
    /// Discount factor gamma of (4.8).
    pub gamma: f64,
}

impl Skill {
    /// The robot of Table 4.5: sigma_p 0.03 N s, sigma_theta 0.012 rad, gamma 1.
    pub const ROBOT: Skill = Skill { sigma_p: 0.03, sigma_theta: 0.012, gamma: 1.0 };
    /// The human of Table 4.5: sigma_p 0.01 N s, sigma_theta **0.007** rad, gamma 0.5.
    ///
    /// Table 4.5 prints 0.07 rad; we read it as a typo for 0.007 because the whole text says
    /// otherwise: (i) the sentence around the table, "the human has got better pocketing
    /// skill, represented by smaller sigma_p, sigma_theta", needs sigma_theta below the
    /// robot's 0.012; (ii) the human's measured objective difficulty P_o = 0.36 kappa + 0.27
    /// (Sec. 4.6) is what 0.007 rad gives on the same shots through (4.5), 0.07 rad would
    /// pot a tenth of them (measured on random tables: docs/pool.md, test
    /// `table_4_5_reading_matches_the_objective_difficulty`); (iii) the unconstrained robot
    /// wins about 30 % in the thesis, 94 % against a 0.07 rad human. [`Skill::HUMAN_AS_PRINTED`]
    /// keeps the printed value for sensitivity runs.
    pub const HUMAN: Skill = Skill { sigma_p: 0.01, sigma_theta: 0.007, gamma: 0.5 };
    /// Table 4.5's human as printed (sigma_theta 0.07 rad).
    pub const HUMAN_AS_PRINTED: Skill = Skill { sigma_p: 0.01, sigma_theta: 0.07, gamma: 0.5 };

    /// Checks that the deviations are finite and non-negative and gamma in [0, 1].
    pub fn validated(self) -> Result<Self> {
        check_range("sigma_p", self.sigma_p, 0.0, 10.0, "a standard deviation in [0, 10] N s")?;
        check_range("sigma_theta", self.sigma_theta, 0.0, 3.2, "a standard deviation in [0, pi] rad")?;
        check_range("gamma", self.gamma, 0.0, 1.0, "a discount factor in [0, 1]")?;
        Ok(self)
    }
}
