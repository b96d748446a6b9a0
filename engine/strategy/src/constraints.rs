//! The robot's kinematic constraints at the table (Sec. 4.5, Fig. 4.3): a bounding-box model
//! of robot and table gives, for each cue-ball position, the stroke directions theta the robot
//! can execute, and their measure theta_r in [0, 2 pi].
//!
//! Two boxes move with a stroke in direction theta (unit vector u) at cue-ball centre c:
//! * the bridge end effector, centred `ee_offset` behind the ball (`c - ee_offset u`), which
//!   must not rest on the cushion/rail band: it lies wholly over the cloth or wholly outside
//!   the table ("its right EE does not lie on the table but on the cushion");
//! * the stiff body, from `body_offset` behind the ball backwards, which must not overlap the
//!   table (playing surface plus rails): "it has a stiff body which collides with the table if
//!   the white ball is placed too far away from any cushion".
//!
//! The box sizes are our true-to-scale estimate of the drawing in Fig. 4.3 (the numbers are not
//! printed); all are fields of [`RobotModel`].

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

/// Bounding boxes of robot and table, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RobotModel {
    /// Width of the rail band (cushion + wooden rail) outside the cushion noses.
    pub rail: f64,
    /// Distance from the cue-ball centre back to the end-effector box centre.
    pub ee_offset: f64,
    /// End-effector box (along the cue, across).
    pub ee_size: [f64; 2],
    /// Distance from the cue-ball centre back to the front face of the body box.
    pub body_offset: f64,
    /// Body box (along the cue, across).
    pub body_size: [f64; 2],
    /// Largest cue-ball displacement when repositioning.
    pub reposition_radius: f64,
}

impl Default for RobotModel {
    fn default() -> Self {
        Self { rail: 0.15, ee_offset: 0.22, ee_size: [0.10, 0.10], body_offset: 0.55, body_size: [0.50, 0.60], reposition_radius: 0.10 }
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
    fn inside_rect(&self, x0: f64, x1: f64, y0: f64, y1: f64) -> bool {
        self.corners().iter().all(|p| p[0] >= x0 && p[0] <= x1 && p[1] >= y0 && p[1] <= y1)
    }
}

impl RobotModel {
    /// Whether the robot can shoot the cue ball at `cue` in direction `theta` (exact test).
    pub fn reachable(&self, g: &TableGeometry, cue: [f64; 2], theta: f64) -> bool {
        let u = unit(theta);
        let ee = OBox {
            c: [cue[0] - self.ee_offset * u[0], cue[1] - self.ee_offset * u[1]],
            u,
            h: [0.5 * self.ee_size[0], 0.5 * self.ee_size[1]],
        };
        let back = self.body_offset + 0.5 * self.body_size[0];
        let body = OBox { c: [cue[0] - back * u[0], cue[1] - back * u[1]], u, h: [0.5 * self.body_size[0], 0.5 * self.body_size[1]] };
        let (x0, x1, y0, y1) = (-self.rail, g.length + self.rail, -self.rail, g.width + self.rail);
        let ee_ok = ee.inside_rect(0.0, g.length, 0.0, g.width) || !ee.overlaps_rect(x0, x1, y0, y1);
        ee_ok && !body.overlaps_rect(x0, x1, y0, y1)
    }
}

/// Directions per cell of a [`ReachMap`].
pub const N_DIR: usize = 360;

/// The reachable directions precomputed on a grid: `N_DIR` direction bins per cell of side
/// `cell` (m), nearest-cell lookup. Built once, shared read-only by all planners.
#[derive(Debug, Clone)]
pub struct ReachMap {
    pub model: RobotModel,
    geometry: TableGeometry,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell, N_DIR bits.
    bits: Vec<[u64; N_DIR.div_ceil(64)]>,
}

impl ReachMap {
    /// Evaluates `model` at the centre of every `cell`-sized cell and direction bin.
    pub fn new(model: RobotModel, g: &TableGeometry, cell: f64) -> Self {
        let nx = (g.length / cell).ceil() as usize;
        let ny = (g.width / cell).ceil() as usize;
        let mut bits = vec![[0u64; N_DIR.div_ceil(64)]; nx * ny];
        for iy in 0..ny {
            for ix in 0..nx {
                let c = [(ix as f64 + 0.5) * cell, (iy as f64 + 0.5) * cell];
                let b = &mut bits[iy * nx + ix];
                for k in 0..N_DIR {
                    if model.reachable(g, c, Self::bin_angle(k)) {
                        b[k / 64] |= 1 << (k % 64);
                    }
                }
            }
        }
        Self { model, geometry: *g, cell, nx, ny, bits }
    }

    fn bin_angle(k: usize) -> f64 {
        (k as f64 + 0.5) * std::f64::consts::TAU / N_DIR as f64
    }

    fn cell_of(&self, p: [f64; 2]) -> usize {
        let ix = ((p[0] / self.cell).floor().max(0.0) as usize).min(self.nx - 1);
        let iy = ((p[1] / self.cell).floor().max(0.0) as usize).min(self.ny - 1);
        iy * self.nx + ix
    }

    /// Whether direction `theta` is reachable from the cell of `cue`.
    pub fn reachable(&self, cue: [f64; 2], theta: f64) -> bool {
        let t = theta.rem_euclid(std::f64::consts::TAU);
        let k = ((t / std::f64::consts::TAU * N_DIR as f64) as usize).min(N_DIR - 1);
        self.bits[self.cell_of(cue)][k / 64] >> (k % 64) & 1 == 1
    }

    /// theta_r: the measure of the reachable directions at `cue`, rad (2 pi: any direction).
    pub fn theta_r(&self, cue: [f64; 2]) -> f64 {
        let n: u32 = self.bits[self.cell_of(cue)].iter().map(|w| w.count_ones()).sum();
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
        // Against the cushion, shooting straight out: the end effector sits on the rail.
        assert!(!m.reachable(&g, [1.0, 0.03], std::f64::consts::FRAC_PI_2));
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
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000);
    }
}
