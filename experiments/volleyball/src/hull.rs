//! Convex-hull collision avoidance against the workspace boundary (thesis Sec. 2.9.1 with the
//! spline bounds of (2.28)): on each piece `[t_k, t_k+1]` of the deformation the plate site
//! `ref(tau(t)) + d(t)` lies in `B_ref (+) conv(b_0..b_3)`, the Minkowski sum of the reference
//! segment's bounding box (four points) and the deformation's Bezier control points (four
//! points): 16 points, as in the thesis. The workspace (the robot's half of the table shrunk by
//! a margin; the net stands on its left edge, the centre line) is the box
//! `x_lo <= x <= x_hi, y_lo <= y <= y_hi`, so the hull crosses it iff a support value
//! `h(u) = h_B(u) + max_j b_j.u` in `u = +-e_x, +-e_y` passes the bound: an exact test of the
//! hull, no direction search. A crossing piece has the penetration vector `p_k` (per axis, the
//! depth beyond the bound); each free knot between pieces `k-1` and `k` moves by
//! `-eta * (p_{k-1} or p_k, whichever is longer)` (the thesis' `max(d_i, d_{i-1})`) plus 1 mm
//! along it ([`EXTRA`]: without it the hull approaches the bound geometrically, measured:
//! 1 mm left after 20 rounds), the spline is re-solved and the test repeated.

use crate::reference::Reference;
use crate::spline::Deformation;
use crate::timemap::TimeMap;

/// Extra shift (m) beyond `eta` times the penetration.
pub const EXTRA: f64 = 0.001;

/// The allowed region of the plate site.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

impl Workspace {
    pub fn contains(&self, p: [f64; 2]) -> bool {
        (self.x[0]..=self.x[1]).contains(&p[0]) && (self.y[0]..=self.y[1]).contains(&p[1])
    }
}

/// Result of [`avoid`]: shift rounds used and the largest remaining penetration (0: clear).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Avoidance {
    pub iterations: usize,
    pub penetration: f64,
    /// Smallest distance of any hull to the boundary after avoidance (negative: crossing).
    pub clearance: f64,
}

/// Bounding box `[xmin, xmax, ymin, ymax]` of the reference over `[tau0, tau1]` (union of the
/// overlapping segments' boxes).
fn reference_box(reference: &Reference, tau0: f64, tau1: f64) -> [f64; 4] {
    let mut b = [f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY];
    for s in reference.segments() {
        if s.tau1 > tau0 - 1e-12 && s.tau0 < tau1 + 1e-12 {
            b = [b[0].min(s.bbox[0]), b[1].max(s.bbox[1]), b[2].min(s.bbox[2]), b[3].max(s.bbox[3])];
        }
    }
    b
}

/// Bounding box `[xmin, xmax, ymin, ymax]` of the 16-point Minkowski hull of piece `k` (2.28).
pub fn piece_box(def: &Deformation, k: usize, map: &TimeMap, reference: &Reference) -> [f64; 4] {
    let (tau0, _) = map.tau(def.knot_time(k));
    let (tau1, _) = map.tau(def.knot_time(k + 1));
    let rb = reference_box(reference, tau0, tau1);
    let b = def.bezier(k);
    let (mut bx0, mut bx1, mut by0, mut by1) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for q in &b {
        (bx0, bx1, by0, by1) = (bx0.min(q[0]), bx1.max(q[0]), by0.min(q[1]), by1.max(q[1]));
    }
    [rb[0] + bx0, rb[1] + bx1, rb[2] + by0, rb[3] + by1]
}

/// Penetration vector of piece `k` and its clearance (min over the four bounds).
pub fn piece_penetration(def: &Deformation, k: usize, map: &TimeMap, reference: &Reference, ws: &Workspace) -> ([f64; 2], f64) {
    let [xmin, xmax, ymin, ymax] = piece_box(def, k, map, reference);
    let over = [xmax - ws.x[1], ws.x[0] - xmin, ymax - ws.y[1], ws.y[0] - ymin];
    let pen = [over[0].max(0.0) - over[1].max(0.0), over[2].max(0.0) - over[3].max(0.0)];
    let clearance = -over.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    (pen, clearance)
}

fn norm(p: [f64; 2]) -> f64 {
    p[0].hypot(p[1])
}

/// Shifts free knots until no hull crosses the workspace boundary or `max_iter` rounds pass.
/// `def` must be solved. No allocation.
pub fn avoid(def: &mut Deformation, map: &TimeMap, reference: &Reference, ws: &Workspace, eta: f64, max_iter: usize) -> Avoidance {
    let mut iterations = 0;
    loop {
        let (mut worst, mut clearance) = (0.0f64, f64::INFINITY);
        let mut prev = [0.0; 2];
        let mut moved = false;
        let pieces = def.len() - 1;
        // penetration of piece k is needed for knots k and k + 1: walk once, keeping the last
        for k in 0..pieces {
            let (pen, c) = piece_penetration(def, k, map, reference, ws);
            worst = worst.max(norm(pen));
            clearance = clearance.min(c);
            if iterations < max_iter && k > 0 && !def.is_clamped(k) {
                let d = if norm(prev) >= norm(pen) { prev } else { pen };
                let len = norm(d);
                if len > 0.0 {
                    // eta times the penetration, plus EXTRA beyond it (else the hull approaches
                    // the bound geometrically and never quite reaches it)
                    let s = (eta * len + EXTRA) / len;
                    def.shift_xy(k, [-s * d[0], -s * d[1]]);
                    moved = true;
                }
            }
            prev = pen;
        }
        if worst == 0.0 || !moved || iterations >= max_iter {
            return Avoidance { iterations, penetration: worst, clearance };
        }
        def.solve();
        iterations += 1;
    }
}
