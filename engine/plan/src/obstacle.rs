//! Convex obstacle primitives in 2D and 3D with closed-form signed distance `s(p)`, its
//! gradient `grad s(p)` (unit length wherever it exists) and the support function
//! `h(u) = max_{y in O} u . y` used by the hull certificate (Sec. 2.9.1).
//!
//! * Sphere `||p - c|| - r`.
//! * Axis-aligned box with half extents `h`: `q = |p - c| - h`,
//!   `s = ||max(q, 0)|| + min(max_k q_k, 0)`.
//! * Capsule (segment `a b`, radius `r`): `||p - proj_ab(p)|| - r`.
//! * Convex mesh (3D only): the convex hull of a point set as a parry3d-f64
//!   `ConvexPolyhedron`, translated by `offset` (so a moving mesh needs no new hull);
//!   `s(p) = +-||p - proj(p)||` with parry's boundary projection (negative inside), gradient
//!   `(p - proj) / s`, support `u . offset + max_v u . v` over the hull vertices.

use std::sync::Arc;

use parry3d_f64::glamx::DVec3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::ConvexPolyhedron;

use crate::error::{PlanError, Result};

/// The convex hull of a 3D point set (parry3d-f64 `ConvexPolyhedron`), translated by
/// `offset`: the obstacle is `{v + offset : v in hull}`.
#[derive(Debug, Clone)]
pub struct ConvexMesh {
    /// Hull vertices `(k, 3)`, before the offset.
    pub vertices: Vec<f64>,
    /// The parry shape (shared: obstacles are cloned freely), before the offset.
    pub shape: Arc<ConvexPolyhedron>,
    /// Translation of the hull (zero after [`Obstacle::convex_mesh`]); set it to move the
    /// mesh (a reactive avoider's moving obstacle) without rebuilding the hull.
    pub offset: [f64; 3],
    /// A ball containing the hull (before the offset): centre (vertex mean) and radius.
    pub ball: ([f64; 3], f64),
}

impl ConvexMesh {
    /// `p - offset` as a parry point.
    fn local(&self, p: &[f64]) -> DVec3 {
        DVec3::new(p[0] - self.offset[0], p[1] - self.offset[1], p[2] - self.offset[2])
    }
}

impl PartialEq for ConvexMesh {
    fn eq(&self, other: &Self) -> bool {
        self.vertices == other.vertices && self.offset == other.offset
    }
}

/// A convex obstacle in `m = 2` or `m = 3` dimensions.
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle {
    /// Ball with centre `c` and radius `r > 0`.
    Sphere { c: Vec<f64>, r: f64 },
    /// Axis-aligned box with centre `c` and half extents `h > 0`.
    Box { c: Vec<f64>, h: Vec<f64> },
    /// Capsule: all points within `r > 0` of the segment `a b`.
    Capsule { a: Vec<f64>, b: Vec<f64>, r: f64 },
    /// Convex hull of a point set (3D).
    ConvexMesh(ConvexMesh),
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Closest point parameter of `p` on segment `a b`, in `[0, 1]`.
fn seg_param(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let mut ab2 = 0.0;
    let mut ap_ab = 0.0;
    for k in 0..p.len() {
        let e = b[k] - a[k];
        ab2 += e * e;
        ap_ab += (p[k] - a[k]) * e;
    }
    if ab2 > 0.0 { (ap_ab / ab2).clamp(0.0, 1.0) } else { 0.0 }
}

impl Obstacle {
    /// Sphere, validated.
    pub fn sphere(c: &[f64], r: f64) -> Result<Self> {
        Self::Sphere { c: c.to_vec(), r }.validated()
    }
    /// Axis-aligned box, validated.
    pub fn cuboid(c: &[f64], h: &[f64]) -> Result<Self> {
        Self::Box { c: c.to_vec(), h: h.to_vec() }.validated()
    }
    /// Capsule, validated.
    pub fn capsule(a: &[f64], b: &[f64], r: f64) -> Result<Self> {
        Self::Capsule { a: a.to_vec(), b: b.to_vec(), r }.validated()
    }

    /// Convex hull of `points (k, 3)`, validated: finite, at least 4 points not all in one
    /// plane (parry's hull of a degenerate set is rejected as `InvalidObstacle`).
    pub fn convex_mesh(points: &[f64]) -> Result<Self> {
        if !points.len().is_multiple_of(3) || points.len() < 12 {
            return Err(PlanError::InvalidObstacle { reason: "convex mesh needs (k, 3) points with k >= 4" });
        }
        if !finite(points) {
            return Err(PlanError::InvalidObstacle { reason: "convex mesh points must be finite" });
        }
        let pts: Vec<DVec3> = points.chunks_exact(3).map(|c| DVec3::new(c[0], c[1], c[2])).collect();
        let hull = ConvexPolyhedron::from_convex_hull(&pts)
            .ok_or(PlanError::InvalidObstacle { reason: "degenerate convex mesh (points coplanar, collinear or coincident)" })?;
        // A flat hull has no interior: reject it like a zero-size box.
        let (lo, hi) = pts.iter().fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(a, b), p| (a.min(*p), b.max(*p)));
        let scale = (hi - lo).length().max(1e-300);
        let c = pts.iter().fold(DVec3::ZERO, |a, p| a + *p) / pts.len() as f64;
        let depth = -hull.project_local_point(c, false).point.distance(c);
        if hull.points().len() < 4 || -depth < 1e-9 * scale {
            return Err(PlanError::InvalidObstacle { reason: "degenerate convex mesh (points coplanar, collinear or coincident)" });
        }
        let vertices: Vec<f64> = hull.points().iter().flat_map(|v| [v.x, v.y, v.z]).collect();
        let k = (vertices.len() / 3) as f64;
        let mut centre = [0.0; 3];
        for v in vertices.chunks_exact(3) {
            for d in 0..3 {
                centre[d] += v[d] / k;
            }
        }
        let radius = vertices.chunks_exact(3).map(|v| norm_diff(v, &centre)).fold(0.0, f64::max);
        Ok(Self::ConvexMesh(ConvexMesh { vertices, shape: Arc::new(hull), offset: [0.0; 3], ball: (centre, radius) }))
    }

    fn validated(self) -> Result<Self> {
        let m = self.dim();
        if m != 2 && m != 3 {
            return Err(PlanError::DimensionMismatch { expected: 3, got: m });
        }
        let bad = |reason| Err(PlanError::InvalidObstacle { reason });
        match &self {
            Obstacle::Sphere { c, r } => {
                if !finite(c) || !r.is_finite() || *r <= 0.0 {
                    return bad("sphere needs a finite centre and radius > 0");
                }
            }
            Obstacle::Box { c, h } => {
                if h.len() != m || !finite(c) || !finite(h) || h.iter().any(|&x| x <= 0.0) {
                    return bad("box needs a finite centre and half extents > 0 of its dimension");
                }
            }
            Obstacle::ConvexMesh(_) => {}
            Obstacle::Capsule { a, b, r } => {
                if b.len() != m || !finite(a) || !finite(b) || !r.is_finite() || *r <= 0.0 {
                    return bad("capsule needs finite end points of one dimension and radius > 0");
                }
            }
        }
        Ok(self)
    }

    /// A ball containing the obstacle: centre (first `m` coordinates used) and radius. For
    /// cheap exact culling: a point farther than `radius + x` from the centre is farther than
    /// `x` from the obstacle.
    pub fn bounding_ball(&self) -> ([f64; 3], f64) {
        let mut c = [0.0; 3];
        match self {
            Obstacle::Sphere { c: centre, r } => {
                c[..centre.len()].copy_from_slice(centre);
                (c, *r)
            }
            Obstacle::Box { c: centre, h } => {
                c[..centre.len()].copy_from_slice(centre);
                (c, norm(h))
            }
            Obstacle::Capsule { a, b, r } => {
                for d in 0..a.len() {
                    c[d] = 0.5 * (a[d] + b[d]);
                }
                (c, 0.5 * norm_diff(a, b) + r)
            }
            Obstacle::ConvexMesh(mesh) => {
                let (centre, radius) = mesh.ball;
                for d in 0..3 {
                    c[d] = centre[d] + mesh.offset[d];
                }
                (c, radius)
            }
        }
    }

    /// The dimension `m`.
    pub fn dim(&self) -> usize {
        match self {
            Obstacle::Sphere { c, .. } | Obstacle::Box { c, .. } => c.len(),
            Obstacle::Capsule { a, .. } => a.len(),
            Obstacle::ConvexMesh(_) => 3,
        }
    }

    /// Signed distance `s(p)`: negative inside, zero on the surface.
    pub fn distance(&self, p: &[f64]) -> f64 {
        match self {
            Obstacle::Sphere { c, r } => {
                let d: f64 = p.iter().zip(c).map(|(x, y)| (x - y) * (x - y)).sum();
                d.sqrt() - r
            }
            Obstacle::Box { c, h } => {
                let mut out = 0.0;
                let mut inner = f64::NEG_INFINITY;
                for k in 0..p.len() {
                    let q = (p[k] - c[k]).abs() - h[k];
                    out += q.max(0.0).powi(2);
                    inner = inner.max(q);
                }
                out.sqrt() + inner.min(0.0)
            }
            Obstacle::Capsule { a, b, r } => {
                let t = seg_param(p, a, b);
                let d: f64 = (0..p.len()).map(|k| (p[k] - a[k] - t * (b[k] - a[k])).powi(2)).sum();
                d.sqrt() - r
            }
            Obstacle::ConvexMesh(mesh) => {
                let q = mesh.local(p);
                let proj = mesh.shape.project_local_point(q, false);
                let d = proj.point.distance(q);
                if proj.is_inside { -d } else { d }
            }
        }
    }

    /// Signed distance and its gradient (unit vector pointing away from the obstacle) into
    /// `grad`. Where the gradient is undefined (centre of a sphere, medial axis of a box) one
    /// valid subgradient direction is returned (the first axis / the axis of largest `q_k`).
    pub fn distance_gradient(&self, p: &[f64], grad: &mut [f64]) -> f64 {
        let m = p.len();
        let radial = |centre: &dyn Fn(usize) -> f64, r: f64, grad: &mut [f64]| {
            let mut d2 = 0.0;
            for k in 0..m {
                grad[k] = p[k] - centre(k);
                d2 += grad[k] * grad[k];
            }
            let d = d2.sqrt();
            if d > 0.0 {
                grad.iter_mut().for_each(|g| *g /= d);
            } else {
                grad.iter_mut().for_each(|g| *g = 0.0);
                grad[0] = 1.0;
            }
            d - r
        };
        match self {
            Obstacle::Sphere { c, r } => radial(&|k| c[k], *r, grad),
            Obstacle::Capsule { a, b, r } => {
                let t = seg_param(p, a, b);
                radial(&|k| a[k] + t * (b[k] - a[k]), *r, grad)
            }
            Obstacle::ConvexMesh(mesh) => {
                let q = mesh.local(p);
                let proj = mesh.shape.project_local_point(q, false);
                let v = if proj.is_inside { proj.point - q } else { q - proj.point };
                let d = v.length();
                if d > 0.0 {
                    grad.copy_from_slice(&[v.x / d, v.y / d, v.z / d]);
                } else {
                    grad.copy_from_slice(&[1.0, 0.0, 0.0]);
                }
                if proj.is_inside { -d } else { d }
            }
            Obstacle::Box { c, h } => {
                let mut out2 = 0.0;
                let (mut best, mut kbest) = (f64::NEG_INFINITY, 0);
                for k in 0..m {
                    let e = p[k] - c[k];
                    let q = e.abs() - h[k];
                    let sign = if e >= 0.0 { 1.0 } else { -1.0 };
                    grad[k] = sign * q.max(0.0);
                    out2 += q.max(0.0).powi(2);
                    if q > best {
                        best = q;
                        kbest = k;
                    }
                }
                if out2 > 0.0 {
                    let d = out2.sqrt();
                    grad.iter_mut().for_each(|g| *g /= d);
                    d
                } else {
                    grad.iter_mut().for_each(|g| *g = 0.0);
                    grad[kbest] = if p[kbest] >= c[kbest] { 1.0 } else { -1.0 };
                    best
                }
            }
        }
    }

    /// Support function `h(u) = max_{y in O} u . y`.
    pub fn support(&self, u: &[f64]) -> f64 {
        match self {
            Obstacle::Sphere { c, r } => dot(u, c) + r * norm(u),
            Obstacle::Box { c, h } => dot(u, c) + u.iter().zip(h).map(|(x, y)| x.abs() * y).sum::<f64>(),
            Obstacle::Capsule { a, b, r } => dot(u, a).max(dot(u, b)) + r * norm(u),
            Obstacle::ConvexMesh(mesh) => {
                dot(u, &mesh.offset) + mesh.vertices.chunks_exact(3).map(|v| dot(u, v)).fold(f64::NEG_INFINITY, f64::max)
            }
        }
    }

    /// Minimum signed distance over the segment `p q` and the parameter `t` where it occurs.
    /// The signed distance of a convex set is convex, so it is convex along the segment and a
    /// golden-section search finds the minimum: until the bracket is shorter than `1e-10` in
    /// position (`(hi - lo) |pq| < 1e-10`; the distance is 1-Lipschitz, so the value is then
    /// within `1e-10` of the minimum), at most 60 steps (`1e-12` in `t`).
    /// Spheres use the closed form `||c - proj_pq(c)|| - r`, capsules the closed-form distance
    /// of two segments minus `r`.
    pub fn segment_distance(&self, p: &[f64], q: &[f64]) -> (f64, f64) {
        let m = p.len();
        if let Obstacle::Sphere { c, r } = self {
            let t = seg_param(c, p, q);
            let d2: f64 = (0..m).map(|k| (p[k] + t * (q[k] - p[k]) - c[k]).powi(2)).sum();
            return (d2.sqrt() - r, t);
        }
        if let Obstacle::Capsule { a, b, r } = self {
            let (d, t) = segment_segment(p, q, a, b);
            return (d - r, t);
        }
        // m <= 3 (validated): a stack buffer, no allocation per query.
        let mut buf = [0.0; 3];
        let mut f = |t: f64| {
            for k in 0..m {
                buf[k] = p[k] + t * (q[k] - p[k]);
            }
            self.distance(&buf[..m])
        };
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut a = hi - g * (hi - lo);
        let mut b = lo + g * (hi - lo);
        let (mut fa, mut fb) = (f(a), f(b));
        let len = norm_diff(p, q);
        for _ in 0..60 {
            if (hi - lo) * len < 1e-10 {
                break;
            }
            if fa <= fb {
                hi = b;
                b = a;
                fb = fa;
                a = hi - g * (hi - lo);
                fa = f(a);
            } else {
                lo = a;
                a = b;
                fa = fb;
                b = lo + g * (hi - lo);
                fb = f(b);
            }
        }
        let mut best = (0.5 * (lo + hi), f(0.5 * (lo + hi)));
        for t in [0.0, 1.0] {
            let v = f(t);
            if v < best.1 {
                best = (t, v);
            }
        }
        (best.1, best.0)
    }
}

/// Minimum signed distance of point `p` to a set of obstacles (`+inf` if empty).
pub fn min_distance(obstacles: &[Obstacle], p: &[f64]) -> f64 {
    obstacles.iter().map(|o| o.distance(p)).fold(f64::INFINITY, f64::min)
}

/// Minimum signed distance of the polyline `points (n, m)` (segments included) to the obstacles.
///
/// The signed distance is 1-Lipschitz, so on a segment `p q` it is at least
/// `(s(p) + s(q) - |pq|) / 2`; segments whose bound is not below the best so far skip the
/// golden-section search (exact: the minimum is unchanged). No allocation.
pub fn polyline_clearance(obstacles: &[Obstacle], points: &[f64], m: usize) -> f64 {
    let k = points.len() / m;
    let pt = |i: usize| &points[i * m..(i + 1) * m];
    let mut best = f64::INFINITY;
    for o in obstacles {
        if k == 1 {
            best = best.min(o.distance(pt(0)));
            continue;
        }
        let mut dp = if k > 0 { o.distance(pt(0)) } else { 0.0 };
        for i in 0..k.saturating_sub(1) {
            let (p, q) = (pt(i), pt(i + 1));
            let dq = o.distance(q);
            let len = norm_diff(p, q);
            if 0.5 * (dp + dq - len) < best {
                best = best.min(o.segment_distance(p, q).0);
            }
            dp = dq;
        }
    }
    best
}

/// Distance between the segments `p q` and `a b` and the parameter `s` of the closest point on
/// `p q` (closed form, Ericson, "Real-Time Collision Detection", 5.1.9; degenerate segments
/// handled as points). `m <= 3`.
fn segment_segment(p: &[f64], q: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let m = p.len();
    let (mut d1, mut d2, mut r) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for k in 0..m {
        d1[k] = q[k] - p[k];
        d2[k] = b[k] - a[k];
        r[k] = p[k] - a[k];
    }
    let dot3 = |u: &[f64; 3], v: &[f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let (aa, ee, f) = (dot3(&d1, &d1), dot3(&d2, &d2), dot3(&d2, &r));
    let tiny = 1e-300;
    let (s, t) = if aa <= tiny && ee <= tiny {
        (0.0, 0.0)
    } else if aa <= tiny {
        (0.0, (f / ee).clamp(0.0, 1.0))
    } else {
        let c = dot3(&d1, &r);
        if ee <= tiny {
            ((-c / aa).clamp(0.0, 1.0), 0.0)
        } else {
            let bb = dot3(&d1, &d2);
            let denom = aa * ee - bb * bb;
            let mut s = if denom > 0.0 { ((bb * f - c * ee) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (bb * s + f) / ee;
            if t < 0.0 {
                t = 0.0;
                s = (-c / aa).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((bb - c) / aa).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    let mut d2sum = 0.0;
    for k in 0..m {
        let e = p[k] + s * d1[k] - (a[k] + t * d2[k]);
        d2sum += e * e;
    }
    (d2sum.sqrt(), s)
}

fn norm_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}
