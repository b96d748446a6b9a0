//! Input checks shared by every simulator: a table state and a stroke the model can take.

use std::f64::consts::FRAC_PI_2;

use crate::table::{Stroke, TableGeometry, TableState};
use crate::{PoolError, Result};

/// Overlap (m) and off-table distance tolerated as rounding. The event search stops balls at
/// contact to within its root-finding tolerance, so rest states can overlap by a few nm
/// (3.6e-9 m seen in the strategist's games); 1 um is far below any physical meaning.
pub const POSITION_TOL: f64 = 1e-6;

/// Checks that every ball on the table is finite, inside the cushions (centre at least
/// `r_B` from every nose line) and clear of every other ball; and that the cue ball is on
/// the table.
pub fn validate_state(g: &TableGeometry, s: &TableState) -> Result<()> {
    let r = g.ball_radius;
    for (i, b) in s.balls.iter().enumerate() {
        let finite = b.pos.iter().chain(&b.vel).chain(&b.spin).all(|x| x.is_finite());
        if !finite {
            return Err(PoolError::NonFiniteState { ball: i as u8 });
        }
    }
    if !s.balls[0].on_table() {
        return Err(PoolError::CueBallPocketed);
    }
    for (i, b) in s.balls.iter().enumerate().filter(|(_, b)| b.on_table()) {
        let [x, y] = b.pos;
        let inside = x >= r - POSITION_TOL && x <= g.length - r + POSITION_TOL && y >= r - POSITION_TOL && y <= g.width - r + POSITION_TOL;
        if !inside {
            return Err(PoolError::OffTable { ball: i as u8, x, y });
        }
    }
    for i in 0..s.balls.len() {
        for j in i + 1..s.balls.len() {
            let (a, b) = (&s.balls[i], &s.balls[j]);
            if !(a.on_table() && b.on_table()) {
                continue;
            }
            let d = (a.pos[0] - b.pos[0]).hypot(a.pos[1] - b.pos[1]);
            let depth = 2.0 * r - d;
            if depth > POSITION_TOL {
                return Err(PoolError::Overlap { a: i as u8, b: j as u8, depth });
            }
        }
    }
    Ok(())
}

/// Checks a stroke: finite numbers, a positive impulse giving at most `max_speed` (m/s),
/// a cue elevation `gamma` in (0, pi/2] and a contact point on the visible half of the ball
/// (`|alpha|, |beta| < pi/2`).
pub fn validate_stroke(g: &TableGeometry, s: &Stroke, max_speed: f64) -> Result<()> {
    let fields = [("impulse", s.impulse), ("psi", s.psi), ("alpha", s.alpha), ("beta", s.beta), ("gamma", s.gamma)];
    for (name, value) in fields {
        if !value.is_finite() {
            return Err(PoolError::NonFiniteStroke { name, value });
        }
    }
    if s.impulse <= 0.0 {
        return Err(PoolError::NonPositiveImpulse(s.impulse));
    }
    if s.alpha.abs() >= FRAC_PI_2 || s.beta.abs() >= FRAC_PI_2 {
        return Err(PoolError::MissCue { alpha: s.alpha, beta: s.beta });
    }
    if s.gamma <= 0.0 || s.gamma > FRAC_PI_2 {
        return Err(PoolError::StrokeOutOfRange { name: "gamma", value: s.gamma, min: 0.0, max: FRAC_PI_2 });
    }
    let max_impulse = max_speed * g.ball_mass;
    if s.impulse * s.gamma.sin() > max_impulse {
        return Err(PoolError::StrokeOutOfRange { name: "impulse", value: s.impulse, min: 0.0, max: max_impulse / s.gamma.sin() });
    }
    Ok(())
}
