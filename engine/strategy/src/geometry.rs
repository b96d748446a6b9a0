//! Plane geometry of a direct shot: ghost ball, cut angle, distances, blocked paths and the
//! geometric allowed angular deviation (a closed-form stand-in for (4.3) used at leaf nodes).
//!
//! Conventions as in `mimic_pool::table`: x along the long side, y along the short side,
//! angles counter-clockwise from +x, SI units.

use mimic_pool::{BallId, Pocket, TableGeometry, TableState};

pub(crate) fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}
pub(crate) fn norm(a: [f64; 2]) -> f64 {
    a[0].hypot(a[1])
}
pub(crate) fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
pub(crate) fn unit(theta: f64) -> [f64; 2] {
    [theta.cos(), theta.sin()]
}
/// Wraps an angle to `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let mut x = a % t;
    if x > std::f64::consts::PI {
        x -= t;
    } else if x <= -std::f64::consts::PI {
        x += t;
    }
    x
}

/// Largest cut angle considered a playable direct shot, rad (80 deg). Beyond it the
/// object ball barely moves and the subjective measure (4.4)/kappa degenerates.
pub const MAX_CUT: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// Where an object ball is aimed for `pocket`: the mouth centre on the cushion-nose rectangle.
pub fn aim_point(pocket: Pocket, g: &TableGeometry) -> [f64; 2] {
    pocket.mouth_centre(g)
}

/// Unit normal of the pocket mouth pointing out of the table (into the pocket).
pub fn mouth_normal(pocket: Pocket) -> [f64; 2] {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    match pocket {
        Pocket::BottomLeft => [-s, -s],
        Pocket::BottomSide => [0.0, -1.0],
        Pocket::BottomRight => [s, -s],
        Pocket::TopRight => [s, s],
        Pocket::TopSide => [0.0, 1.0],
        Pocket::TopLeft => [-s, s],
    }
}

/// Mouth width of `pocket`, m.
pub fn mouth_width(pocket: Pocket, g: &TableGeometry) -> f64 {
    match pocket {
        Pocket::BottomSide | Pocket::TopSide => g.side_mouth,
        _ => g.corner_mouth,
    }
}

/// A direct shot of the cue ball onto `target` into `pocket` (Fig. 4.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectShot {
    pub target: BallId,
    pub pocket: Pocket,
    /// Cue-ball centre, m.
    pub cue: [f64; 2],
    /// Ghost-ball position: cue-ball centre at contact for a centred pot, m.
    pub ghost: [f64; 2],
    /// Nominal stroke direction theta_m (cue ball towards the ghost ball), rad.
    pub theta_m: f64,
    /// Cutting angle theta_c between the cue direction and the object-ball direction, rad.
    pub cut: f64,
    /// d1: cue ball to ghost ball, m (the thesis' "cue ball to object ball").
    pub d1: f64,
    /// d2: object ball to the pocket mouth, m.
    pub d2: f64,
    /// Geometric allowed angular deviation, rad (see [`geometric_aad`]).
    pub aad: f64,
}

impl DirectShot {
    /// Lower limiting angle theta_l = theta_m - AAD.
    pub fn theta_l(&self) -> f64 {
        self.theta_m - self.aad
    }
    /// Upper limiting angle theta_u = theta_m + AAD.
    pub fn theta_u(&self) -> f64 {
        self.theta_m + self.aad
    }
}

/// Distance from point `p` to segment `a b`.
pub fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let ab = sub(b, a);
    let l2 = dot(ab, ab);
    let t = if l2 > 0.0 { (dot(sub(p, a), ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
    norm(sub(p, [a[0] + t * ab[0], a[1] + t * ab[1]]))
}

/// Whether a ball moving from `a` to `b` passes every table ball except `skip` at a centre
/// distance of at least two radii.
pub fn path_clear(table: &TableState, g: &TableGeometry, a: [f64; 2], b: [f64; 2], skip: [BallId; 2]) -> bool {
    let d = 2.0 * g.ball_radius;
    table.balls.iter().enumerate().all(|(i, ball)| {
        let id = i as BallId;
        !ball.on_table() || skip.contains(&id) || point_segment_distance(ball.pos, a, b) >= d
    })
}

/// Geometric allowed angular deviation of the stroke, rad.
///
/// Reading of (4.3) for straight paths: the object ball leaves along the line of centres, so
/// its direction phi depends on the stroke angle theta through
/// `phi = theta - asin(D sin(beta) / 2R)`; at the nominal stroke `|d phi / d theta| = d1 /
/// (2R cos theta_c)`. The pocket accepts object directions within `atan(w / d2)` of the aim,
/// with the effective half-opening `w = (mouth / 2) cos(psi) - R / 2` (psi: angle between the
/// approach and the mouth normal; `R/2` for the jaws). Hence
/// `AAD = atan(w / d2) * 2R cos(theta_c) / d1`. This is the leaf-node approximation; the
/// root uses the simulator ([`crate::difficulty::simulated_aad`]).
pub fn geometric_aad(g: &TableGeometry, pocket: Pocket, obj_dir: [f64; 2], cut: f64, d1: f64, d2: f64) -> f64 {
    let cos_psi = dot(obj_dir, mouth_normal(pocket)).max(0.0);
    let w = 0.5 * mouth_width(pocket, g) * cos_psi - 0.5 * g.ball_radius;
    if w <= 0.0 || d1 <= 0.0 {
        return 0.0;
    }
    (w / d2.max(1e-3)).atan() * 2.0 * g.ball_radius * cut.cos() / d1.max(2.0 * g.ball_radius)
}

/// The direct shot of the cue ball at `cue` onto `target` into `pocket`, or `None` when it is
/// not playable: cut beyond [`MAX_CUT`], a blocked cue or object-ball path, or a ghost ball
/// off the table.
pub fn direct_shot(table: &TableState, g: &TableGeometry, cue: [f64; 2], target: BallId, pocket: Pocket) -> Option<DirectShot> {
    let obj = table.balls[target as usize].pos;
    let aim = aim_point(pocket, g);
    let to_aim = sub(aim, obj);
    let d_obj = norm(to_aim);
    if d_obj < 1e-9 {
        return None;
    }
    let e = [to_aim[0] / d_obj, to_aim[1] / d_obj];
    // The object ball must travel into the pocket, not out of it.
    if dot(e, mouth_normal(pocket)) <= 0.1 {
        return None;
    }
    let r = g.ball_radius;
    let ghost = [obj[0] - 2.0 * r * e[0], obj[1] - 2.0 * r * e[1]];
    if ghost[0] < r || ghost[0] > g.length - r || ghost[1] < r || ghost[1] > g.width - r {
        return None;
    }
    let to_ghost = sub(ghost, cue);
    let d1 = norm(to_ghost);
    if d1 < 1e-6 {
        return None;
    }
    let u = [to_ghost[0] / d1, to_ghost[1] / d1];
    let cut = dot(u, e).clamp(-1.0, 1.0).acos();
    if cut > MAX_CUT {
        return None;
    }
    if !path_clear(table, g, cue, ghost, [0, target]) || !path_clear(table, g, obj, aim, [0, target]) {
        return None;
    }
    let d2 = (d_obj - r).max(0.0);
    let aad = geometric_aad(g, pocket, e, cut, d1, d2.max(r));
    if aad <= 0.0 {
        return None;
    }
    Some(DirectShot { target, pocket, cue, ghost, theta_m: u[1].atan2(u[0]), cut, d1, d2, aad })
}

/// Whether a cue ball centred at `pos` lies on the playing surface and overlaps no ball on
/// the table (other than the cue ball itself). `Err(Some(b))` names the overlapped ball.
pub fn placement_free(table: &TableState, g: &TableGeometry, pos: [f64; 2]) -> Result<(), Option<BallId>> {
    let r = g.ball_radius;
    if !(pos[0].is_finite() && pos[1].is_finite()) || pos[0] < r || pos[0] > g.length - r || pos[1] < r || pos[1] > g.width - r {
        return Err(None);
    }
    for (i, b) in table.balls.iter().enumerate().skip(1) {
        if b.on_table() && norm(sub(b.pos, pos)) < 2.0 * r + 1e-6 {
            return Err(Some(i as BallId));
        }
    }
    Ok(())
}

/// Candidate cue-ball positions for ball in hand behind `target` towards `pocket`: on the
/// pocket-object line extended past the ghost ball (straight shots) and at small cut angles,
/// at two distances. Only free positions are returned.
pub fn placements_for(table: &TableState, g: &TableGeometry, target: BallId, pocket: Pocket, out: &mut Vec<[f64; 2]>) {
    let obj = table.balls[target as usize].pos;
    let to_aim = sub(aim_point(pocket, g), obj);
    let d = norm(to_aim);
    if d < 1e-9 {
        return;
    }
    let e = [to_aim[0] / d, to_aim[1] / d];
    let ghost = [obj[0] - 2.0 * g.ball_radius * e[0], obj[1] - 2.0 * g.ball_radius * e[1]];
    let base = e[1].atan2(e[0]);
    for s in [0.25, 0.5] {
        for dth in [0.0, 0.35, -0.35] {
            let u = unit(base + dth);
            let p = [ghost[0] - s * u[0], ghost[1] - s * u[1]];
            if placement_free(table, g, p).is_ok() {
                out.push(p);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mimic_pool::Ball;

    pub(crate) fn empty_table() -> TableState {
        let mut balls = [Ball::pocketed([0.0, 0.0], Pocket::BottomLeft); 16];
        balls[0] = Ball::at_rest([0.5, 0.635]);
        TableState { balls }
    }

    #[test]
    fn straight_shot_has_zero_cut_and_aims_at_pocket() {
        let g = TableGeometry::default();
        let mut t = empty_table();
        // Object ball on the diagonal of the bottom-left pocket, cue ball behind it.
        t.balls[3] = Ball::at_rest([0.4, 0.4]);
        t.balls[0] = Ball::at_rest([0.8, 0.8]);
        let s = direct_shot(&t, &g, t.balls[0].pos, 3, Pocket::BottomLeft).unwrap();
        assert!(s.cut.abs() < 1e-6);
        assert!((wrap_angle(s.theta_m - (-0.75 * std::f64::consts::PI))).abs() < 1e-9);
        assert!((s.d2 - (0.4f64.hypot(0.4) - g.ball_radius)).abs() < 1e-12);
        // AAD shrinks with distance: move the cue ball further back.
        let far = direct_shot(&t, &g, [1.2, 1.2 - 0.001], 3, Pocket::BottomLeft);
        assert!(far.is_none() || far.unwrap().aad < s.aad);
    }

    #[test]
    fn blocked_object_path_is_not_playable() {
        let g = TableGeometry::default();
        let mut t = empty_table();
        t.balls[3] = Ball::at_rest([0.4, 0.4]);
        t.balls[0] = Ball::at_rest([0.8, 0.8]);
        t.balls[10] = Ball::at_rest([0.2, 0.2]);
        assert!(direct_shot(&t, &g, t.balls[0].pos, 3, Pocket::BottomLeft).is_none());
    }

    #[test]
    fn placement_checks_overlap_and_bounds() {
        let g = TableGeometry::default();
        let mut t = empty_table();
        t.balls[5] = Ball::at_rest([1.0, 0.6]);
        assert_eq!(placement_free(&t, &g, [1.0 + g.ball_radius, 0.6]), Err(Some(5)));
        assert_eq!(placement_free(&t, &g, [0.01, 0.6]), Err(None));
        assert_eq!(placement_free(&t, &g, [f64::NAN, 0.6]), Err(None));
        assert!(placement_free(&t, &g, [1.5, 0.6]).is_ok());
    }
}
