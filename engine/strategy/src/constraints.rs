//! The robot's kinematic constraints at the table (Sec. 4.5, Fig. 4.3): a bounding-box model
//! of robot and table and the planned cue motion give, for each cue-ball position and stroke
//! direction theta, the largest impulse the robot can execute, and theta_r in [0, 2 pi] (the
//! measure of the directions it can play at all).
//!
//! A stroke in direction theta (unit vector u) at cue-ball centre c is executable when:
//! * **the bridge hand rests on the cushion** ("its right EE does not lie on the table but
//!   on the cushion"): the end-effector box, centred at a bridge distance `d_b` behind the
//!   ball (`c - d_b u`, `d_b <= bridge_max`), has its centre on the rail band (inside the
//!   outer table edge) and does not overlap the cloth;
//! * **the cue motion fits between bridge and ball** ("which causes problems if the white
//!   ball is placed too close to the cushion"): the cue is moved along a straight line by
//!   fifth-order polynomials (Sec. 4.5, "Determination of boundary constraints"): a
//!   minimum-jerk rise from rest to the hit velocity v_c over the backswing `s_a`, constant
//!   velocity over `s_c` through the contact, the mirror-image fall after it. The quintic
//!   rise `v(t) = v_c (10 tau^3 - 15 tau^4 + 6 tau^5)` covers `s_a = v_c T / 2` with peak
//!   acceleration `15/8 v_c / T = 15/16 v_c^2 / s_a`, so the arm's acceleration limit
//!   `a_max` needs `s_a >= 15/16 v_c^2 / a_max`. The tip starts `tip_gap + s_a` behind the
//!   ball and must stay ahead of the bridge box (`+ tip_margin`), and the hand's travel
//!   `2 s_a + s_c` must lie within the arm's stroke `arm_travel`. The hit velocity follows
//!   from the impulse (cue mass M, ball mass m, tip restitution e):
//!   `p = (1 + e) M m / (M + m) v_c`;
//! * **the stiff body stands off the table** ("it has a stiff body which collides with the
//!   table if the white ball is placed too far away from any cushion"): the body box, whose
//!   front face is at most `body_offset` behind the ball (the arm's reach to the cue grip),
//!   does not overlap the table (playing surface plus rails).
//!
//! Hence the largest executable impulse [`RobotModel::max_impulse`]: the largest bridge
//! distance allowed gives the longest backswing, hence `v_c = sqrt(16/15 a_max s_a)`. The
//! box sizes and limits are our true-to-scale estimate of the drawing in Fig. 4.3 and of a
//! 7-DOF arm on a mobile platform (the numbers are not printed); all are fields of
//! [`RobotModel`].

use mimic_pool::TableGeometry;

use crate::geometry::unit;

/// How the robot's constraints enter the game (Sec. 4.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ConstraintMode {
    /// No kinematic constraints: every stroke is reachable.
    None,
    /// The planner knows the constraints; an unreachable stroke is a foul.
    WithoutRepositioning,
    /// The planner knows the constraints; when the robot cannot reach its stroke the cue
    /// ball is moved slightly (up to `reposition_radius`) to where it can.
    WithRepositioning,
    /// "Fake" model: planning ahead ignores the constraints (as if the robot could always
    /// reposition); the stroke played now is chosen among reachable ones, and an unreachable
    /// stroke is a foul. Reading chosen because the thesis' fake-model robot still wins
    /// 226-250 of 2400 games: a planner that ignored reach for the current stroke too would
    /// foul on almost every stroke under any restrictive reach model.
    FakeRepositioning,
}

impl ConstraintMode {
    /// Whether the planner restricts the strokes it plans ahead to reachable ones.
    pub fn planner_knows(self) -> bool {
        matches!(self, ConstraintMode::WithoutRepositioning | ConstraintMode::WithRepositioning)
    }
    /// Whether execution checks reachability.
    pub fn enforced(self) -> bool {
        !matches!(self, ConstraintMode::None)
    }
}

/// Bounding boxes of robot and table and the cue-motion limits (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotModel {
    /// Width of the rail band (cushion + wooden rail) outside the cushion noses.
    pub rail: f64,
    /// Largest distance from the cue-ball centre back to the bridge (end-effector box
    /// centre).
    pub bridge_max: f64,
    /// End-effector box (along the cue, across).
    pub ee_size: [f64; 2],
    /// Largest distance from the cue-ball centre back to the front face of the body box.
    pub body_offset: f64,
    /// Body box (along the cue, across).
    pub body_size: [f64; 2],
    /// Largest cue-ball displacement when repositioning.
    pub reposition_radius: f64,
    /// Gap between cue tip and ball before the backswing.
    pub tip_gap: f64,
    /// Clearance of the tip ahead of the bridge box at the end of the backswing.
    pub tip_margin: f64,
    /// Constant-velocity stretch through the contact.
    pub s_const: f64,
    /// Hand travel of the arm along the cue.
    pub arm_travel: f64,
    /// Cue acceleration limit of the arm, m/s^2.
    pub a_max: f64,
    /// Cue mass, kg.
    pub cue_mass: f64,
    /// Cue-ball mass, kg.
    pub ball_mass: f64,
    /// Cue-tip restitution.
    pub tip_restitution: f64,
    /// The impulse that [`ReachMap::reachable`] and theta_r refer to (the robot's softest
    /// planned stroke), N s.
    pub reference_impulse: f64,
}

impl Default for RobotModel {
    fn default() -> Self {
        Self {
            rail: 0.15,
            bridge_max: 0.45,
            ee_size: [0.10, 0.10],
            body_offset: 0.55,
            body_size: [0.50, 0.60],
            reposition_radius: 0.10,
            tip_gap: 0.01,
            tip_margin: 0.02,
            s_const: 0.02,
            arm_travel: 0.45,
            a_max: 10.0,
            cue_mass: 0.54,
            ball_mass: 0.17,
            tip_restitution: 0.8,
            reference_impulse: 0.17,
        }
    }
}

/// An oriented box: centre, unit axis along the cue, half sizes (along, across).
#[derive(Debug, Clone, Copy)]
struct OBox {
    c: [f64; 2],
    u: [f64; 2],
    h: [f64; 2],
}

impl OBox {
    fn corners(&self) -> [[f64; 2]; 4] {
        let v = [-self.u[1], self.u[0]];
        let mut out = [[0.0; 2]; 4];
        for (k, (s, t)) in [(1.0, 1.0), (1.0, -1.0), (-1.0, -1.0), (-1.0, 1.0)].into_iter().enumerate() {
            out[k] = [
                self.c[0] + s * self.h[0] * self.u[0] + t * self.h[1] * v[0],
                self.c[1] + s * self.h[0] * self.u[1] + t * self.h[1] * v[1],
            ];
        }
        out
    }
    /// Separating-axis test against the axis-aligned rectangle `[x0, x1] x [y0, y1]`.
    fn overlaps_rect(&self, x0: f64, x1: f64, y0: f64, y1: f64) -> bool {
        let cs = self.corners();
        let (mut bx0, mut bx1, mut by0, mut by1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in cs {
            bx0 = bx0.min(p[0]);
            bx1 = bx1.max(p[0]);
            by0 = by0.min(p[1]);
            by1 = by1.max(p[1]);
        }
        if bx1 < x0 || bx0 > x1 || by1 < y0 || by0 > y1 {
            return false;
        }
        // Box axes: project the rectangle's corners.
        let rect = [[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
        let v = [-self.u[1], self.u[0]];
        for (axis, h) in [(self.u, self.h[0]), (v, self.h[1])] {
            let c = axis[0] * self.c[0] + axis[1] * self.c[1];
            let (mut lo, mut hi) = (f64::MAX, f64::MIN);
            for p in rect {
                let s = axis[0] * p[0] + axis[1] * p[1];
                lo = lo.min(s);
                hi = hi.max(s);
            }
            if hi < c - h || lo > c + h {
                return false;
            }
        }
        true
    }
}

impl RobotModel {
    /// Impulse on the cue ball for cue velocity `v_c`: `(1 + e) M m / (M + m) v_c`.
    pub fn impulse_of_cue_speed(&self, v_c: f64) -> f64 {
        (1.0 + self.tip_restitution) * self.cue_mass * self.ball_mass / (self.cue_mass + self.ball_mass) * v_c
    }

    /// The planned cue motion for a stroke of `impulse` (see the module doc): (hit velocity
    /// v_c, shortest backswing s_a, duration of the quintic rise T = 2 s_a / v_c).
    pub fn cue_motion(&self, impulse: f64) -> (f64, f64, f64) {
        let v_c = impulse / self.impulse_of_cue_speed(1.0);
        let s_a = 15.0 / 16.0 * v_c * v_c / self.a_max;
        (v_c, s_a, 2.0 * s_a / v_c.max(1e-12))
    }

    /// Cue-tip position along the stroke line at time `t` of the quintic rise (0 at the start
    /// of the backswing, `s_a` at the contact, `t` in [0, T]) and its velocity.
    pub fn rise(&self, impulse: f64, t: f64) -> (f64, f64) {
        let (v_c, s_a, big_t) = self.cue_motion(impulse);
        let tau = (t / big_t).clamp(0.0, 1.0);
        // pos: the integral of vel, v_c T (10/4 tau^4 - 3 tau^5 + tau^6) = s_a (5 tau^4 -
        // 6 tau^5 + 2 tau^6).
        let pos = s_a * (5.0 * tau.powi(4) - 6.0 * tau.powi(5) + 2.0 * tau.powi(6));
        let vel = v_c * (10.0 * tau.powi(3) - 15.0 * tau.powi(4) + 6.0 * tau.powi(5));
        (pos, vel)
    }

    /// The largest impulse the robot can give the cue ball at `cue` in direction `theta`
    /// (0: not executable at all).
    pub fn max_impulse(&self, g: &TableGeometry, cue: [f64; 2], theta: f64) -> f64 {
        let u = unit(theta);
        let (x0, x1, y0, y1) = (-self.rail, g.length + self.rail, -self.rail, g.width + self.rail);
        let back = self.body_offset + 0.5 * self.body_size[0];
        let body = OBox { c: [cue[0] - back * u[0], cue[1] - back * u[1]], u, h: [0.5 * self.body_size[0], 0.5 * self.body_size[1]] };
        if body.overlaps_rect(x0, x1, y0, y1) {
            return 0.0;
        }
        // The largest bridge distance with the hand on the rail band: the box centre as far
        // back as the rail band and the bridge allow (further in only comes closer to the
        // cloth), clear of the cloth.
        let d_b = ray_exit(cue, [-u[0], -u[1]], x0, x1, y0, y1).min(self.bridge_max);
        let ee = OBox { c: [cue[0] - d_b * u[0], cue[1] - d_b * u[1]], u, h: [0.5 * self.ee_size[0], 0.5 * self.ee_size[1]] };
        if ee.overlaps_rect(0.0, g.length, 0.0, g.width) {
            return 0.0;
        }
        let s_a = (d_b - 0.5 * self.ee_size[0] - self.tip_gap - self.tip_margin).min(0.5 * (self.arm_travel - self.s_const));
        if s_a <= 0.0 {
            return 0.0;
        }
        self.impulse_of_cue_speed((16.0 / 15.0 * self.a_max * s_a).sqrt())
    }

    /// Whether the robot can play a stroke of `impulse` at `cue` in direction `theta` (exact).
    pub fn feasible(&self, g: &TableGeometry, cue: [f64; 2], theta: f64, impulse: f64) -> bool {
        self.max_impulse(g, cue, theta) >= impulse
    }

    /// Whether the robot can shoot at `cue` in direction `theta` with the reference impulse.
    pub fn reachable(&self, g: &TableGeometry, cue: [f64; 2], theta: f64) -> bool {
        self.feasible(g, cue, theta, self.reference_impulse)
    }
}

/// Distance along `dir` (unit) from `p` (inside the rectangle) to its edge.
fn ray_exit(p: [f64; 2], dir: [f64; 2], x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let mut t = f64::INFINITY;
    for (pc, d, lo, hi) in [(p[0], dir[0], x0, x1), (p[1], dir[1], y0, y1)] {
        if d > 1e-12 {
            t = t.min((hi - pc) / d);
        } else if d < -1e-12 {
            t = t.min((lo - pc) / d);
        }
    }
    t.max(0.0)
}

/// Directions per cell of a [`ReachMap`].
pub const N_DIR: usize = 360;

/// Impulse resolution of a [`ReachMap`], N s.
pub const IMPULSE_STEP: f64 = 0.005;

/// The largest executable impulse precomputed on a grid: `N_DIR` direction bins per cell of
/// side `cell` (m), nearest-cell lookup, the impulse rounded down to [`IMPULSE_STEP`]. Built
/// once, shared read-only by all planners.
#[derive(Debug, Clone)]
pub struct ReachMap {
    pub model: RobotModel,
    geometry: TableGeometry,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell and direction bin, the largest impulse in units of IMPULSE_STEP.
    p_max: Vec<u8>,
}

impl ReachMap {
    /// Evaluates `model` at the centre of every `cell`-sized cell and direction bin.
    pub fn new(model: RobotModel, g: &TableGeometry, cell: f64) -> Self {
        let nx = (g.length / cell).ceil() as usize;
        let ny = (g.width / cell).ceil() as usize;
        let mut p_max = vec![0u8; nx * ny * N_DIR];
        for iy in 0..ny {
            for ix in 0..nx {
                let c = [(ix as f64 + 0.5) * cell, (iy as f64 + 0.5) * cell];
                for k in 0..N_DIR {
                    let p = model.max_impulse(g, c, Self::bin_angle(k));
                    p_max[(iy * nx + ix) * N_DIR + k] = (p / IMPULSE_STEP).floor().clamp(0.0, 255.0) as u8;
                }
            }
        }
        Self { model, geometry: *g, cell, nx, ny, p_max }
    }

    fn bin_angle(k: usize) -> f64 {
        (k as f64 + 0.5) * std::f64::consts::TAU / N_DIR as f64
    }

    fn cell_of(&self, p: [f64; 2]) -> usize {
        let ix = ((p[0] / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let iy = ((p[1] / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        iy * self.nx + ix
    }

    fn bin_of(theta: f64) -> usize {
        let t = theta.rem_euclid(std::f64::consts::TAU);
        ((t / std::f64::consts::TAU * N_DIR as f64) as usize).min(N_DIR - 1)
    }

    /// The largest executable impulse at `cue` in direction `theta` (0: none), N s.
    pub fn max_impulse(&self, cue: [f64; 2], theta: f64) -> f64 {
        self.p_max[self.cell_of(cue) * N_DIR + Self::bin_of(theta)] as f64 * IMPULSE_STEP
    }

    /// Whether a stroke of `impulse` in direction `theta` is executable from the cell of `cue`.
    pub fn feasible(&self, cue: [f64; 2], theta: f64, impulse: f64) -> bool {
        self.max_impulse(cue, theta) + 1e-12 >= impulse
    }

    /// Whether direction `theta` is executable from the cell of `cue` with the model's
    /// reference impulse.
    pub fn reachable(&self, cue: [f64; 2], theta: f64) -> bool {
        self.feasible(cue, theta, self.model.reference_impulse)
    }

    /// theta_r: the measure of the directions executable at `cue` with the reference
    /// impulse, rad (2 pi: any direction).
    pub fn theta_r(&self, cue: [f64; 2]) -> f64 {
        let c = self.cell_of(cue) * N_DIR;
        let q = self.model.reference_impulse - 1e-12;
        let n = self.p_max[c..c + N_DIR].iter().filter(|&&v| v as f64 * IMPULSE_STEP >= q).count();
        n as f64 * std::f64::consts::TAU / N_DIR as f64
    }

    /// Grid size (nx, ny) and cell side.
    pub fn grid(&self) -> (usize, usize, f64) {
        (self.nx, self.ny, self.cell)
    }

    /// Table geometry the map was built for.
    pub fn geometry(&self) -> &TableGeometry {
        &self.geometry
    }

    /// Nearest cue position within the model's repositioning radius (rings of 1 cm) from
    /// which `theta_of(pos)` is reachable and `free(pos)` holds.
    pub fn reposition(
        &self,
        cue: [f64; 2],
        mut theta_of: impl FnMut([f64; 2]) -> Option<f64>,
        mut free: impl FnMut([f64; 2]) -> bool,
    ) -> Option<([f64; 2], f64)> {
        let step = 0.01;
        let rings = (self.model.reposition_radius / step).round() as usize;
        for i in 1..=rings {
            let r = i as f64 * step;
            let n = (std::f64::consts::TAU * r / step).ceil().max(8.0) as usize;
            for k in 0..n {
                let a = k as f64 * std::f64::consts::TAU / n as f64;
                let p = [cue[0] + r * a.cos(), cue[1] + r * a.sin()];
                if !free(p) {
                    continue;
                }
                if let Some(th) = theta_of(p)
                    && self.reachable(p, th)
                {
                    return Some((p, th));
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn middle_of_the_table_is_unreachable_and_the_rail_region_is_not() {
        let g = TableGeometry::default();
        let m = RobotModel::default();
        let map = ReachMap::new(m, &g, 0.02);
        // Table centre: the body would stand on the table in every direction.
        assert_eq!(map.theta_r([1.27, 0.635]), 0.0);
        // 0.3 m from the bottom cushion, shooting away from it (+y) works; towards it not.
        assert!(m.reachable(&g, [1.0, 0.3], std::f64::consts::FRAC_PI_2));
        assert!(!m.reachable(&g, [1.0, 0.3], -std::f64::consts::FRAC_PI_2));
        let tr = map.theta_r([1.0, 0.3]);
        assert!(tr > 0.3 && tr < std::f64::consts::PI, "theta_r {tr}");
        // Against the bottom cushion, shooting straight out (+y): the hand rests on the rail
        // band, its centre at most 0.03 + 0.15 = 0.18 m behind the ball, which leaves a
        // backswing of 0.18 - 0.05 - 0.01 - 0.02 = 0.10 m: v_c = sqrt(16/15 * 10 * 0.10) =
        // 1.033 m/s, p = 1.8 * 0.54 * 0.17 / 0.71 * v_c = 0.240 N s. A soft stroke fits, a
        // hard one does not ("problems if the white ball is placed too close to the cushion").
        let p = m.max_impulse(&g, [1.0, 0.03], std::f64::consts::FRAC_PI_2);
        assert!((p - 0.2404).abs() < 1e-3, "{p}");
        assert!(m.feasible(&g, [1.0, 0.03], std::f64::consts::FRAC_PI_2, 0.17));
        assert!(!m.feasible(&g, [1.0, 0.03], std::f64::consts::FRAC_PI_2, 0.30));
        // Further out the bridge is limited by bridge_max = 0.45 m and the arm's stroke:
        // s_a = min(0.45 - 0.08, (0.45 - 0.02) / 2) = 0.215 m.
        let far = m.max_impulse(&g, [1.0, 0.3], std::f64::consts::FRAC_PI_2);
        assert!((far - m.impulse_of_cue_speed((16.0 / 15.0 * 10.0 * 0.215f64).sqrt())).abs() < 1e-9, "{far}");
        // The quintic rise ends at the contact with the hit velocity and no acceleration.
        let (v_c, s_a, big_t) = m.cue_motion(0.3);
        let (pos, vel) = m.rise(0.3, big_t);
        assert!((pos - s_a).abs() < 1e-12 && (vel - v_c).abs() < 1e-12);
        assert!((m.impulse_of_cue_speed(v_c) - 0.3).abs() < 1e-12);
        // Its peak acceleration (at T / 2) is the arm's limit for the shortest backswing.
        let h = 1e-6;
        let acc = (m.rise(0.3, 0.5 * big_t + h).1 - m.rise(0.3, 0.5 * big_t - h).1) / (2.0 * h);
        assert!((acc - m.a_max).abs() < 1e-3, "{acc}");
    }

    #[test]
    fn map_agrees_with_the_exact_test_at_cell_centres() {
        let g = TableGeometry::default();
        let m = RobotModel::default();
        let map = ReachMap::new(m, &g, 0.05);
        let (nx, ny, cell) = map.grid();
        let mut checked = 0;
        for iy in 0..ny {
            for ix in 0..nx {
                let c = [(ix as f64 + 0.5) * cell, (iy as f64 + 0.5) * cell];
                for k in (0..N_DIR).step_by(17) {
                    let th = ReachMap::bin_angle(k);
                    assert_eq!(map.reachable(c, th), m.reachable(&g, c, th));
                    let exact = m.max_impulse(&g, c, th);
                    assert!(map.max_impulse(c, th) <= exact + 1e-12 && map.max_impulse(c, th) > exact - IMPULSE_STEP - 1e-12);
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000);
    }
}
