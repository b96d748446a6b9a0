//! Convex hulls as point sets with support functions, Minkowski sums (2.28) and an exact 2D
//! hull for containment tests and plots.

/// The convex hull of a finite point set in `m` dimensions, kept as its generating points
/// (row-major `(k, m)`). `support(d) = max_k d . x_k`.
#[derive(Debug, Clone, PartialEq)]
pub struct PointHull {
    pub points: Vec<f64>,
    pub m: usize,
}

impl PointHull {
    /// Hull of row-major points `(k, m)`.
    pub fn new(points: Vec<f64>, m: usize) -> Self {
        Self { points, m }
    }

    /// Support function `h(d) = max_x d . x` (`-inf` for an empty hull).
    pub fn support(&self, d: &[f64]) -> f64 {
        self.points.chunks_exact(self.m).map(|x| x.iter().zip(d).map(|(a, b)| a * b).sum::<f64>()).fold(f64::NEG_INFINITY, f64::max)
    }

    /// Axis-aligned box `(min, max)` per dimension.
    pub fn bounding_box(&self) -> (Vec<f64>, Vec<f64>) {
        let mut lo = vec![f64::INFINITY; self.m];
        let mut hi = vec![f64::NEG_INFINITY; self.m];
        for x in self.points.chunks_exact(self.m) {
            for d in 0..self.m {
                lo[d] = lo[d].min(x[d]);
                hi[d] = hi[d].max(x[d]);
            }
        }
        (lo, hi)
    }
}

/// `conv(A) (+) conv(B)` (2.28): support functions add, `h_{A+B}(d) = h_A(d) + h_B(d)`.
#[derive(Debug, Clone, PartialEq)]
pub struct MinkowskiBound {
    pub a: PointHull,
    pub b: PointHull,
}

impl MinkowskiBound {
    /// Support function of the Minkowski sum.
    pub fn support(&self, d: &[f64]) -> f64 {
        self.a.support(d) + self.b.support(d)
    }

    /// Axis-aligned box of the Minkowski sum.
    pub fn bounding_box(&self) -> (Vec<f64>, Vec<f64>) {
        let (la, ha) = self.a.bounding_box();
        let (lb, hb) = self.b.bounding_box();
        (la.iter().zip(&lb).map(|(x, y)| x + y).collect(), ha.iter().zip(&hb).map(|(x, y)| x + y).collect())
    }

    /// Generating points of the sum (all pairwise sums), row-major.
    pub fn points(&self) -> Vec<f64> {
        let m = self.a.m;
        let mut out = Vec::new();
        for x in self.a.points.chunks_exact(m) {
            for y in self.b.points.chunks_exact(m) {
                out.extend(x.iter().zip(y).map(|(p, q)| p + q));
            }
        }
        out
    }
}

/// 2D convex hull (Andrew's monotone chain) of row-major `(k, 2)` points, returned
/// counter-clockwise without repetition; points closer than `1e-12` times the coordinate scale
/// to their sorted neighbour are merged.
pub fn convex_hull_2d(points: &[f64]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.chunks_exact(2).map(|x| [x[0], x[1]]).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    // Merge points that coincide up to rounding: a near-zero edge has a meaningless normal.
    let scale = p.iter().fold(0.0f64, |s, q| s.max(q[0].abs()).max(q[1].abs())).max(1.0);
    let tol = 1e-12 * scale;
    p.dedup_by(|b, a| (a[0] - b[0]).abs() <= tol && (a[1] - b[1]).abs() <= tol);
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut h: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = h.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}
