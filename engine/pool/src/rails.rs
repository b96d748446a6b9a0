//! Cushions, pocket jaws and pocket mouths of the table, derived from [`TableGeometry`].
//!
//! The cushion noses are the rectangle `[0, length] x [0, width]`. Each pocket cuts a gap into
//! them: a side pocket a gap of `side_mouth` centred on the long rail; a corner pocket a gap of
//! `corner_mouth / sqrt 2` on both rails from the corner, so that the straight mouth line
//! between its two jaw points is `corner_mouth` wide. A ball's centre touches a cushion at
//! distance `r_B` from its nose line (where the nose exists) and a jaw at distance `r_B` from the
//! jaw point; it drops when its centre crosses the mouth line between the jaws.

use crate::table::{Pocket, TableGeometry};

/// One cushion nose line `n . x = c` with inward unit normal `n`, and the intervals of the
/// along-rail coordinate where the cushion exists.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cushion {
    pub n: [f64; 2],
    pub c: f64,
    /// Along-rail coordinate index (0 = x, 1 = y).
    pub along: usize,
    /// Up to two intervals [lo, hi] of the along coordinate with cushion.
    pub spans: [[f64; 2]; 2],
    pub n_spans: usize,
}

impl Cushion {
    /// Whether the along-rail coordinate `s` lies on the cushion.
    pub fn covers(&self, s: f64) -> bool {
        self.spans[..self.n_spans].iter().any(|&[lo, hi]| s >= lo && s <= hi)
    }
}

/// A pocket mouth line `n . x = c` (n towards the table) between two jaws, and the
/// along-line interval a crossing must fall in (side pockets; corners accept every crossing
/// because the cushions leave no other way to reach their line).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Mouth {
    pub pocket: Pocket,
    pub n: [f64; 2],
    pub c: f64,
    /// For side pockets: x interval of the gap.
    pub gap: Option<[f64; 2]>,
}

/// Everything a ball can hit or fall into.
#[derive(Debug, Clone)]
pub(crate) struct Rails {
    pub cushions: [Cushion; 4],
    pub jaws: [[f64; 2]; 12],
    pub mouths: [Mouth; 6],
}

impl Rails {
    pub fn new(g: &TableGeometry) -> Self {
        let (l, w) = (g.length, g.width);
        let d = g.corner_mouth / std::f64::consts::SQRT_2;
        let s = 0.5 * g.side_mouth;
        let long = |c: f64, n: [f64; 2]| Cushion { n, c, along: 0, spans: [[d, 0.5 * l - s], [0.5 * l + s, l - d]], n_spans: 2 };
        let short = |c: f64, n: [f64; 2]| Cushion { n, c, along: 1, spans: [[d, w - d], [0.0, 0.0]], n_spans: 1 };
        let cushions = [
            long(0.0, [0.0, 1.0]),  // bottom: y = 0
            long(-w, [0.0, -1.0]),  // top: -y = -w
            short(0.0, [1.0, 0.0]), // left: x = 0
            short(-l, [-1.0, 0.0]), // right: -x = -l
        ];
        let jaws = [
            [d, 0.0],
            [0.0, d],
            [l - d, 0.0],
            [l, d],
            [l - d, w],
            [l, w - d],
            [d, w],
            [0.0, w - d],
            [0.5 * l - s, 0.0],
            [0.5 * l + s, 0.0],
            [0.5 * l - s, w],
            [0.5 * l + s, w],
        ];
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // Corner mouth lines: through the two jaws, e.g. bottom-left x + y = d.
        let mouths = [
            Mouth { pocket: Pocket::BottomLeft, n: [h, h], c: h * d, gap: None },
            Mouth { pocket: Pocket::BottomSide, n: [0.0, 1.0], c: 0.0, gap: Some([0.5 * l - s, 0.5 * l + s]) },
            Mouth { pocket: Pocket::BottomRight, n: [-h, h], c: h * (d - l), gap: None },
            Mouth { pocket: Pocket::TopRight, n: [-h, -h], c: h * (d - l - w), gap: None },
            Mouth { pocket: Pocket::TopSide, n: [0.0, -1.0], c: -w, gap: Some([0.5 * l - s, 0.5 * l + s]) },
            Mouth { pocket: Pocket::TopLeft, n: [h, -h], c: h * (d - w), gap: None },
        ];
        Self { cushions, jaws, mouths }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mouth_lines_pass_through_their_jaws_and_have_the_mouth_width() {
        let g = TableGeometry::default();
        let r = Rails::new(&g);
        let on = |m: &Mouth, p: [f64; 2]| (m.n[0] * p[0] + m.n[1] * p[1] - m.c).abs() < 1e-12;
        let corners = [(0, [0, 1]), (2, [2, 3]), (3, [4, 5]), (5, [6, 7])];
        for (mi, [a, b]) in corners {
            let m = &r.mouths[mi];
            assert!(on(m, r.jaws[a]) && on(m, r.jaws[b]), "{:?}", m.pocket);
            let width = (r.jaws[a][0] - r.jaws[b][0]).hypot(r.jaws[a][1] - r.jaws[b][1]);
            assert!((width - g.corner_mouth).abs() < 1e-12);
            // The table centre is on the positive side.
            assert!(m.n[0] * 0.5 * g.length + m.n[1] * 0.5 * g.width - m.c > 0.0);
        }
        assert!((r.jaws[9][0] - r.jaws[8][0] - g.side_mouth).abs() < 1e-12);
    }
}
