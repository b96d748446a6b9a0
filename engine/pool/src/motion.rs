//! Closed-form motion of one ball between events (thesis App. C, "Rolling on the Table",
//! "Sliding on the Table", (C.1)).
//!
//! Frame: table plane x/y, z up; the contact point with the cloth is `B = C - r_B e_z`.
//!
//! * **Sliding**: the slip velocity `v_Bt = v_C + omega x r_CB = v_C + r_B (-omega_y, omega_x)`
//!   feels `f_slide = -m g (lambda_sa + lambda_sr |v_Bt|) v_Bt/|v_Bt|`. With
//!   `Theta = 2/5 m r_B^2` the slip keeps its direction and
//!   `d|v_Bt|/dt = -7/2 g (lambda_sa + lambda_sr |v_Bt|)`, while `dv_C = 2/7 dv_Bt` and
//!   `d omega_xy = 5/(2 r_B) (dv_y, -dv_x)`.
//! * **Rolling**: `v_Bt = 0`, `omega_t = -r_CB x v_C / |r_CB|^2`; `f_roll = -m g (lambda_ra +
//!   lambda_rr |v_C|) v_C/|v_C|` acts on the centre (as calibrated: the measured deceleration
//!   divided by g), so `d|v_C|/dt = -g (lambda_ra + lambda_rr |v_C|)` along a straight line.
//! * **Spin** about z (C.1): `d omega_n/dt = -sign(omega_n) 2/(3 Theta) m g rho lambda_sa
//!   = -sign(omega_n) 5 g rho lambda_sa / (3 r_B^2)` in every phase until omega_n = 0. The
//!   thesis writes Theta = 0.4 m r_B; we read it as the solid-sphere 0.4 m r_B^2 (the only
//!   dimensionally consistent reading), and use the low-speed lambda_sa (0.2014): the
//!   contact patch spins about its centre, where the slip is zero.
//!
//! Both speed laws are `ds/dt = -(a + b s)` with constant `a, b` on a friction branch,
//! solved exactly by [`SpeedLaw`]; a branch change, the end of sliding, rest and omega_n = 0
//! end a [`Segment`].

use crate::params::{PiecewiseFriction, ThesisParams};
use crate::table::{Ball, BallMotion};

/// Speeds below this count as zero, m/s.
pub(crate) const V_EPS: f64 = 1e-9;
/// Spin rates below this count as zero, rad/s.
pub(crate) const W_EPS: f64 = 1e-9;

/// `ds/dt = -(a + b s)`: `s(t) = s0 e^{-bt} + a (e^{-bt} - 1)/b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SpeedLaw {
    pub a: f64,
    pub b: f64,
}

/// `(e^{-bt} - 1)/b` (-> -t for b = 0).
fn phi1(b: f64, t: f64) -> f64 {
    if b == 0.0 { -t } else { (-b * t).exp_m1() / b }
}

/// `integral_0^t phi1 = ((1 - e^{-bt})/b - t)/b` (-> -t^2/2 for b = 0), series near bt = 0.
fn phi2(b: f64, t: f64) -> f64 {
    let x = b * t;
    if x.abs() < 1e-3 { t * t * (-0.5 + x / 6.0 - x * x / 24.0 + x * x * x / 120.0) } else { (-phi1(b, t) - t) / b }
}

impl SpeedLaw {
    /// Law of the friction branch holding at speed `s`, with `scale` the deceleration per
    /// unit coefficient (g for rolling, 7/2 g for the slip).
    pub fn of(f: &PiecewiseFriction, s: f64, scale: f64) -> Self {
        let (c, k) = f.branch(s);
        Self { a: scale * c, b: scale * k }
    }
    /// Speed after `t` from `s0`.
    pub fn speed(&self, s0: f64, t: f64) -> f64 {
        s0 * (-self.b * t).exp() + self.a * phi1(self.b, t)
    }
    /// Path length covered in `t` from `s0`.
    pub fn distance(&self, s0: f64, t: f64) -> f64 {
        -s0 * phi1(self.b, t) + self.a * phi2(self.b, t)
    }
    /// Deceleration at speed `s`.
    pub fn rate(&self, s: f64) -> f64 {
        self.a + self.b * s
    }
    /// Time to slow from `s0` to `s1 <= s0` (needs a positive deceleration at `s1`):
    /// `t = ln(1 + b (s0 - s1)/(a + b s1)) / b`.
    pub fn time_to(&self, s0: f64, s1: f64) -> f64 {
        let d = self.rate(s1);
        let x = self.b * (s0 - s1) / d;
        if x.abs() < 1e-12 { (s0 - s1) / d } else { x.ln_1p() / self.b }
    }
}

/// Phase of a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Phase {
    Stationary,
    Spinning,
    Rolling,
    Sliding,
}

/// One ball's motion from `t0` until `end` (absolute shot times, s), in closed form.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Segment {
    pub t0: f64,
    pub end: f64,
    pub phase: Phase,
    r0: [f64; 2],
    v0: [f64; 2],
    w0: [f64; 3],
    /// Unit direction of v_C (rolling) or of the slip v_Bt (sliding).
    dir: [f64; 2],
    /// |v_C| (rolling) or |v_Bt| (sliding) at t0.
    s0: f64,
    law: SpeedLaw,
    /// d omega_z / dt over the segment.
    wz_rate: f64,
    /// v_C at `end` (the velocity moves on the straight segment v0 -> v_end).
    v_end: [f64; 2],
    /// Bounds over the segment: largest |v_C| and |a_C|.
    pub vmax: f64,
    pub amax: f64,
    /// What happens at `end`.
    ends: SegEnd,
}

/// What ends a segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SegEnd {
    /// Nothing (at rest for good).
    Never,
    /// The speed crosses a friction-branch threshold.
    Branch,
    /// The slip (sliding) or the speed (rolling) reaches zero.
    Stop,
    /// omega_z reaches zero.
    SpinOut,
}

/// The slip velocity of the contact point with the cloth.
pub(crate) fn slip(v: [f64; 2], w: [f64; 3], r: f64) -> [f64; 2] {
    [v[0] - r * w[1], v[1] + r * w[0]]
}

fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}

impl Segment {
    /// Starts a segment at time `t0` from the ball state `b`: classifies the phase (sliding if
    /// the contact point slips, rolling if it moves, spinning if only omega_z is left) and
    /// snaps the state onto it (a rolling ball gets the exact rolling omega_xy).
    pub fn start(t0: f64, b: &Ball, p: &ThesisParams, radius: f64) -> Self {
        let u = slip(b.vel, b.spin, radius);
        let us = norm(u);
        let vs = norm(b.vel);
        let mut w = b.spin;
        let wz_decel = 5.0 * p.g * p.rho * p.sliding.c_low / (3.0 * radius * radius);
        let mut seg = Segment {
            t0,
            end: f64::INFINITY,
            phase: Phase::Stationary,
            r0: b.pos,
            v0: b.vel,
            w0: w,
            dir: [0.0; 2],
            v_end: [0.0; 2],
            s0: 0.0,
            law: SpeedLaw { a: 0.0, b: 0.0 },
            wz_rate: 0.0,
            vmax: 0.0,
            amax: 0.0,
            ends: SegEnd::Never,
        };
        if w[2].abs() <= W_EPS {
            w[2] = 0.0;
        }
        let wz_end = if w[2] != 0.0 {
            seg.wz_rate = -w[2].signum() * wz_decel;
            w[2].abs() / wz_decel
        } else {
            f64::INFINITY
        };
        let move_end;
        if us > V_EPS && us > 1e-9 * vs {
            seg.phase = Phase::Sliding;
            seg.dir = [u[0] / us, u[1] / us];
            seg.s0 = us;
            seg.law = SpeedLaw::of(&p.sliding, us, 3.5 * p.g);
            let (target, ends) =
                if us > p.sliding.threshold * (1.0 + 1e-9) { (p.sliding.threshold, SegEnd::Branch) } else { (0.0, SegEnd::Stop) };
            seg.ends = ends;
            move_end = seg.law.time_to(us, target);
            let dv = 2.0 / 7.0 * (target - us);
            let v_end = [b.vel[0] + dv * seg.dir[0], b.vel[1] + dv * seg.dir[1]];
            seg.v_end = v_end;
            seg.vmax = vs.max(norm(v_end));
            seg.amax = 2.0 / 7.0 * seg.law.rate(us).max(seg.law.rate(target));
        } else if vs > V_EPS {
            seg.phase = Phase::Rolling;
            seg.dir = [b.vel[0] / vs, b.vel[1] / vs];
            w[0] = -b.vel[1] / radius;
            w[1] = b.vel[0] / radius;
            seg.s0 = vs;
            seg.law = SpeedLaw::of(&p.rolling, vs, p.g);
            let (target, ends) =
                if vs > p.rolling.threshold * (1.0 + 1e-9) { (p.rolling.threshold, SegEnd::Branch) } else { (0.0, SegEnd::Stop) };
            seg.ends = ends;
            move_end = seg.law.time_to(vs, target);
            seg.v_end = [seg.dir[0] * target, seg.dir[1] * target];
            seg.vmax = vs;
            seg.amax = seg.law.rate(vs).max(seg.law.rate(target));
        } else {
            seg.v0 = [0.0; 2];
            w[0] = 0.0;
            w[1] = 0.0;
            seg.phase = if w[2] != 0.0 { Phase::Spinning } else { Phase::Stationary };
            move_end = f64::INFINITY;
        }
        seg.w0 = w;
        let dur = move_end.min(wz_end);
        if wz_end < move_end {
            seg.ends = SegEnd::SpinOut;
        }
        seg.end = t0 + dur;
        seg
    }

    /// Whether the centre moves in this segment.
    pub fn moving(&self) -> bool {
        matches!(self.phase, Phase::Rolling | Phase::Sliding)
    }

    /// Whether the centre can move against `n` (n . v_C < 0) during the segment: the velocity
    /// runs on the straight segment v0 -> v_end, so checking both ends suffices.
    pub fn approaches(&self, n: [f64; 2]) -> bool {
        match self.phase {
            Phase::Rolling => n[0] * self.dir[0] + n[1] * self.dir[1] < 0.0,
            Phase::Sliding => n[0] * self.v0[0] + n[1] * self.v0[1] < 0.0 || n[0] * self.v_end[0] + n[1] * self.v_end[1] < 0.0,
            Phase::Stationary | Phase::Spinning => false,
        }
    }

    /// Upper bound of the path length covered in the `span` seconds after `t`.
    pub fn travel_bound(&self, t: f64, span: f64) -> f64 {
        match self.phase {
            Phase::Rolling => {
                let tau = t - self.t0;
                (self.law.distance(self.s0, tau + span) - self.law.distance(self.s0, tau)).max(0.0)
            }
            _ => self.vmax * span,
        }
    }

    /// Whether the centre certainly stays farther than `radius` from the point `q` (rolling
    /// segments are straight: the line's distance to `q` decides).
    pub fn misses_point(&self, q: [f64; 2], radius: f64) -> bool {
        match self.phase {
            Phase::Rolling => {
                let d = [q[0] - self.r0[0], q[1] - self.r0[1]];
                (d[0] * self.dir[1] - d[1] * self.dir[0]).abs() > radius
            }
            Phase::Stationary | Phase::Spinning => true,
            Phase::Sliding => false,
        }
    }

    /// Unit direction of the acceleration's opposite (v_C or slip direction); zero at rest.
    pub fn dir(&self) -> [f64; 2] {
        self.dir
    }

    /// Position and velocity at absolute time `t` (t0 <= t <= end).
    pub fn pos_vel(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let tau = t - self.t0;
        let d = self.dir;
        match self.phase {
            Phase::Stationary | Phase::Spinning => (self.r0, [0.0; 2]),
            Phase::Rolling => {
                let s = self.law.speed(self.s0, tau).max(0.0);
                let x = self.law.distance(self.s0, tau);
                ([self.r0[0] + d[0] * x, self.r0[1] + d[1] * x], [d[0] * s, d[1] * s])
            }
            Phase::Sliding => {
                let us = self.law.speed(self.s0, tau).max(0.0);
                let dv = 2.0 / 7.0 * (us - self.s0);
                let dx = 2.0 / 7.0 * (self.law.distance(self.s0, tau) - self.s0 * tau);
                (
                    [self.r0[0] + self.v0[0] * tau + d[0] * dx, self.r0[1] + self.v0[1] * tau + d[1] * dx],
                    [self.v0[0] + d[0] * dv, self.v0[1] + d[1] * dv],
                )
            }
        }
    }

    /// Full ball state at absolute time `t`.
    pub fn state(&self, t: f64, radius: f64) -> Ball {
        let tau = t - self.t0;
        let (pos, vel) = self.pos_vel(t);
        let mut wz = self.w0[2] + self.wz_rate * tau;
        if wz * self.w0[2] <= 0.0 {
            wz = 0.0;
        }
        let (spin, motion) = match self.phase {
            Phase::Stationary => ([0.0, 0.0, 0.0], BallMotion::Stationary),
            Phase::Spinning => ([0.0, 0.0, wz], BallMotion::Spinning),
            Phase::Rolling => ([-vel[1] / radius, vel[0] / radius, wz], BallMotion::Rolling),
            Phase::Sliding => {
                let dv = [vel[0] - self.v0[0], vel[1] - self.v0[1]];
                let k = 2.5 / radius;
                ([self.w0[0] + k * dv[1], self.w0[1] - k * dv[0], wz], BallMotion::Sliding)
            }
        };
        Ball { pos, vel, spin, motion }
    }

    /// State at the segment's end, snapped onto what ends there (rest, rolling, omega_z = 0).
    pub fn end_state(&self, radius: f64) -> Ball {
        let mut b = self.state(self.end, radius);
        if self.ends == SegEnd::SpinOut {
            b.spin[2] = 0.0;
        }
        if self.ends == SegEnd::Stop {
            match self.phase {
                Phase::Sliding => {
                    b.spin[0] = -b.vel[1] / radius;
                    b.spin[1] = b.vel[0] / radius;
                }
                Phase::Rolling => {
                    b.vel = [0.0; 2];
                    b.spin[0] = 0.0;
                    b.spin[1] = 0.0;
                }
                _ => {}
            }
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_law_matches_its_ode_and_inverse() {
        for law in [SpeedLaw { a: 0.5, b: 2.0 }, SpeedLaw { a: 0.07, b: -0.004 }, SpeedLaw { a: 0.3, b: 0.0 }] {
            let (s0, t) = (1.2, 0.4);
            let s = law.speed(s0, t);
            // ODE by central difference.
            let h = 1e-5;
            let ds = (law.speed(s0, t + h) - law.speed(s0, t - h)) / (2.0 * h);
            assert!((ds + law.rate(s)).abs() < 1e-7, "{ds} vs {}", -law.rate(s));
            // Distance is the integral of the speed (Simpson, 200 panels).
            let n = 200;
            let mut acc = law.speed(s0, 0.0) + s;
            for i in 1..n {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                acc += w * law.speed(s0, t * i as f64 / n as f64);
            }
            assert!((acc * t / (3.0 * n as f64) - law.distance(s0, t)).abs() < 1e-10);
            assert!((law.time_to(s0, s) - t).abs() < 1e-10);
        }
    }
}
