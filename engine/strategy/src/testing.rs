//! A test double of a table simulator, for this crate's tests and for runs before a real
//! table is available: [`StraightLineTable`]. It is **not** the thesis' physics.
//!
//! Balls slide on straight lines with constant deceleration; a contact splits the moving
//! ball's velocity along the line of centres (to the ball hit) and the tangent (kept), as for
//! equal masses with e = 1 and no friction; moving balls are advanced one after the other (a
//! chain, not simultaneous motion; at most 64 contacts); cushions reflect specularly with restitution `cushion_e`; a ball
//! whose centre comes within half a mouth width plus a ball radius of a mouth centre drops
//! (the centre cannot reach the corner itself). Marching in 2 mm steps.

use mimic_pool::{Ball, BallId, BallMotion, Pocket, PoolError, ShotEvent, ShotOutcome, ShotSimulator, Stroke, TableGeometry, TableState};

use crate::geometry::mouth_width;

/// The straight-line test double.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLineTable {
    pub geometry: TableGeometry,
    /// Deceleration, m/s^2.
    pub decel: f64,
    /// Cushion restitution (speed factor).
    pub cushion_e: f64,
}

impl Default for StraightLineTable {
    fn default() -> Self {
        Self { geometry: TableGeometry::default(), decel: 0.3, cushion_e: 0.8 }
    }
}

struct Run<'a> {
    g: &'a TableGeometry,
    balls: [Ball; 16],
    events: Vec<ShotEvent>,
    decel: f64,
    e: f64,
}

impl Run<'_> {
    /// Moves ball `k` from its position with speed `v` along `u`, starting at time `t`, until
    /// it rests, drops or touches a ball: returns the contact as (ball hit, speed and
    /// direction at contact, time).
    fn travel(&mut self, k: usize, mut u: [f64; 2], mut v: f64, mut t: f64) -> Option<(usize, f64, [f64; 2], f64)> {
        let g = self.g;
        let r = g.ball_radius;
        let ds: f64 = 0.002;
        let mut p = self.balls[k].pos;
        while v > 1e-4 {
            let step = ds.min(v * v / (2.0 * self.decel));
            let q = [p[0] + u[0] * step, p[1] + u[1] * step];
            let v2 = (v * v - 2.0 * self.decel * step).max(0.0).sqrt();
            t += step / (0.5 * (v + v2)).max(1e-9);
            v = v2;
            // Ball contact.
            for j in 0..16 {
                if j == k || !self.balls[j].on_table() {
                    continue;
                }
                let d = (self.balls[j].pos[0] - q[0]).hypot(self.balls[j].pos[1] - q[1]);
                if d < 2.0 * r {
                    self.balls[k].pos = p;
                    let (a, b) = (k.min(j) as BallId, k.max(j) as BallId);
                    self.events.push(ShotEvent::BallBall { t, a, b });
                    return Some((j, v, u, t));
                }
            }
            p = q;
            // Pockets.
            for pocket in Pocket::ALL {
                let m = pocket.mouth_centre(g);
                if (p[0] - m[0]).hypot(p[1] - m[1]) < 0.5 * mouth_width(pocket, g) + r {
                    self.balls[k] = Ball::pocketed(p, pocket);
                    self.events.push(ShotEvent::Pocketed { t, ball: k as BallId, pocket });
                    return None;
                }
            }
            // Cushions.
            let mut hit = false;
            if p[0] < r || p[0] > g.length - r {
                u[0] = -u[0];
                p[0] = p[0].clamp(r, g.length - r);
                hit = true;
            }
            if p[1] < r || p[1] > g.width - r {
                u[1] = -u[1];
                p[1] = p[1].clamp(r, g.width - r);
                hit = true;
            }
            if hit {
                v *= self.e;
                self.events.push(ShotEvent::Cushion { t, ball: k as BallId });
            }
        }
        self.balls[k].pos = p;
        None
    }
}

impl ShotSimulator for StraightLineTable {
    fn geometry(&self) -> &TableGeometry {
        &self.geometry
    }

    fn simulate(&self, state: &TableState, stroke: &Stroke) -> mimic_pool::Result<ShotOutcome> {
        for (name, value) in
            [("impulse", stroke.impulse), ("psi", stroke.psi), ("alpha", stroke.alpha), ("beta", stroke.beta), ("gamma", stroke.gamma)]
        {
            if !value.is_finite() {
                return Err(PoolError::NonFiniteStroke { name, value });
            }
        }
        if stroke.impulse <= 0.0 {
            return Err(PoolError::NonPositiveImpulse(stroke.impulse));
        }
        if !state.balls[0].on_table() {
            return Err(PoolError::CueBallPocketed);
        }
        let mut run = Run { g: &self.geometry, balls: state.balls, events: Vec::new(), decel: self.decel, e: self.cushion_e };
        let u = [stroke.psi.cos(), stroke.psi.sin()];
        let v0 = stroke.impulse / self.geometry.ball_mass;
        let mut queue = vec![(0usize, u, v0, 0.0)];
        let mut contacts = 0;
        while let Some((k, u, v, t)) = queue.pop() {
            let Some((j, v, u, t)) = run.travel(k, u, v, t) else { continue };
            contacts += 1;
            if contacts > 64 {
                break;
            }
            let c = run.balls[k].pos;
            let o = run.balls[j].pos;
            let d = (o[0] - c[0]).hypot(o[1] - c[1]);
            let n = [(o[0] - c[0]) / d, (o[1] - c[1]) / d];
            let un = (u[0] * n[0] + u[1] * n[1]).max(0.0);
            let tang = [u[0] - un * n[0], u[1] - un * n[1]];
            let tl = tang[0].hypot(tang[1]);
            if tl > 1e-9 {
                queue.push((k, [tang[0] / tl, tang[1] / tl], v * tl, t));
            }
            if un > 1e-9 {
                queue.push((j, n, v * un, t));
            }
        }
        let mut final_state = TableState { balls: run.balls };
        for b in final_state.balls.iter_mut() {
            if b.on_table() {
                *b = Ball::at_rest(b.pos);
            } else if let BallMotion::Pocketed(_) = b.motion {
                b.vel = [0.0; 2];
            }
        }
        let mut events = run.events;
        events.sort_by(|a, b| time(a).total_cmp(&time(b)));
        let duration = events.last().map_or(0.0, time);
        Ok(ShotOutcome { final_state, events, duration })
    }
}

fn time(e: &ShotEvent) -> f64 {
    match *e {
        ShotEvent::BallBall { t, .. } | ShotEvent::Cushion { t, .. } | ShotEvent::Pocketed { t, .. } => t,
    }
}
