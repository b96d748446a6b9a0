//! The PL field of one reference trajectory (thesis Sec. 3.7).
//!
//! For segment `tau_i = [p_i, p_{i+1}]` with direction `a_{1,i} = (p_{i+1} - p_i) / |..|`,
//! mid point `p_{m,i} = (p_i + p_{i+1}) / 2` and strength `kappa_i > 0`:
//!
//! - parallel system (3.26): `A_par,i = 0`, `b_par,i = (p_{i+1} - p_i) / (t_{i+1} - t_i)`;
//! - orthogonal system (3.27): the solution of `xdot(p_m) = 0`, `xdot(p_m + a_1) = 0`,
//!   `xdot(p_m + a_q) = -kappa a_q (q >= 2)` is, in closed form,
//!   `A_perp,i = -kappa_i (I - a_1 a_1^T)`, `b_perp,i = kappa_i (I - a_1 a_1^T) p_{m,i}`,
//!   so `v_perp,i(x) = -kappa_i (I - a_1 a_1^T)(x - p_{m,i})` and `|v_perp,i| = kappa_i d_{m,i}`
//!   (3.28). The eigenvalues are `0` along `a_1` and `-kappa_i` across, as (3.27) demands
//!   (tested against a direct solve of the equation system).
//! - blending (3.7 in the thesis' numbering of the interpolation): with the relative
//!   projection length `r_i = (x - p_i) . a_{1,i} / |p_{i+1} - p_i|`, `r'_i = |r_i - 0.5|`,
//!   `w_i = r'_{i+1} / (r'_i + r'_{i+1})` and `xdot = w_i v_i(x) + (1 - w_i) v_{i+1}(x)`:
//!   `w_i = 1` on the mid hyperplane `h_i`, `0` on `h_{i+1}`.
//!
//! Readings we had to choose (the text leaves them open):
//! - **Which pair blends at `x`.** The segment `j` nearest to `x` (Euclidean distance to the
//!   closed segment) picks the pair: `(j - 1, j)` if `r_j < 0.5`, else `(j, j + 1)`. Before
//!   the first mid plane only segment 0 acts.
//! - **End point.** Point convergence uses a point attractor `xdot = lambda (p_n - x)` with
//!   all eigenvalues `-lambda` and `xdot(p_n) = 0` (as the proof requires). It takes the role
//!   of "segment n" in the blending: `r'_att = 1 - r_last`, so the last segment's system fades
//!   out between its mid plane and the plane through `p_n`; beyond that plane only the
//!   attractor acts. `lambda = 2 |b_par,last| / |p_n - p_{n-1}|`, so the attractor's speed at
//!   the last mid point equals the last segment's parallel speed.

use super::error::{PlError, Result, check_finite, check_len};

/// A continuous vector field around a discrete reference trajectory.
///
/// All geometry is precomputed per segment; [`PlField::velocity`] allocates nothing.
#[derive(Debug, Clone)]
pub struct PlField {
    m: usize,
    /// Sampling points `(n, m)`, row-major.
    points: Vec<f64>,
    /// Sampling times `(n)`.
    times: Vec<f64>,
    /// Strengths `kappa_i` `(n - 1)`.
    kappa: Vec<f64>,
    /// Unit directions `a_{1,i}` `(n - 1, m)`.
    dir: Vec<f64>,
    /// Segment lengths `|p_{i+1} - p_i|` `(n - 1)`.
    len: Vec<f64>,
    /// Parallel speeds `|b_par,i|` `(n - 1)`.
    speed: Vec<f64>,
    /// Gain of the end-point attractor.
    lambda_end: f64,
}

/// What one evaluation of the field found at `x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Eval {
    /// First segment `i` of the blended pair.
    pub segment: usize,
    /// Weight `w_i` of segment `i`; `1 - w_i` goes to segment `i + 1` (or the end attractor).
    pub weight: f64,
    /// `d_{m,i}`: distance of `x` to the line through `p_i, p_{i+1}`.
    pub offset: f64,
    /// Whether the second member of the pair is the end-point attractor.
    pub toward_end: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl PlField {
    /// Builds the field for points `(n, m)` (row-major), strictly increasing `times` `(n)`
    /// and strengths `kappa` `(n - 1)`, one per segment.
    ///
    /// Errors: fewer than 2 points, wrong lengths, non-finite values, zero-length segments,
    /// non-increasing times, `kappa_i <= 0`, and segments meeting at `gamma_i >= 90 deg`
    /// (3.29).
    pub fn new(points: &[f64], times: &[f64], kappa: &[f64], m: usize) -> Result<Self> {
        if m == 0 {
            return Err(PlError::ZeroDimension);
        }
        if !points.len().is_multiple_of(m) {
            return Err(PlError::Length { what: "points", expected: (points.len() / m) * m, got: points.len() });
        }
        let n = points.len() / m;
        if n < 2 {
            return Err(PlError::TooFewPoints(n));
        }
        let mut f = PlField {
            m,
            points: vec![0.0; n * m],
            times: vec![0.0; n],
            kappa: vec![0.0; n - 1],
            dir: vec![0.0; (n - 1) * m],
            len: vec![0.0; n - 1],
            speed: vec![0.0; n - 1],
            lambda_end: 0.0,
        };
        f.set_kappa(kappa)?;
        f.set_trajectory(points, times)?;
        Ok(f)
    }

    /// Replaces the sampling points and times (same `n`) and recomputes the geometry in
    /// place: no allocation. On error the field is unchanged.
    pub fn set_trajectory(&mut self, points: &[f64], times: &[f64]) -> Result<()> {
        let (m, n) = (self.m, self.times.len());
        check_len("points", points.len(), n * m)?;
        check_len("times", times.len(), n)?;
        check_finite("points", points)?;
        check_finite("times", times)?;
        for i in 1..n {
            if times[i] <= times[i - 1] {
                return Err(PlError::NonIncreasingTime { index: i, t0: times[i - 1], t1: times[i] });
            }
        }
        let seg = |i: usize| -> f64 { (0..m).map(|d| (points[(i + 1) * m + d] - points[i * m + d]).powi(2)).sum::<f64>().sqrt() };
        for i in 0..n - 1 {
            if seg(i) <= 1e-12 {
                return Err(PlError::DegenerateSegment { index: i });
            }
        }
        for i in 0..n.saturating_sub(2) {
            let c: f64 = (0..m)
                .map(|d| (points[(i + 1) * m + d] - points[i * m + d]) * (points[(i + 2) * m + d] - points[(i + 1) * m + d]))
                .sum::<f64>()
                / (seg(i) * seg(i + 1));
            if c <= 1e-9 {
                return Err(PlError::SharpTurn { index: i, degrees: c.clamp(-1.0, 1.0).acos().to_degrees() });
            }
        }
        self.points.copy_from_slice(points);
        self.times.copy_from_slice(times);
        for i in 0..n - 1 {
            let l = seg(i);
            self.len[i] = l;
            self.speed[i] = l / (times[i + 1] - times[i]);
            for d in 0..m {
                self.dir[i * m + d] = (points[(i + 1) * m + d] - points[i * m + d]) / l;
            }
        }
        self.lambda_end = 2.0 * self.speed[n - 2] / self.len[n - 2];
        Ok(())
    }

    /// Replaces the strengths `kappa` `(n - 1)` in place.
    pub fn set_kappa(&mut self, kappa: &[f64]) -> Result<()> {
        check_len("kappa", kappa.len(), self.kappa.len())?;
        if let Some(index) = kappa.iter().position(|k| !(k.is_finite() && *k > 0.0)) {
            return Err(PlError::Strength { index, value: kappa[index] });
        }
        self.kappa.copy_from_slice(kappa);
        Ok(())
    }

    pub fn dim(&self) -> usize {
        self.m
    }
    /// Number of sampling points `n`.
    pub fn len(&self) -> usize {
        self.times.len()
    }
    /// Always false: a field has at least 2 points.
    pub fn is_empty(&self) -> bool {
        false
    }
    pub fn segments(&self) -> usize {
        self.times.len() - 1
    }
    pub fn points(&self) -> &[f64] {
        &self.points
    }
    pub fn times(&self) -> &[f64] {
        &self.times
    }
    pub fn kappa(&self) -> &[f64] {
        &self.kappa
    }
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.m..(i + 1) * self.m]
    }
    /// Unit direction `a_{1,i}` of segment `i`.
    pub fn direction(&self, i: usize) -> &[f64] {
        &self.dir[i * self.m..(i + 1) * self.m]
    }
    /// `|p_{i+1} - p_i|`.
    pub fn segment_length(&self, i: usize) -> f64 {
        self.len[i]
    }
    /// `|v_par,i|`, the parallel speed of segment `i` (3.26).
    pub fn parallel_speed(&self, i: usize) -> f64 {
        self.speed[i]
    }
    /// Gain `lambda` of the end-point attractor.
    pub fn end_gain(&self) -> f64 {
        self.lambda_end
    }
    /// The end point `p_n`.
    pub fn end(&self) -> &[f64] {
        self.point(self.len() - 1)
    }

    /// Mid point coordinate `d` of segment `i`.
    fn mid(&self, i: usize, d: usize) -> f64 {
        0.5 * (self.points[i * self.m + d] + self.points[(i + 1) * self.m + d])
    }

    /// Intersection angle `gamma_i` between segments `i` and `i + 1` (3.29), in radians.
    pub fn gamma(&self, i: usize) -> f64 {
        dot(self.direction(i), self.direction(i + 1)).clamp(-1.0, 1.0).acos()
    }

    /// Relative projection length `r_i` of `x` on segment `i`.
    pub fn relative_position(&self, i: usize, x: &[f64]) -> f64 {
        let p = self.point(i);
        (0..self.m).map(|d| (x[d] - p[d]) * self.dir[i * self.m + d]).sum::<f64>() / self.len[i]
    }

    /// `d_{m,i}`: the distance of `x` to the line through `p_i, p_{i+1}`.
    pub fn line_distance(&self, i: usize, x: &[f64]) -> f64 {
        let (m, p) = (self.m, self.point(i));
        let along: f64 = (0..m).map(|d| (x[d] - p[d]) * self.dir[i * m + d]).sum();
        (0..m).map(|d| (x[d] - p[d] - along * self.dir[i * m + d]).powi(2)).sum::<f64>().sqrt()
    }

    /// The segment nearest to `x` (distance to the closed segment).
    pub fn nearest_segment(&self, x: &[f64]) -> usize {
        self.nearest_in(x, 0, self.segments())
    }

    /// The nearest segment among `lo..hi`.
    fn nearest_in(&self, x: &[f64], lo: usize, hi: usize) -> usize {
        let m = self.m;
        let (mut best, mut best_d2) = (lo, f64::INFINITY);
        for i in lo..hi {
            let p = &self.points[i * m..(i + 1) * m];
            let a = &self.dir[i * m..(i + 1) * m];
            let s = dot_diff(x, p, a).clamp(0.0, self.len[i]);
            let mut d2 = 0.0;
            for d in 0..m {
                let e = x[d] - p[d] - s * a[d];
                d2 += e * e;
            }
            if d2 < best_d2 {
                (best, best_d2) = (i, d2);
            }
        }
        best
    }

    /// The nearest segment, searched first in `hint - 3 ..= hint + 3`; if the best one there
    /// lies on the window's edge (and the edge is not the trajectory's end), over all
    /// segments. Equal to [`PlField::nearest_segment`] whenever the distance to the segments
    /// has no second local minimum outside the window.
    pub fn nearest_segment_near(&self, x: &[f64], hint: usize) -> usize {
        const W: usize = 3;
        let n = self.segments();
        let (lo, hi) = (hint.min(n - 1).saturating_sub(W), (hint + W + 1).min(n));
        let j = self.nearest_in(x, lo, hi);
        if (j == lo && lo > 0) || (j + 1 == hi && hi < n) {
            return self.nearest_segment(x);
        }
        j
    }

    /// Adds `w * (v_par,i + v_perp,i)(x)` to `out`; returns `d_{m,i}`.
    fn add_segment(&self, i: usize, w: f64, x: &[f64], out: &mut [f64]) -> f64 {
        let m = self.m;
        let a = &self.dir[i * m..(i + 1) * m];
        let along: f64 = (0..m).map(|d| (x[d] - self.mid(i, d)) * a[d]).sum();
        let (k, v) = (self.kappa[i], self.speed[i]);
        let mut d2 = 0.0;
        for d in 0..m {
            let perp = x[d] - self.mid(i, d) - along * a[d];
            d2 += perp * perp;
            out[d] += w * (v * a[d] - k * perp);
        }
        d2.sqrt()
    }

    /// Which pair blends at `x` and with which weight (see the module doc).
    fn pair(&self, x: &[f64], j: usize) -> (usize, f64, bool) {
        let rj = self.relative_position(j, x);
        if rj < 0.5 && j == 0 {
            return (0, 1.0, false);
        }
        let i = if rj < 0.5 { j - 1 } else { j };
        let ri = self.relative_position(i, x);
        let ri_p = (ri - 0.5).abs();
        if i + 1 == self.segments() {
            if ri >= 1.0 {
                return (i, 0.0, true);
            }
            let ra_p = 1.0 - ri;
            let s = ri_p + ra_p;
            return (i, if s > 0.0 { ra_p / s } else { 0.5 }, true);
        }
        let rk_p = (self.relative_position(i + 1, x) - 0.5).abs();
        let s = ri_p + rk_p;
        (i, if s > 0.0 { rk_p / s } else { 0.5 }, false)
    }

    /// `xdot(x)` into `out` `(m)`. Allocation free.
    ///
    /// Errors: wrong lengths, non-finite `x`.
    pub fn velocity(&self, x: &[f64], out: &mut [f64]) -> Result<Eval> {
        check_len("x", x.len(), self.m)?;
        check_len("out", out.len(), self.m)?;
        check_finite("x", x)?;
        Ok(self.velocity_unchecked(x, out))
    }

    /// [`PlField::velocity`] without the input checks (`x`, `out` of length `m`, finite).
    pub fn velocity_unchecked(&self, x: &[f64], out: &mut [f64]) -> Eval {
        self.blend(x, self.nearest_segment(x), out)
    }

    /// [`PlField::velocity_unchecked`] with the nearest-segment search started at `hint`
    /// (the previous evaluation's segment, see [`PlField::nearest_segment_near`]): constant
    /// work per evaluation in a control loop instead of a scan over all segments.
    pub fn velocity_near(&self, x: &[f64], hint: usize, out: &mut [f64]) -> Eval {
        self.blend(x, self.nearest_segment_near(x, hint), out)
    }

    fn blend(&self, x: &[f64], nearest: usize, out: &mut [f64]) -> Eval {
        out.fill(0.0);
        let (i, w, toward_end) = self.pair(x, nearest);
        let offset = if w > 0.0 { self.add_segment(i, w, x, out) } else { self.line_distance(i, x) };
        if w < 1.0 {
            if toward_end {
                let e = self.end();
                for d in 0..self.m {
                    out[d] += (1.0 - w) * self.lambda_end * (e[d] - x[d]);
                }
            } else {
                self.add_segment(i + 1, 1.0 - w, x, out);
            }
        }
        Eval { segment: i, weight: w, offset, toward_end }
    }

    /// Whether `x` lies in the convergence region of Theorem 4 (3.30):
    /// `|v_par,i| cos(gamma_i) > d_{m,i} kappa_i sin(gamma_i)` for the pair blending at `x`.
    /// Beyond the last mid plane (the end attractor's pair) the condition holds (`gamma = 0`).
    pub fn in_convergence_region(&self, x: &[f64]) -> Result<bool> {
        check_len("x", x.len(), self.m)?;
        check_finite("x", x)?;
        let (i, _, toward_end) = self.pair(x, self.nearest_segment(x));
        if toward_end {
            return Ok(true);
        }
        Ok(self.line_distance(i, x) < self.admissible_offset(i))
    }

    /// The largest `d_{m,i}` that (3.30) admits at the transition from segment `i` to
    /// `i + 1`: `|v_par,i| cos(gamma_i) / (kappa_i sin(gamma_i))`; infinite for collinear
    /// segments and for the last segment.
    pub fn admissible_offset(&self, i: usize) -> f64 {
        if i + 1 >= self.segments() {
            return f64::INFINITY;
        }
        let g = self.gamma(i);
        if g.sin() <= 1e-12 {
            return f64::INFINITY;
        }
        self.speed[i] * g.cos() / (self.kappa[i] * g.sin())
    }

    /// Traces the integral curve from `x0` with classical RK4 (step `dt`) for `steps` steps;
    /// returns the `(steps + 1, m)` states. For tests, plots and studies (it allocates).
    pub fn integral_curve(&self, x0: &[f64], dt: f64, steps: usize) -> Result<Vec<f64>> {
        check_len("x0", x0.len(), self.m)?;
        check_finite("x0", x0)?;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlError::Parameter { what: "dt", value: dt, reason: "must be finite and > 0" });
        }
        let m = self.m;
        let mut out = Vec::with_capacity((steps + 1) * m);
        out.extend_from_slice(x0);
        let (mut x, mut y) = (x0.to_vec(), vec![0.0; m]);
        let (mut k1, mut k2, mut k3, mut k4) = (vec![0.0; m], vec![0.0; m], vec![0.0; m], vec![0.0; m]);
        let shifted = |y: &mut [f64], x: &[f64], k: &[f64], h: f64| {
            for d in 0..m {
                y[d] = x[d] + h * k[d];
            }
        };
        for _ in 0..steps {
            self.velocity_unchecked(&x, &mut k1);
            shifted(&mut y, &x, &k1, 0.5 * dt);
            self.velocity_unchecked(&y, &mut k2);
            shifted(&mut y, &x, &k2, 0.5 * dt);
            self.velocity_unchecked(&y, &mut k3);
            shifted(&mut y, &x, &k3, dt);
            self.velocity_unchecked(&y, &mut k4);
            for d in 0..m {
                x[d] += dt / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]);
            }
            out.extend_from_slice(&x);
        }
        Ok(out)
    }
}

/// `(x - p) . a`.
fn dot_diff(x: &[f64], p: &[f64], a: &[f64]) -> f64 {
    x.iter().zip(p).zip(a).map(|((x, p), a)| (x - p) * a).sum()
}
