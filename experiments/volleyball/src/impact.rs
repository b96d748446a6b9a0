//! The impact model of thesis App. A: where to hit the puck, and with which plate angle and
//! velocity, so that it flies over the net into the far field.
//!
//! * (A.1) the puck's free flight on the tilted table, `x = x0 + vx t`,
//!   `y = y0 + vy t - g t^2 / 2` ([`Parabola`]);
//! * the hit point is where that flight crosses the circle `|p - c| = rc` around the arm's base
//!   ([`Parabola::circle_crossing`]);
//! * the outgoing flight passes two waypoints `(x1, y1)` (above the net) and `(x2, y2)` (in the
//!   far field): four equations for `t1, t2, v'x, v'y` ([`outgoing_velocity`], closed form);
//! * (A.2) the hit, in the plate frame (normal `n`, tangent `t`): the normal relative velocity
//!   is reversed with restitution `eps`, `v'_n - w_n = -eps (v_n - w_n)`; the tangential
//!   impulse removes the relative tangential velocity (`v'_par = -omega x r` with the incoming
//!   spin `omega = 0`: the thrower launches without spin). [`ImpactModel::plate_state`].
//!
//! Reading of (A.2), which leaves one degree of freedom open (three unknowns `vxh, vyh, Phi_h`
//! for the two components of `v'`): we fix the plate's tangential velocity to zero (the plate
//! moves along its normal at the hit). With `stick = kappa`, the fraction of the relative
//! tangential velocity the hit removes (`kappa = 1` is the thesis' model; a rolling disc that
//! sticks gives `1/3`), `v'_t = (1 - kappa) v_t`, so `n` is parallel to `v' - (1 - kappa) v` and
//! `w_n = (v'.n + eps v.n) / (1 + eps)`: the numerical solve the thesis mentions becomes closed
//! form. The plate's angle is returned as `psi`, the direction of `n`; the thesis' `Phi_h` (the
//! direction of the tangent in `P_par = [cos Phi sin Phi]^T [cos Phi sin Phi]`) is `psi - pi/2`.

use crate::error::NoHit;

/// A puck flight (A.1) from the state `(x0, y0, vx, vy)` at time `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parabola {
    pub t0: f64,
    pub p0: [f64; 2],
    pub v0: [f64; 2],
    /// In-plane gravity (m/s^2, along -y).
    pub g: f64,
}

impl Parabola {
    pub fn position(&self, t: f64) -> [f64; 2] {
        let s = t - self.t0;
        [self.p0[0] + self.v0[0] * s, self.p0[1] + self.v0[1] * s - 0.5 * self.g * s * s]
    }

    pub fn velocity(&self, t: f64) -> [f64; 2] {
        [self.v0[0], self.v0[1] - self.g * (t - self.t0)]
    }

    /// The earliest time in `[from, to]` at which the flight crosses the circle
    /// `|p - center| = rc` at a point that `accept`s, found by a scan in `step` s and 50
    /// bisections (`|p(t) - c|^2 - rc^2` is a quartic in `t`: at most four crossings).
    pub fn circle_crossing(
        &self,
        center: [f64; 2],
        rc: f64,
        from: f64,
        to: f64,
        step: f64,
        accept: impl Fn([f64; 2]) -> bool,
    ) -> Option<f64> {
        let f = |t: f64| {
            let p = self.position(t);
            (p[0] - center[0]).powi(2) + (p[1] - center[1]).powi(2) - rc * rc
        };
        let n = ((to - from) / step).ceil().max(1.0) as usize;
        let (mut ta, mut fa) = (from, f(from));
        for k in 1..=n {
            let tb = (from + k as f64 * step).min(to);
            let fb = f(tb);
            if fa == 0.0 || fa * fb < 0.0 {
                let (mut lo, mut hi, flo) = (ta, tb, fa);
                for _ in 0..50 {
                    let mid = 0.5 * (lo + hi);
                    if (f(mid) < 0.0) == (flo < 0.0) { lo = mid } else { hi = mid }
                }
                let t = 0.5 * (lo + hi);
                if accept(self.position(t)) {
                    return Some(t);
                }
            }
            (ta, fa) = (tb, fb);
        }
        None
    }
}

impl Parabola {
    /// The earliest time in `[from, to]` (scanned every `step`) at which the position lies in
    /// the annulus `r_lo <= |p - center| <= r_hi` and is accepted by `accept`.
    #[allow(clippy::too_many_arguments)]
    pub fn first_inside(
        &self,
        center: [f64; 2],
        r_lo: f64,
        r_hi: f64,
        from: f64,
        to: f64,
        step: f64,
        accept: impl Fn([f64; 2]) -> bool,
    ) -> Option<f64> {
        let n = ((to - from) / step).ceil().max(0.0) as usize;
        (0..=n).map(|k| (from + k as f64 * step).min(to)).find(|&t| {
            let p = self.position(t);
            let r = (p[0] - center[0]).hypot(p[1] - center[1]);
            r >= r_lo && r <= r_hi && accept(p)
        })
    }
}

/// The launch velocity from `hit` whose flight passes `w1` and then `w2` (both on the same
/// side in x), with `t1`, `t2` the passing times: `x_i = xh + v'x t_i`,
/// `y_i = yh + v'y t_i - g t_i^2 / 2`. With `a_i = x_i - xh`, `b_i = y_i - yh`, `u = 1 / v'x`:
/// `b_i = c a_i - k a_i^2`, `c = v'y u`, `k = g u^2 / 2`, linear in `(c, k)`.
pub fn outgoing_velocity(hit: [f64; 2], w1: [f64; 2], w2: [f64; 2], g: f64) -> Result<([f64; 2], f64, f64), NoHit> {
    let none = NoHit::NoOutgoingParabola { x: hit[0], y: hit[1] };
    let (a1, a2) = (w1[0] - hit[0], w2[0] - hit[0]);
    let (b1, b2) = (w1[1] - hit[1], w2[1] - hit[1]);
    let det = a1 * a2 * (a1 - a2); // det [[a1, -a1^2], [a2, -a2^2]] = -a1 a2^2 + a2 a1^2
    if a1 * a2 <= 0.0 || det.abs() < 1e-12 || !(g > 0.0) {
        return Err(none);
    }
    let c = (-b1 * a2 * a2 + b2 * a1 * a1) / det;
    let k = (a1 * b2 - a2 * b1) / det;
    if !(k > 0.0) || !c.is_finite() {
        return Err(none);
    }
    let u = a1.signum() * (2.0 * k / g).sqrt();
    Ok(([1.0 / u, c / u], a1 * u, a2 * u))
}

/// Restitution and tangential stick of the plate-puck hit (A.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactModel {
    /// Normal restitution `eps` in `[0, 1]`.
    pub restitution: f64,
    /// Fraction `kappa` of the relative tangential velocity removed by the hit, `[0, 1]`.
    pub stick: f64,
}

/// The plate's state at the hit: normal direction `psi` and velocity `w` (along the normal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateHit {
    pub psi: f64,
    pub normal: [f64; 2],
    pub w: [f64; 2],
}

impl ImpactModel {
    /// Plate normal and velocity turning the incoming puck velocity `v_in` into `v_out`.
    pub fn plate_state(&self, v_in: [f64; 2], v_out: [f64; 2]) -> Result<PlateHit, NoHit> {
        let keep = 1.0 - self.stick;
        let d = [v_out[0] - keep * v_in[0], v_out[1] - keep * v_in[1]];
        let norm = d[0].hypot(d[1]);
        if !(norm > 1e-9) {
            return Err(NoHit::NoApproach { relative_normal: 0.0 });
        }
        let mut n = [d[0] / norm, d[1] / norm];
        if n[0] * v_out[0] + n[1] * v_out[1] < 0.0 {
            n = [-n[0], -n[1]];
        }
        let (vn_out, vn_in) = (n[0] * v_out[0] + n[1] * v_out[1], n[0] * v_in[0] + n[1] * v_in[1]);
        let eps = self.restitution;
        let wn = (vn_out + eps * vn_in) / (1.0 + eps);
        // the puck must approach the plate: relative normal velocity (v - w).n < 0
        if vn_in - wn >= 0.0 {
            return Err(NoHit::NoApproach { relative_normal: vn_in - wn });
        }
        Ok(PlateHit { psi: n[1].atan2(n[0]), normal: n, w: [wn * n[0], wn * n[1]] })
    }

    /// The outgoing velocity the model predicts for plate state `hit` (the forward map, for
    /// tests and reports).
    pub fn outgoing(&self, v_in: [f64; 2], hit: &PlateHit) -> [f64; 2] {
        let n = hit.normal;
        let t = [-n[1], n[0]];
        let wn = hit.w[0] * n[0] + hit.w[1] * n[1];
        let wt = hit.w[0] * t[0] + hit.w[1] * t[1];
        let (vn, vt) = (v_in[0] * n[0] + v_in[1] * n[1], v_in[0] * t[0] + v_in[1] * t[1]);
        let vn_out = wn - self.restitution * (vn - wn);
        let vt_out = wt + (1.0 - self.stick) * (vt - wt);
        [vn_out * n[0] + vt_out * t[0], vn_out * n[1] + vt_out * t[1]]
    }
}
