//! Instantaneous changes of ball states: the cue stroke, ball-ball and ball-cushion
//! collisions (thesis App. C, "Stroke", "Ball-Ball Collision", "Ball-Cushion Collision").
//!
//! `Theta = 2/5 m r_B^2` is the ball's moment of inertia about its centre.

use crate::params::{BallBallFriction, CushionModel, ThesisParams};
use crate::table::{Ball, BallMotion, Stroke};

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn dot3(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cue-ball velocity and spin right after the stroke (App. C "Stroke"), in the table frame:
///
/// `v_C = |p|/m (sin gamma, 0, 0)`,
/// `omega_C = |p| r_B / Theta (sin a cos b cos g, -cos a cos b cos g + sin b sin g,
/// sin a cos b sin g)`, both rotated by `psi` about z.
///
/// The thesis prints `|p| |r_CA| / m` in front of omega_C; we read the `m` as `Theta`
/// (angular impulse over inertia, the only dimensionally consistent reading) with
/// `|r_CA| = r_B` (the contact point A is on the ball). The vertical part `|p| cos gamma`
/// of the impulse goes into the table. A level centre hit gives no spin; `beta > 0` gives
/// topspin (`sin beta = 2/5` is the natural-roll height), `alpha > 0` spin with
/// `omega_z > 0` (counter-clockwise seen from above).
pub(crate) fn stroke(ball: &mut Ball, s: &Stroke, m: f64, r: f64) {
    let theta = 0.4 * m * r * r;
    let (sa, ca) = s.alpha.sin_cos();
    let (sb, cb) = s.beta.sin_cos();
    let (sg, cg) = s.gamma.sin_cos();
    let v = s.impulse / m * sg;
    let k = s.impulse * r / theta;
    let w_local = [k * sa * cb * cg, k * (-ca * cb * cg + sb * sg), k * sa * cb * sg];
    let (sp, cp) = s.psi.sin_cos();
    ball.vel = [cp * v, sp * v];
    ball.spin = [cp * w_local[0] - sp * w_local[1], sp * w_local[0] + cp * w_local[1], w_local[2]];
    ball.motion = BallMotion::Sliding;
}

/// Normal approach speed (m/s) below which a ball-ball contact is resting, not a bounce:
/// it is resolved with restitution 0 (the pair leaves with equal normal velocities) and the
/// balls are set [`CONTACT_GAP`] apart.
///
/// Why (not in the thesis): two touching balls pressed together (a sliding ball driving into
/// one it touches, a slow cluster whose balls brake at different rates) collide again and
/// again with `e_bb = 0.95`, a bouncing-ball Zeno sequence of ever shorter flights that an
/// event-based simulator cannot finish (the study lost 4-19 of 120 games per setting to the
/// event budget). Physically the pair is in persistent contact and moves together along `n`;
/// the inelastic micro-collision plus the gap reproduces that on average: the pressed pair
/// meets again after `sqrt(2 CONTACT_GAP / a)` (a = relative normal acceleration, at most a
/// few m/s^2), always a positive time. At 5 mm/s a real bounce would move the struck ball
/// < 2 mm farther than the inelastic one (rolling friction ~0.011 g at that speed).
pub const RESTING_SPEED: f64 = 5e-3;

/// Gap (m) a resting contact leaves between the two balls (each moves half of it along `n`).
/// Half of it stays below [`crate::POSITION_TOL`], so a ball pushed into a third one by the
/// shift never overlaps it by more than the tolerance.
pub const CONTACT_GAP: f64 = 1e-6;

/// What a ball-ball contact did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Contact {
    /// The contact points were not approaching: nothing changed.
    Separating,
    /// A resting contact (approach below [`RESTING_SPEED`]): restitution 0.
    Resting,
    /// A collision with `e_bb`.
    Bounce,
}

/// Ball-ball collision (App. C): with `n` the unit vector from ball 1 to ball 2 and
/// `v_D = v_D2 - v_D1` the relative velocity of the contact points
/// (`v_Di = v_Ci + omega_i x r_CiD`, `r_C1D = r_B n = -r_C2D`), ball 1 receives
///
/// `p_n = (1 + e_bb)/2 m v_Dn`, `p_t = |p_n| lambda_bb v_Dt/|v_Dt|`,
/// `v_C1' = v_C1 + (p_n + p_t)/m`, `omega_C1' = omega_C1 + (r_C1D x p_t)/Theta`,
///
/// ball 2 the opposite impulse. Two guards keep it physical (the thesis states neither):
/// `|p_t|` is capped at `m |v_Dt| / 7`, the impulse that stops the tangential slip (beyond
/// it Coulomb friction would reverse the slip and add energy); the vertical part of `p_t`
/// changes only the spins (the cloth holds the balls on the table). Below [`RESTING_SPEED`]
/// the restitution is 0 (see there).
///
/// With [`BallBallFriction::Alciatore`] (pooltool's law) the friction impulse is instead
/// `m mu e |v_Dn|` (zero in a resting contact, as its separation speed is), `mu = a + b
/// exp(-c |v_Dt|)`, with the same cap.
pub(crate) fn ball_ball(b1: &mut Ball, b2: &mut Ball, p: &ThesisParams, friction: &BallBallFriction, m: f64, r: f64) -> Contact {
    let theta = 0.4 * m * r * r;
    let d = [b2.pos[0] - b1.pos[0], b2.pos[1] - b1.pos[1]];
    let len = d[0].hypot(d[1]);
    let n = [d[0] / len, d[1] / len, 0.0];
    let r1 = [r * n[0], r * n[1], 0.0];
    let r2 = [-r1[0], -r1[1], 0.0];
    let w1c = cross(b1.spin, r1);
    let w2c = cross(b2.spin, r2);
    let vd = [b2.vel[0] + w2c[0] - b1.vel[0] - w1c[0], b2.vel[1] + w2c[1] - b1.vel[1] - w1c[1], w2c[2] - w1c[2]];
    let vn = dot3(vd, n);
    if vn >= 0.0 {
        return Contact::Separating;
    }
    let (kind, e) = if -vn < RESTING_SPEED { (Contact::Resting, 0.0) } else { (Contact::Bounce, p.e_bb) };
    let pn_mag = 0.5 * (1.0 + e) * m * vn; // along n, negative: pushes ball 1 back
    let vt = [vd[0] - vn * n[0], vd[1] - vn * n[1], vd[2]];
    let vt_len = dot3(vt, vt).sqrt();
    let pt = if vt_len > 1e-12 {
        let slide = match *friction {
            BallBallFriction::Thesis => pn_mag.abs() * p.lambda_bb,
            BallBallFriction::Alciatore { a, b, c } => m * (a + b * (-c * vt_len).exp()) * e * vn.abs(),
        };
        let mag = slide.min(m * vt_len / 7.0);
        [mag * vt[0] / vt_len, mag * vt[1] / vt_len, mag * vt[2] / vt_len]
    } else {
        [0.0; 3]
    };
    let imp = [pn_mag * n[0] + pt[0], pn_mag * n[1] + pt[1]];
    b1.vel = [b1.vel[0] + imp[0] / m, b1.vel[1] + imp[1] / m];
    b2.vel = [b2.vel[0] - imp[0] / m, b2.vel[1] - imp[1] / m];
    let l1 = cross(r1, pt);
    // Ball 2: r_C2D x (-p_t) = (-r_B n) x (-p_t) = r_C1D x p_t.
    for (b, l) in [(b1, l1), (b2, l1)] {
        b.spin = [b.spin[0] + l[0] / theta, b.spin[1] + l[1] / theta, b.spin[2] + l[2] / theta];
        b.motion = BallMotion::Sliding;
    }
    kind
}

/// Moves two balls apart along their centre line (each by half) until their centres are at
/// least `2 r + gap` apart; balls farther apart stay where they are.
pub(crate) fn separate(b1: &mut Ball, b2: &mut Ball, r: f64, gap: f64) {
    let d = [b2.pos[0] - b1.pos[0], b2.pos[1] - b1.pos[1]];
    let len = d[0].hypot(d[1]);
    let short = 2.0 * r + gap - len;
    if short <= 0.0 || len == 0.0 {
        return;
    }
    let k = 0.5 * short / len;
    b1.pos = [b1.pos[0] - k * d[0], b1.pos[1] - k * d[1]];
    b2.pos = [b2.pos[0] + k * d[0], b2.pos[1] + k * d[1]];
}

/// Ball-cushion collision (App. C, simplified model of its ref. [112]), `n` the unit normal
/// from the cushion into the table:
///
/// `v_Cn' = -e_bc v_Cn`, `v_Ct' = v_Ct`,
/// `v_C' = (v_Cn' + v_Ct')/|v_Cn' + v_Ct'| |v_C| delta_v`,
///
/// with the regression planes `e_bc(|v_C|, Delta)`, `delta_v(|v_C|, Delta)` (their speed
/// argument held at [`ThesisParams::cushion_fit_speed`] above it). We read the impact
/// angle `Delta` as the angle between the incoming velocity and the cushion normal in rad
/// (0 = head-on): with it the speed kept grows towards grazing hits, as it must. As the model
/// assumes, the ball rolls after the contact (omega_xy set to rolling); omega_z is kept (the
/// thesis gives the model for omega_n = 0 only; side spin does not bend the rebound here).
/// Guard: if the rolling ball would hold more energy than before (possible only for a ball
/// that slid into the cushion with little spin), its speed is cut to the energy before.
///
/// Returns the impact angle used.
pub(crate) fn cushion(b: &mut Ball, n: [f64; 2], p: &ThesisParams, m: f64, r: f64) -> f64 {
    let theta = 0.4 * m * r * r;
    let speed = b.vel[0].hypot(b.vel[1]);
    let vn = b.vel[0] * n[0] + b.vel[1] * n[1];
    if vn >= 0.0 || speed == 0.0 {
        return 0.0;
    }
    let delta = (-vn / speed).clamp(0.0, 1.0).acos();
    let v_fit = speed.min(p.cushion_fit_speed);
    let e = p.e_bc.eval(v_fit, delta);
    let dv = p.delta_v.eval(v_fit, delta);
    let vt = [b.vel[0] - vn * n[0], b.vel[1] - vn * n[1]];
    let dir = [vt[0] - e * vn * n[0], vt[1] - e * vn * n[1]];
    let dlen = dir[0].hypot(dir[1]);
    let dir = if dlen > 0.0 { [dir[0] / dlen, dir[1] / dlen] } else { n };
    let mut s_out = speed * dv;
    let e_before = 0.5 * m * speed * speed + 0.5 * theta * dot3(b.spin, b.spin);
    let e_spin = 0.5 * theta * b.spin[2] * b.spin[2];
    let e_after = 0.5 * m * s_out * s_out * 1.4 + e_spin;
    if e_after > e_before {
        s_out = ((e_before - e_spin).max(0.0) / (0.7 * m)).sqrt();
    }
    b.vel = [dir[0] * s_out, dir[1] * s_out];
    b.spin = [-b.vel[1] / r, b.vel[0] / r, b.spin[2]];
    b.motion = BallMotion::Rolling;
    delta
}

/// A rail contact (cushion nose or jaw point) with the inward unit normal `n`, by the law
/// `model` (a ball that is not approaching is left as it is).
pub(crate) fn rail(b: &mut Ball, n: [f64; 2], p: &ThesisParams, model: &CushionModel, m: f64, r: f64) {
    match *model {
        CushionModel::ThesisPlanes => {
            cushion(b, n, p, m, r);
        }
        CushionModel::Han2005 { height, restitution, friction } => han2005(b, n, height, restitution, friction, r),
    }
}

/// Ball-cushion collision of Han (2005), eqs. 14-23 ([`CushionModel::Han2005`]), `n` the
/// unit normal from the cushion into the table.
///
/// Frame of the contact: `x` = `-n` (into the cushion), `z` up, `y = z x x`. The cushion
/// nose touches the ball at `theta = asin(h / r_B - 1)` above its equator. With the ball's
/// velocity `v` (`v_x > 0`: approaching) and spin `w`, the contact point slips at (eq. 14)
///
/// `s_x = v_x sin(theta) + r_B w_y`, `s_y = -v_y + r_B (w_x sin(theta) - w_z cos(theta))`
///
/// (`v_z = 0` on the cloth) and approaches at `c = v_x cos(theta)`. The normal impulse that
/// gives the restitution is `P_n = (1 + e) m c` (eqs. 16-17, `1/m` the effective inverse
/// mass along the normal); the friction impulse is `mu P_n` along the slip or, if
/// `|s| / (7/(2m)) <= mu P_n`, the one that stops it, `s / (7/(2m))` (eqs. 18-20). Back in the
/// cushion frame (eqs. 21-22) and applied to the ball (eq. 23: centre in the plane only, the
/// vertical impulse acting on the spin through the moment arm `r_B`).
pub(crate) fn han2005(b: &mut Ball, n: [f64; 2], h: f64, e: f64, mu: f64, r: f64) {
    // x axis into the cushion, y = z cross x.
    let ex = [-n[0], -n[1]];
    let ey = [-ex[1], ex[0]];
    let vx = b.vel[0] * ex[0] + b.vel[1] * ex[1];
    if vx <= 0.0 {
        return;
    }
    let vy = b.vel[0] * ey[0] + b.vel[1] * ey[1];
    let wx = b.spin[0] * ex[0] + b.spin[1] * ex[1];
    let wy = b.spin[0] * ey[0] + b.spin[1] * ey[1];
    let wz = b.spin[2];
    let (st, ct) = (h / r - 1.0).asin().sin_cos();
    let sx = vx * st + r * wy;
    let sy = -vy - r * wz * ct + r * wx * st;
    // Impulses per unit mass (m cancels): normal P_n / m, friction (P_x, P_y) / m.
    let pn = (1.0 + e) * vx * ct;
    let slip = sx.hypot(sy);
    let (px, py) = if slip / 3.5 <= mu * pn { (sx / 3.5, sy / 3.5) } else { (mu * pn * sx / slip, mu * pn * sy / slip) };
    // Into the cushion frame (X into the cushion, Z up).
    let big_x = -px * st - pn * ct;
    let big_y = py;
    let big_z = px * ct - pn * st;
    let k = 2.5 / r; // r_B / (Theta / m)
    let (vx, vy) = (vx + big_x, vy + big_y);
    let (wx, wy, wz) = (wx - k * big_y * st, wy + k * (big_x * st - big_z * ct), wz + k * big_y * ct);
    b.vel = [vx * ex[0] + vy * ey[0], vx * ex[1] + vy * ey[1]];
    b.spin = [wx * ex[0] + wy * ey[0], wx * ex[1] + wy * ey[1], wz];
    b.motion = BallMotion::Sliding;
}

/// Kinetic energy of a ball (translation + rotation), J.
pub fn ball_energy(b: &Ball, m: f64, r: f64) -> f64 {
    if !b.on_table() {
        return 0.0;
    }
    let theta = 0.4 * m * r * r;
    0.5 * m * (b.vel[0] * b.vel[0] + b.vel[1] * b.vel[1]) + 0.5 * theta * dot3(b.spin, b.spin)
}
