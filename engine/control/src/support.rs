//! Support polygon of the COM balance inequality task (thesis Sec. 3.4.1): the convex hull of
//! the foot contact points' ground projections and, per edge, the signed distance of the COM
//! projection and its derivative.
//!
//! For a counter-clockwise edge `a -> b` (length `L`, unit direction `t`, inward normal
//! `n = (-t_y, t_x)`) the signed distance of the ground projection `c` of the COM is
//! `s = n . (c - a)` (> 0 inside). Its differential, with the edge moving as well, is
//!
//! ```text
//! ds = n . (dc - (1 - lambda) da - lambda db),     lambda = t . (c - a) / L
//! ```
//!
//! (from `dn . (c - a) = -(n . (db - da)) lambda`): the COM moves against the point of the
//! edge's line closest to it. The task row is therefore `n^T (J_com - (1 - lambda) J_a -
//! lambda J_b)` on the x-y rows of the Jacobians.

/// Counter-clockwise convex hull (Andrew's monotone chain) of `pts`, as indices into `pts`,
/// written to `hull`; collinear points are dropped. `order` and `hull` are scratch with
/// capacity `pts.len()` and `2 pts.len() + 1` (no allocation then). Returns the vertex count.
pub fn convex_hull_ccw(pts: &[[f64; 2]], order: &mut Vec<usize>, hull: &mut Vec<usize>) -> usize {
    let k = pts.len();
    order.clear();
    order.extend(0..k);
    order.sort_unstable_by(|&i, &j| pts[i][0].total_cmp(&pts[j][0]).then(pts[i][1].total_cmp(&pts[j][1])));
    hull.clear();
    if k < 3 {
        hull.extend_from_slice(order);
        return hull.len();
    }
    let cross = |o: usize, a: usize, b: usize| {
        (pts[a][0] - pts[o][0]) * (pts[b][1] - pts[o][1]) - (pts[a][1] - pts[o][1]) * (pts[b][0] - pts[o][0])
    };
    // lower hull, then upper hull
    for pass in 0..2 {
        let start = hull.len();
        for s in 0..k {
            let i = if pass == 0 { order[s] } else { order[k - 1 - s] };
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], i) <= 0.0 {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop(); // the last point starts the other chain
    }
    hull.len()
}

/// Signed distance `s` of `c` to the line of the CCW edge `a -> b` (> 0 inside), the inward
/// normal `n` and `lambda` (the position of the closest line point, 0 at `a`, 1 at `b`);
/// `None` for a degenerate edge.
pub fn edge_distance(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<(f64, [f64; 2], f64)> {
    let u = [b[0] - a[0], b[1] - a[1]];
    let l = (u[0] * u[0] + u[1] * u[1]).sqrt();
    // NaN-aware: a non-finite edge is degenerate too
    if l.is_nan() || l <= 1e-12 {
        return None;
    }
    let t = [u[0] / l, u[1] / l];
    let n = [-t[1], t[0]];
    let w = [c[0] - a[0], c[1] - a[1]];
    Some((n[0] * w[0] + n[1] * w[1], n, (t[0] * w[0] + t[1] * w[1]) / l))
}
