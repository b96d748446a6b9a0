//! Independent references for the physics tests: the thesis' friction laws typed in again
//! from the thesis text (App. C, lines 9951-9991) and integrated by plain RK4, sharing no
//! code with the closed-form simulator.
#![allow(dead_code)]

pub const G: f64 = 9.81;
pub const R: f64 = 0.028575;
pub const M: f64 = 0.17;

/// Rolling coefficient lambda_ra + lambda_rr |v| (thesis line 9951-9957).
pub fn mu_roll(v: f64) -> f64 {
    if v <= 0.0473 { 0.0011 + 0.1350 * v } else { 0.0075 - 0.0004 * v }
}

/// Sliding coefficient lambda_sa + lambda_sr |v_Bt| (line 9973-9979, break at 0.0672 m/s).
pub fn mu_slide(u: f64) -> f64 {
    if u <= 0.0672 { 0.2014 + 0.4763 * u } else { 0.2322 + 0.0180 * u }
}

/// Cushion restitution plane e_bc (line 9989), Delta from the normal in rad.
pub fn e_bc(v: f64, delta: f64) -> f64 {
    0.9331 - 0.0278 * v.min(2.5) - 0.1051 * delta
}

/// Cushion speed factor delta_v (line 9991).
pub fn delta_v(v: f64, delta: f64) -> f64 {
    (0.7366 - 0.1094 * v.min(2.5) + 0.1698 * delta).min(1.0)
}

/// A single ball on the cloth: x, y, vx, vy, wx, wy (no omega_z: it does not couple).
#[derive(Clone, Copy, Debug)]
pub struct RefBall {
    pub x: f64,
    pub y: f64,
    pub vx: f64,
    pub vy: f64,
    pub wx: f64,
    pub wy: f64,
}

fn slide_rhs(b: &RefBall) -> [f64; 6] {
    let theta = 0.4 * M * R * R;
    let (ux, uy) = (b.vx - R * b.wy, b.vy + R * b.wx);
    let u = ux.hypot(uy);
    let f = -M * G * mu_slide(u);
    let (fx, fy) = (f * ux / u, f * uy / u);
    // torque = r_CB x f with r_CB = (0, 0, -R): (R fy, -R fx, 0)
    [b.vx, b.vy, fx / M, fy / M, R * fy / theta, -R * fx / theta]
}

fn add(b: &RefBall, k: &[f64; 6], h: f64) -> RefBall {
    RefBall { x: b.x + h * k[0], y: b.y + h * k[1], vx: b.vx + h * k[2], vy: b.vy + h * k[3], wx: b.wx + h * k[4], wy: b.wy + h * k[5] }
}

fn rk4_step(b: &RefBall, h: f64) -> RefBall {
    let k1 = slide_rhs(b);
    let k2 = slide_rhs(&add(b, &k1, h / 2.0));
    let k3 = slide_rhs(&add(b, &k2, h / 2.0));
    let k4 = slide_rhs(&add(b, &k3, h));
    let k: [f64; 6] = std::array::from_fn(|i| (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0);
    add(b, &k, h)
}

fn slip(b: &RefBall) -> (f64, f64) {
    (b.vx - R * b.wy, b.vy + R * b.wx)
}

/// RK4 through the sliding phase, until the slip is below 1e-7 m/s (the step halves
/// near the end); returns the ball and the elapsed time.
pub fn slide_until_rolling(mut b: RefBall, mut h: f64) -> (RefBall, f64) {
    let mut t = 0.0;
    loop {
        let (ux, uy) = slip(&b);
        if ux.hypot(uy) < 1e-7 || h < 1e-14 {
            return (b, t);
        }
        let next = rk4_step(&b, h);
        let (nx, ny) = slip(&next);
        // The slip shrinks at 7/2 g mu >= 6.9 m/s^2: a step that reverses it, or (RK4 stages
        // straddling zero slip) shrinks it much less, is too long.
        let shrink = ux.hypot(uy) - nx.hypot(ny);
        if ux * nx + uy * ny <= 0.0 || shrink < 0.5 * 3.5 * G * 0.2 * h {
            h /= 2.0;
            continue;
        }
        b = next;
        t += h;
    }
}

/// RK4 of rolling speed and path length, `dv/dt = -g mu_roll(v)`, for `duration` s (or until
/// rest when `duration` is infinite). Returns (speed, path length, elapsed time).
pub fn roll(v0: f64, duration: f64, h: f64) -> (f64, f64, f64) {
    let (mut v, mut s, mut t) = (v0, 0.0, 0.0);
    let a = |v: f64| -G * mu_roll(v.max(0.0));
    while t < duration {
        let step = h.min(duration - t);
        let k1 = a(v);
        let k2 = a(v + 0.5 * step * k1);
        let k3 = a(v + 0.5 * step * k2);
        let k4 = a(v + step * k3);
        let dv = step / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if v + dv <= 0.0 {
            // Rest inside this step: finish with the local constant deceleration.
            let dec = -a(v);
            let tr = v / dec;
            s += v * tr - 0.5 * dec * tr * tr;
            return (0.0, s, t + tr);
        }
        s += step * (v + v + dv) / 2.0; // trapezoid: O(h^2), ~1e-10 m at h = 1e-5 s
        v += dv;
        t += step;
    }
    (v, s, t)
}
