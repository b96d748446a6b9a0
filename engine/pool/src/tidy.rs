//! Making a simulator's rest state valid input for the next shot: the table units do it after
//! every shot, and the 8-ball rules on the state they keep (`mimic_strategy::rules`).
//!
//! The thesis physics (and pymunk) can leave a ball at rest a few mm beyond a cushion nose,
//! in a pocket's jaw, where the playing rectangle `[r, L - r] x [r, W - r]` that every shot's
//! input must lie in does not reach; and two touching balls can overlap by rounding. Clamping
//! such a ball back onto the rectangle is not enough: the clamped point may lie inside a ball
//! resting at the jaw (seen in the Sec. 4.7 study: overlaps of 1-8 mm after the clamp, and
//! the next stroke refused). So a ball that is off the rectangle, or overlaps another one, is
//! moved to the **nearest free point** of the playing area, found exactly:
//!
//! the feasible set is the rectangle minus the discs of radius `2r` around the other balls.
//! The point of a closed set nearest to `p` is `p` itself, or lies on its boundary at a point
//! where the active constraints (at most two in the plane, generically) hold with equality.
//! So it is among: `p` clamped to the rectangle; `p` projected onto one disc's circle; the
//! intersections of two circles; the intersections of a circle with an edge line; the
//! rectangle's corners. The nearest feasible candidate is the answer (`O(n^3)` for `n` <= 16
//! balls, microseconds).

use crate::table::{BallId, N_BALLS, TableGeometry, TableState};
use crate::validate::POSITION_TOL;

/// The distance a moved ball keeps from every other: the validation's `2r`, plus a margin.
const CLEARANCE_MARGIN: f64 = 1e-7;
/// Slack of the feasibility test for constructed candidates (below `CLEARANCE_MARGIN`).
const FEASIBLE_SLACK: f64 = 5e-8;
/// Overlaps up to this depth count as rounding and are first resolved by a push along the
/// line of centres (the ball moves by the depth, as a rounding error would have it).
const ROUNDING_DEPTH: f64 = 1e-3;

/// Makes `table` a valid shot input (see the module doc): rounding overlaps are pushed apart,
/// then every on-table ball that is off the playing rectangle or still overlaps another is
/// moved to the nearest free point. Balls already valid are left exactly where they are.
pub fn tidy_rest_state(g: &TableGeometry, table: &mut TableState) {
    push_rounding_overlaps(g, table);
    for ball in 0..table.balls.len() {
        if table.balls[ball].on_table() && !placed_validly(g, table, ball) {
            let target = table.balls[ball].pos;
            if let Some(spot) = nearest_free_spot(g, table, ball as BallId, target) {
                table.balls[ball].pos = spot;
            }
        }
    }
}

/// The point nearest to `target` where ball `ball` would lie inside the playing rectangle,
/// at least `2r` (plus a 0.1 um margin) from every other ball on the table. `None` only when
/// the table has no free point at all (or `target` is not finite).
pub fn nearest_free_spot(g: &TableGeometry, table: &TableState, ball: BallId, target: [f64; 2]) -> Option<[f64; 2]> {
    if !(target[0].is_finite() && target[1].is_finite()) {
        return None;
    }
    let r = g.ball_radius;
    let rho = 2.0 * r + CLEARANCE_MARGIN;
    let (x0, x1, y0, y1) = (r + 1e-9, g.length - r - 1e-9, r + 1e-9, g.width - r - 1e-9);
    let mut centres = [[0.0; 2]; N_BALLS];
    let mut count = 0;
    for (i, b) in table.balls.iter().enumerate() {
        if i != ball as usize && b.on_table() {
            centres[count] = b.pos;
            count += 1;
        }
    }
    let others = &centres[..count];
    let feasible =
        |q: [f64; 2]| q[0] >= x0 && q[0] <= x1 && q[1] >= y0 && q[1] <= y1 && others.iter().all(|c| dist(q, *c) >= rho - FEASIBLE_SLACK);
    let mut best: Option<([f64; 2], f64)> = None;
    let mut offer = |q: [f64; 2]| {
        if q[0].is_finite() && q[1].is_finite() && feasible(q) {
            let d = dist(q, target);
            if best.is_none_or(|(_, bd)| d < bd) {
                best = Some((q, d));
            }
        }
    };
    offer([target[0].clamp(x0, x1), target[1].clamp(y0, y1)]);
    for q in [[x0, y0], [x0, y1], [x1, y0], [x1, y1]] {
        offer(q);
    }
    for (k, &c) in others.iter().enumerate() {
        let v = sub(target, c);
        let n = v[0].hypot(v[1]);
        let u = if n > 1e-12 { [v[0] / n, v[1] / n] } else { [1.0, 0.0] };
        offer([c[0] + rho * u[0], c[1] + rho * u[1]]);
        for q in circle_line(c, rho, 0, x0).into_iter().chain(circle_line(c, rho, 0, x1)) {
            offer(q);
        }
        for q in circle_line(c, rho, 1, y0).into_iter().chain(circle_line(c, rho, 1, y1)) {
            offer(q);
        }
        for &c2 in &others[k + 1..] {
            for q in circle_circle(c, c2, rho) {
                offer(q);
            }
        }
    }
    best.map(|(q, _)| q)
}

/// Whether ball `ball` lies in the playing rectangle and overlaps no other ball (both within
/// the validation's tolerance).
fn placed_validly(g: &TableGeometry, table: &TableState, ball: usize) -> bool {
    let r = g.ball_radius;
    let [x, y] = table.balls[ball].pos;
    let inside = x >= r - POSITION_TOL && x <= g.length - r + POSITION_TOL && y >= r - POSITION_TOL && y <= g.width - r + POSITION_TOL;
    inside && table.balls.iter().enumerate().all(|(j, b)| j == ball || !b.on_table() || 2.0 * r - dist(b.pos, [x, y]) <= POSITION_TOL)
}

/// Overlaps of rounding size: the later ball of the pair moves apart along the line of
/// centres to `2r` plus the margin (a few passes, as one push can touch a third ball).
fn push_rounding_overlaps(g: &TableGeometry, table: &mut TableState) {
    let r = g.ball_radius;
    let clearance = 2.0 * r + CLEARANCE_MARGIN;
    for _ in 0..4 {
        let mut moved = false;
        for i in 0..table.balls.len() {
            for j in i + 1..table.balls.len() {
                let (a, b) = (table.balls[i], table.balls[j]);
                if !(a.on_table() && b.on_table()) {
                    continue;
                }
                let d = sub(b.pos, a.pos);
                let n = d[0].hypot(d[1]);
                if n < clearance && n > 2.0 * r - ROUNDING_DEPTH && n > 0.0 {
                    let push = clearance - n;
                    table.balls[j].pos = [b.pos[0] + d[0] / n * push, b.pos[1] + d[1] / n * push];
                    moved = true;
                }
            }
        }
        if !moved {
            break;
        }
    }
}

/// Intersections of the circle `|q - c| = rho` with the line `q[axis] = at`.
fn circle_line(c: [f64; 2], rho: f64, axis: usize, at: f64) -> [[f64; 2]; 2] {
    let h = at - c[axis];
    let s = (rho * rho - h * h).sqrt(); // NaN when they miss: rejected by `offer`
    let other = 1 - axis;
    let mut p = [[0.0; 2]; 2];
    for (q, sign) in p.iter_mut().zip([1.0, -1.0]) {
        q[axis] = at;
        q[other] = c[other] + sign * s;
    }
    p
}

/// Intersections of two circles of radius `rho` around `a` and `b`.
fn circle_circle(a: [f64; 2], b: [f64; 2], rho: f64) -> [[f64; 2]; 2] {
    let d = sub(b, a);
    let n = d[0].hypot(d[1]);
    let h = (rho * rho - 0.25 * n * n).sqrt(); // NaN when they miss (n > 2 rho) or coincide
    let (mx, my) = (a[0] + 0.5 * d[0], a[1] + 0.5 * d[1]);
    let (px, py) = (-d[1] / n * h, d[0] / n * h);
    [[mx + px, my + py], [mx - px, my - py]]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}
