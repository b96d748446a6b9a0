//! The spline form of the LTE deformation (thesis Theorem 1, Sec. 2.6.2): for the
//! acceleration operator `L2` with high-weighted constraints, the LTE deformation `d(t)` of the
//! reference tends to the minimiser of `int |d''(t)|^2 dt` through the constraints, a cubic
//! spline. Here the constraints are position *and* velocity at the clamped knots (the start
//! state, the hit state, the rest state at the end) and positions at the free knots (the pins
//! the collision avoidance moves); the minimiser is the C2 cubic spline through all knot
//! values with the given slopes at clamped knots: on each run between clamped knots the
//! slopes `m_k` of the free knots solve the tridiagonal C2 system
//!
//! ```text
//! m_{k-1} / h_{k-1} + 2 (1/h_{k-1} + 1/h_k) m_k + m_{k+1} / h_k = 3 (D_{k-1} / h_{k-1} + D_k / h_k),
//! D_k = (y_{k+1} - y_k) / h_k,   h_k = t_{k+1} - t_k,
//! ```
//!
//! solved by the Thomas algorithm in fixed-size storage (no allocation). A clamped knot may
//! carry different slopes on its two sides (the hit: the time map's rate changes there, so the
//! same plate velocity is a different deformation velocity before and after). Each piece is a cubic
//! Bezier curve with control points `y_k, y_k + m_k h_k / 3, y_{k+1} - m_{k+1} h_k / 3, y_{k+1}`
//! (2.26)-(2.27), whose convex hull contains it. The discrete LTE solution converges to this
//! spline (checked against mimic-lte in `tests/volleyball_spline.rs`).

/// Dimensions of the deformation: `(x, y, psi)`.
pub const DIM: usize = 3;
/// Most knots a deformation may have.
pub const MAX_KNOTS: usize = 40;

/// A clamped cubic spline deformation `d(t)`, `DIM`-dimensional.
#[derive(Debug, Clone)]
pub struct Deformation {
    n: usize,
    t: [f64; MAX_KNOTS],
    y: [[f64; DIM]; MAX_KNOTS],
    m: [[f64; DIM]; MAX_KNOTS],
    /// Slope on the right side of a clamped knot (equal to `m` for free knots).
    mr: [[f64; DIM]; MAX_KNOTS],
    clamped: [bool; MAX_KNOTS],
    // Thomas scratch
    c: [f64; MAX_KNOTS],
    r: [[f64; DIM]; MAX_KNOTS],
}

impl Default for Deformation {
    fn default() -> Self {
        Deformation {
            n: 0,
            t: [0.0; MAX_KNOTS],
            y: [[0.0; DIM]; MAX_KNOTS],
            m: [[0.0; DIM]; MAX_KNOTS],
            mr: [[0.0; DIM]; MAX_KNOTS],
            clamped: [false; MAX_KNOTS],
            c: [0.0; MAX_KNOTS],
            r: [[0.0; DIM]; MAX_KNOTS],
        }
    }
}

impl Deformation {
    /// Removes every knot.
    pub fn clear(&mut self) {
        self.n = 0;
    }

    /// Appends a knot at `t` (strictly after the last one) with value `y`; `slope = Some(..)`
    /// clamps it. Returns false (and adds nothing) when full or not increasing in time.
    pub fn push(&mut self, t: f64, y: [f64; DIM], slope: Option<[f64; DIM]>) -> bool {
        self.push_split(t, y, slope.map(|s| (s, s)))
    }

    /// Like [`Deformation::push`], with a clamped knot's slopes `(left, right)` of its two sides.
    pub fn push_split(&mut self, t: f64, y: [f64; DIM], slopes: Option<([f64; DIM], [f64; DIM])>) -> bool {
        if self.n == MAX_KNOTS || (self.n > 0 && !(t > self.t[self.n - 1] + 1e-9)) {
            return false;
        }
        let k = self.n;
        self.t[k] = t;
        self.y[k] = y;
        self.clamped[k] = slopes.is_some();
        let (l, r) = slopes.unwrap_or(([0.0; DIM], [0.0; DIM]));
        self.m[k] = l;
        self.mr[k] = r;
        self.n += 1;
        true
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    pub fn knot_time(&self, k: usize) -> f64 {
        self.t[k]
    }

    pub fn knot_value(&self, k: usize) -> [f64; DIM] {
        self.y[k]
    }

    pub fn is_clamped(&self, k: usize) -> bool {
        self.clamped[k]
    }

    /// Moves the value of knot `k` by `delta` in the first two dimensions.
    pub fn shift_xy(&mut self, k: usize, delta: [f64; 2]) {
        self.y[k][0] += delta[0];
        self.y[k][1] += delta[1];
    }

    /// Solves the slopes of the free knots (the first and last knot must be clamped).
    pub fn solve(&mut self) {
        let mut a = 0;
        while a + 1 < self.n {
            let mut b = a + 1;
            while b < self.n - 1 && !self.clamped[b] {
                b += 1;
            }
            self.solve_run(a, b);
            a = b;
        }
    }

    /// Thomas algorithm on the free knots `a+1..b` between clamped knots `a` and `b`.
    fn solve_run(&mut self, a: usize, b: usize) {
        if b == a + 1 {
            return;
        }
        let h = |s: &Self, k: usize| s.t[k + 1] - s.t[k];
        for k in a + 1..b {
            let (hl, hr) = (h(self, k - 1), h(self, k));
            let (lo, diag, up) = (1.0 / hl, 2.0 * (1.0 / hl + 1.0 / hr), 1.0 / hr);
            let mut rhs = [0.0; DIM];
            for (d, r) in rhs.iter_mut().enumerate() {
                let dl = (self.y[k][d] - self.y[k - 1][d]) / hl;
                let dr = (self.y[k + 1][d] - self.y[k][d]) / hr;
                *r = 3.0 * (dl / hl + dr / hr);
                if k == a + 1 {
                    *r -= lo * self.mr[a][d];
                }
                if k == b - 1 {
                    *r -= up * self.m[b][d];
                }
            }
            // forward sweep
            if k == a + 1 {
                self.c[k] = up / diag;
                for d in 0..DIM {
                    self.r[k][d] = rhs[d] / diag;
                }
            } else {
                let den = diag - lo * self.c[k - 1];
                self.c[k] = up / den;
                for d in 0..DIM {
                    self.r[k][d] = (rhs[d] - lo * self.r[k - 1][d]) / den;
                }
            }
        }
        self.m[b - 1] = self.r[b - 1];
        for k in (a + 1..b - 1).rev() {
            for d in 0..DIM {
                self.m[k][d] = self.r[k][d] - self.c[k] * self.m[k + 1][d];
            }
        }
        for k in a + 1..b {
            self.mr[k] = self.m[k];
        }
    }

    /// The piece containing `t` (clamped to the first/last piece; at a knot, the piece on its
    /// left, matching [`crate::timemap::TimeMap::tau`] at the hit).
    pub fn piece(&self, t: f64) -> usize {
        let mut k = 0;
        while k + 2 < self.n && t > self.t[k + 1] {
            k += 1;
        }
        k
    }

    /// Value, first and second derivative at `t` (Hermite form of the piece; constant
    /// extension outside the knots, where the clamped end slopes are zero in this scenario).
    pub fn eval(&self, t: f64, p: &mut [f64; DIM], v: &mut [f64; DIM], a: &mut [f64; DIM]) {
        if self.n < 2 {
            *p = if self.n == 1 { self.y[0] } else { [0.0; DIM] };
            *v = [0.0; DIM];
            *a = [0.0; DIM];
            return;
        }
        let k = self.piece(t);
        let hk = self.t[k + 1] - self.t[k];
        let s = ((t - self.t[k]) / hk).clamp(0.0, 1.0);
        let (h00, h10, h01, h11) =
            (2.0 * s * s * s - 3.0 * s * s + 1.0, s * s * s - 2.0 * s * s + s, -2.0 * s * s * s + 3.0 * s * s, s * s * s - s * s);
        let (d00, d10, d01, d11) = (6.0 * s * s - 6.0 * s, 3.0 * s * s - 4.0 * s + 1.0, -6.0 * s * s + 6.0 * s, 3.0 * s * s - 2.0 * s);
        let (e00, e10, e01, e11) = (12.0 * s - 6.0, 6.0 * s - 4.0, -12.0 * s + 6.0, 6.0 * s - 2.0);
        let inside = (self.t[0]..=self.t[self.n - 1]).contains(&t);
        for d in 0..DIM {
            let (y0, y1, m0, m1) = (self.y[k][d], self.y[k + 1][d], self.mr[k][d], self.m[k + 1][d]);
            p[d] = h00 * y0 + h10 * hk * m0 + h01 * y1 + h11 * hk * m1;
            v[d] = if inside { (d00 * y0 + d10 * hk * m0 + d01 * y1 + d11 * hk * m1) / hk } else { 0.0 };
            a[d] = if inside { (e00 * y0 + e10 * hk * m0 + e01 * y1 + e11 * hk * m1) / (hk * hk) } else { 0.0 };
        }
    }

    /// The four Bezier control points of piece `k` (its convex hull contains the piece).
    pub fn bezier(&self, k: usize) -> [[f64; DIM]; 4] {
        let h = self.t[k + 1] - self.t[k];
        let mut b = [[0.0; DIM]; 4];
        for d in 0..DIM {
            b[0][d] = self.y[k][d];
            b[1][d] = self.y[k][d] + self.mr[k][d] * h / 3.0;
            b[2][d] = self.y[k + 1][d] - self.m[k + 1][d] * h / 3.0;
            b[3][d] = self.y[k + 1][d];
        }
        b
    }
}
