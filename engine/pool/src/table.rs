//! The table, its balls, the stroke and the shot outcome: the contract between the table
//! simulators (Rust physics, pymunk through the adapter) and the strategist.
//!
//! Coordinates: origin at the lower-left corner of the playing surface (cushion noses),
//! x along the long side (0..length), y along the short side (0..width), z up. SI units.

use serde::{Deserialize, Serialize};

/// Ball number: 0 is the cue ball, 1-7 solids, 8 the black, 9-15 stripes.
pub type BallId = u8;

/// Number of balls in 8-ball (cue ball included).
pub const N_BALLS: usize = 16;

/// Geometry of the table and balls (defaults: a 9-ft table, WPA sizes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TableGeometry {
    /// Playing length between cushion noses, m (9 ft: 2.54).
    pub length: f64,
    /// Playing width between cushion noses, m (9 ft: 1.27).
    pub width: f64,
    /// Ball radius, m (57.15 mm diameter).
    pub ball_radius: f64,
    /// Ball mass, kg.
    pub ball_mass: f64,
    /// Corner pocket mouth width, m (WPA: 4.5 to 4.625 in).
    pub corner_mouth: f64,
    /// Side pocket mouth width, m (WPA: 5 to 5.125 in).
    pub side_mouth: f64,
}

impl Default for TableGeometry {
    fn default() -> Self {
        Self { length: 2.54, width: 1.27, ball_radius: 0.028575, ball_mass: 0.17, corner_mouth: 0.116, side_mouth: 0.129 }
    }
}

/// The six pockets, numbered counter-clockwise from the lower-left corner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Pocket {
    BottomLeft,
    BottomSide,
    BottomRight,
    TopRight,
    TopSide,
    TopLeft,
}

impl Pocket {
    /// All pockets in numbering order.
    pub const ALL: [Pocket; 6] =
        [Pocket::BottomLeft, Pocket::BottomSide, Pocket::BottomRight, Pocket::TopRight, Pocket::TopSide, Pocket::TopLeft];

    /// Index 0..6 in [`Pocket::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Centre of the pocket mouth on the cushion-nose rectangle, m.
    pub fn mouth_centre(self, g: &TableGeometry) -> [f64; 2] {
        match self {
            Pocket::BottomLeft => [0.0, 0.0],
            Pocket::BottomSide => [0.5 * g.length, 0.0],
            Pocket::BottomRight => [g.length, 0.0],
            Pocket::TopRight => [g.length, g.width],
            Pocket::TopSide => [0.5 * g.length, g.width],
            Pocket::TopLeft => [0.0, g.width],
        }
    }
}

/// Motion state of a ball (thesis Fig. C.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BallMotion {
    /// At rest on the table.
    Stationary,
    /// Contact point slides on the cloth (velocity-dependent sliding friction).
    Sliding,
    /// Rolling without slip (rolling friction).
    Rolling,
    /// Only spinning about the vertical axis (spin decay (C.1)).
    Spinning,
    /// In a pocket, off the table.
    Pocketed(Pocket),
}

/// One ball: centre position, velocity and angular velocity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ball {
    /// Centre position (x, y), m.
    pub pos: [f64; 2],
    /// Centre velocity (x, y), m/s.
    pub vel: [f64; 2],
    /// Angular velocity (x, y, z), rad/s.
    pub spin: [f64; 3],
    /// Motion state.
    pub motion: BallMotion,
}

impl Ball {
    /// A ball at rest at `pos`.
    pub fn at_rest(pos: [f64; 2]) -> Self {
        Self { pos, vel: [0.0; 2], spin: [0.0; 3], motion: BallMotion::Stationary }
    }

    /// A pocketed ball (off the table); `pos` keeps where it dropped.
    pub fn pocketed(pos: [f64; 2], pocket: Pocket) -> Self {
        Self { pos, vel: [0.0; 2], spin: [0.0; 3], motion: BallMotion::Pocketed(pocket) }
    }

    /// Whether the ball is still on the table.
    pub fn on_table(&self) -> bool {
        !matches!(self.motion, BallMotion::Pocketed(_))
    }
}

/// All sixteen balls (index = [`BallId`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TableState {
    pub balls: [Ball; N_BALLS],
}

/// A cue stroke (thesis App. C, "Stroke").
///
/// The cue transfers the impulse `impulse` (N s) in the table plane; the contact point A is
/// given by `alpha` (displacement along the ball's y axis, side spin), `beta` (along z, top or
/// back spin) and `gamma` (angle between the z axis and the cue); the whole stroke is rotated
/// by `psi` about the vertical axis (psi = 0 shoots along +x).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stroke {
    /// Impulse magnitude, N s.
    pub impulse: f64,
    /// Stroke direction on the table, rad (0 = +x, counter-clockwise).
    pub psi: f64,
    /// Contact-point angle for side spin, rad.
    pub alpha: f64,
    /// Contact-point angle for top/back spin, rad.
    pub beta: f64,
    /// Cue elevation angle from the z axis, rad (pi/2 = level cue).
    pub gamma: f64,
}

impl Stroke {
    /// A centre-ball, level stroke of `impulse` in direction `psi`.
    pub fn centre(impulse: f64, psi: f64) -> Self {
        Self { impulse, psi, alpha: 0.0, beta: 0.0, gamma: std::f64::consts::FRAC_PI_2 }
    }
}

/// One thing that happened during a shot, with its time after the stroke (s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum ShotEvent {
    /// Two balls touched.
    BallBall { t: f64, a: BallId, b: BallId },
    /// A ball touched a cushion.
    Cushion { t: f64, ball: BallId },
    /// A ball dropped into a pocket.
    Pocketed { t: f64, ball: BallId, pocket: Pocket },
}

/// Final table and the events of a shot, in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct ShotOutcome {
    /// Balls at rest after the shot (pocketed ones marked).
    pub final_state: TableState,
    /// Events in time order.
    pub events: Vec<ShotEvent>,
    /// Time until every ball rested, s.
    pub duration: f64,
}

impl ShotOutcome {
    /// The first object ball the cue ball touched, if any.
    pub fn first_hit(&self) -> Option<BallId> {
        self.events.iter().find_map(|e| match *e {
            ShotEvent::BallBall { a: 0, b, .. } => Some(b),
            ShotEvent::BallBall { a, b: 0, .. } => Some(a),
            _ => None,
        })
    }

    /// Balls pocketed during the shot, in order.
    pub fn pocketed(&self) -> impl Iterator<Item = (BallId, Pocket)> + '_ {
        self.events.iter().filter_map(|e| match *e {
            ShotEvent::Pocketed { ball, pocket, .. } => Some((ball, pocket)),
            _ => None,
        })
    }

    /// Whether any ball touched a cushion after the first ball-ball contact (the "rail"
    /// requirement of a legal shot).
    pub fn rail_after_contact(&self) -> bool {
        let mut contact = false;
        for e in &self.events {
            match e {
                ShotEvent::BallBall { .. } => contact = true,
                ShotEvent::Cushion { .. } if contact => return true,
                _ => {}
            }
        }
        false
    }
}

/// A table simulator: from a resting table and a stroke, the shot's outcome.
///
/// Implementations must be deterministic and `Sync` so the strategist can evaluate many
/// strokes in parallel.
pub trait ShotSimulator: Sync {
    /// Geometry the simulator uses.
    fn geometry(&self) -> &TableGeometry;
    /// Simulates one stroke of the cue ball from `state` until every ball rests.
    fn simulate(&self, state: &TableState, stroke: &Stroke) -> crate::Result<ShotOutcome>;
}

/// Gap left between neighbouring balls of the rack, m (a real rack is never perfectly tight;
/// with exactly touching balls every contact of the break would start at zero distance).
pub const RACK_GAP: f64 = 1e-4;

impl TableGeometry {
    /// Head string x (a quarter of the length from the head rail), m.
    pub fn head_string(&self) -> f64 {
        0.25 * self.length
    }

    /// Foot spot (apex of the rack), m.
    pub fn foot_spot(&self) -> [f64; 2] {
        [0.75 * self.length, 0.5 * self.width]
    }
}

impl TableState {
    /// A table with only the cue ball, at `cue`, every other ball pocketed.
    pub fn cue_only(cue: [f64; 2]) -> Self {
        let mut balls = [Ball::pocketed([0.0, 0.0], Pocket::BottomLeft); N_BALLS];
        balls[0] = Ball::at_rest(cue);
        Self { balls }
    }

    /// The standard 8-ball rack on `g`: apex ball 1 on the foot spot, the triangle opening
    /// towards the foot rail, the 8 in the middle of the third row, a solid and a stripe in
    /// the two back corners, [`RACK_GAP`] between neighbours; the cue ball behind the head
    /// string at (0.2 length, width / 2).
    ///
    /// Rows from the apex: 1 | 9 2 | 10 8 3 | 11 4 12 5 | 6 13 14 7 15.
    pub fn rack(g: &TableGeometry) -> Self {
        Self::rack_with_cue(g, [0.2 * g.length, 0.5 * g.width])
    }

    /// [`TableState::rack`] with the cue ball at `cue`.
    pub fn rack_with_cue(g: &TableGeometry, cue: [f64; 2]) -> Self {
        const ROWS: [&[BallId]; 5] = [&[1], &[9, 2], &[10, 8, 3], &[11, 4, 12, 5], &[6, 13, 14, 7, 15]];
        let d = 2.0 * g.ball_radius + RACK_GAP;
        let dx = d * 3f64.sqrt() / 2.0;
        let [x0, y0] = g.foot_spot();
        let mut s = Self::cue_only(cue);
        for (row, ids) in ROWS.iter().enumerate() {
            for (k, &id) in ids.iter().enumerate() {
                let y = y0 + (k as f64 - 0.5 * row as f64) * d;
                s.balls[id as usize] = Ball::at_rest([x0 + row as f64 * dx, y]);
            }
        }
        s
    }

    /// Balls still on the table.
    pub fn on_table(&self) -> impl Iterator<Item = (BallId, &Ball)> + '_ {
        self.balls.iter().enumerate().filter(|(_, b)| b.on_table()).map(|(i, b)| (i as BallId, b))
    }
}
