//! The hand trajectories of bin-the-litter (thesis Sec. 2.10.2), planned once at build time.
//!
//! 1. **Imitation** (Sec. 2.7): each hand's demonstration is fitted to the robot and the scene
//!    by multiresolution LTE — support points, ARAP on them, Laplacian reconstruction per
//!    segment — with positional pins at the start and end (the robot's hands), and at the
//!    grasp / release instants (the scene's grips).
//! 2. **Adaptation** (the thesis' "adaptation run"), from the imitation: (a) every pin is
//!    re-solved by LTE (2.4) with the bag's grips raised by `bag_raise`; (b) while the bag is
//!    held (`grasp_bag..=release_bag`) both hands are deformed together by the cooperative
//!    scheme of Sec. 2.8, coupling rows `omega_c (p_l - p_r) = omega_c (p_l^imi - p_r^imi)`
//!    keeping the imitation's hand offsets, ends pinned with `omega`; (c) while the bin is
//!    carried (`grasp_bin..=release_bin`) the left hand's path is pushed around the book by
//!    the low-weighted force field of Sec. 2.9.2 ((2.32), parameters of Table 2.3). The
//!    obstacle for the hand point is the book's box grown by the bin hanging below the hand
//!    (Minkowski sum of two axis-aligned boxes), so the bin clears the book.
//!
//! 3. **Smoothing** (both runs): the multiresolution reconstruction joins its segments at the
//!    support points with continuous position but not acceleration, and the force field leaves
//!    sub-millimetre jitter; the thesis reports continuous velocity and acceleration
//!    (Fig. 2.25). Each final path is convolved with a Gaussian (sigma `smoothing`), then
//!    re-pinned by LTE (2.4) with the third-order finite-difference operator (2.6)-(2.10) on the
//!    smoothed path as the reference, so the pins hold again and the correction is smooth up to
//!    the third derivative. The cooperative offsets survive: the same linear filter acts on both
//!    hands, and the re-pinning corrections are sub-millimetre.
//!
//! Reading: the thesis does not say how the three adaptations are combined; we apply them in
//! this order, each on the result of the previous one, segment by segment (the segments share
//! their pinned end points, so the result stays continuous).

use super::BinLitterError;
use super::demo::Demo;
use mimic_lte::multires::{MultiresOptions, Reconstruction, multires};
use mimic_lte::{CoopProblem, LteProblem, LteSolver, Operator, OperatorSpec, Trajectory};
use mimic_plan::Obstacle;
use mimic_plan::field::{FieldParams, avoid};

/// The scene numbers the plan is pinned to (metres, world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub l_start: [f64; 3],
    pub r_start: [f64; 3],
    /// Left-hand grip on the bin's handle on the low stand, and after placing it on the table.
    pub handle_stand: [f64; 3],
    pub handle_table: [f64; 3],
    /// The bag's grips (imitation run).
    pub bag_l: [f64; 3],
    pub bag_r: [f64; 3],
    /// Where the hands hold the bag over the bin (released there).
    pub dump_l: [f64; 3],
    pub dump_r: [f64; 3],
    /// The bin's box relative to the handle grip: centre offset and half extents.
    pub bin_offset: [f64; 3],
    pub bin_half: [f64; 3],
    /// The book (adaptation run): box centre and half extents.
    pub book_center: [f64; 3],
    pub book_half: [f64; 3],
}

/// What the adaptation changes.
#[derive(Debug, Clone, PartialEq)]
pub struct Adaptation {
    /// Height the bag is raised by (thesis: about 0.40 m).
    pub bag_raise: f64,
    /// Whether the book is on the table.
    pub book: bool,
}

/// LTE settings.
#[derive(Debug, Clone, PartialEq)]
pub struct LteSettings {
    pub support_points: usize,
    /// How the points between support points are rebuilt (Sec. 2.7).
    pub reconstruction: Reconstruction,
    /// Weight of the positional constraints `omega` (Table 2.3: 1e6).
    pub omega: f64,
    /// Coupling weight `omega_c` (Table 2.3: 1e4).
    pub omega_c: f64,
    /// Gaussian smoothing of the final paths: sigma in seconds of the demonstration (0: off).
    pub smoothing: f64,
    pub field: FieldParams,
}

/// Both runs' hand trajectories, row-major `(n, 3)`, `[left, right]`.
#[derive(Debug, Clone)]
pub struct Plans {
    pub imitation: [Vec<f64>; 2],
    pub adapted: [Vec<f64>; 2],
    /// Force-field iterations used (0 without the book).
    pub field_iterations: usize,
    /// Clearance of the planned bin (left hand + bin box) to the book, imitation and adapted.
    pub planned_clearance: (f64, f64),
    /// Peak acceleration of the adapted plan (demonstration time, m/s^2; second differences of
    /// the samples): left, right before the smoothing pass, left, right after.
    pub peak_acceleration: [f64; 4],
}

/// Largest second difference `|p_{i+1} - 2 p_i + p_{i-1}| / dt^2` of a row-major `(n, 3)` path.
pub fn peak_acceleration(points: &[f64], dt: f64) -> f64 {
    let n = points.len() / 3;
    (1..n.saturating_sub(1))
        .map(|i| {
            (0..3).map(|k| (points[3 * (i + 1) + k] - 2.0 * points[3 * i + k] + points[3 * (i - 1) + k]).powi(2)).sum::<f64>().sqrt()
                / (dt * dt)
        })
        .fold(0.0, f64::max)
}

/// Gaussian convolution of a row-major `(n, 3)` path with `sigma` samples (the ends padded with
/// the first and last point), cut at 4 sigma.
pub fn gaussian(points: &[f64], sigma: f64) -> Vec<f64> {
    let n = points.len() / 3;
    let half = (4.0 * sigma).ceil() as isize;
    let weights: Vec<f64> = (-half..=half).map(|j| (-0.5 * (j as f64 / sigma).powi(2)).exp()).collect();
    let total: f64 = weights.iter().sum();
    let mut out = vec![0.0; points.len()];
    for i in 0..n as isize {
        for (w, j) in weights.iter().zip(-half..=half) {
            let src = (i + j).clamp(0, n as isize - 1) as usize;
            for k in 0..3 {
                out[3 * i as usize + k] += w / total * points[3 * src + k];
            }
        }
    }
    out
}

/// The smoothing pass (module doc, step 3): Gaussian, then LTE with the third-order
/// finite-difference operator re-pinning `pins` (weight `omega`) as held pins (three samples
/// each); at the start and the end the three samples sit on the pin, so the path starts and
/// ends at rest (no acceleration spike where the playback holds the last sample).
fn smooth(points: &[f64], sigma: f64, pins: &[(usize, Vec<f64>)], omega: f64, dt: f64) -> Result<Vec<f64>, BinLitterError> {
    if !(sigma > 0.0) {
        return Ok(points.to_vec());
    }
    let smoothed = gaussian(points, sigma);
    let n = points.len() / 3;
    let mut problem = LteProblem::new(Trajectory::equitemporal(smoothed.clone(), 3, dt)?, smooth_operator())?;
    for (i, p) in held_pins(&smoothed, pins) {
        // the path starts and ends at rest: its first and last three samples at the pin
        let at_end = if pins.iter().any(|(k, _)| *k == 0) && i < 3 {
            Some(0)
        } else if pins.iter().any(|(k, _)| *k == n - 1) && i + 3 >= n {
            Some(n - 1)
        } else {
            None
        };
        match at_end {
            Some(e) => problem.pin(i, &pins.iter().find(|(k, _)| *k == e).expect("end pin").1)?,
            None => problem.pin(i, &p)?,
        };
    }
    Ok(problem.weighted(omega)?.solve()?.points().to_vec())
}

/// The obstacle the left hand point must avoid while it carries the bin: the book's box grown
/// by the bin hanging below the hand (Minkowski sum), extended down to the floor. The bin can
/// only pass *over* the book (the table holds it up), so the box's lower face would only push
/// the hand down into the bin's stand; without it the field pushes sideways or up.
pub fn hand_obstacle(s: &Scene) -> Result<Obstacle, BinLitterError> {
    let mut c: Vec<f64> = (0..3).map(|k| s.book_center[k] - s.bin_offset[k]).collect();
    let mut h: Vec<f64> = (0..3).map(|k| s.book_half[k] + s.bin_half[k]).collect();
    let top = c[2] + h[2];
    c[2] = 0.5 * top;
    h[2] = 0.5 * top;
    Ok(Obstacle::cuboid(&c, &h)?)
}

/// Distance between two axis-aligned boxes (0 when they overlap).
pub fn box_distance(c1: &[f64], h1: &[f64], c2: &[f64], h2: &[f64]) -> f64 {
    (0..3).map(|k| ((c1[k] - c2[k]).abs() - h1[k] - h2[k]).max(0.0).powi(2)).sum::<f64>().sqrt()
}

/// Smallest distance of the carried bin to the book along the left hand's path `[a, b]`.
pub fn bin_clearance(s: &Scene, left: &[f64], a: usize, b: usize) -> f64 {
    (a..=b)
        .map(|i| {
            let c: Vec<f64> = (0..3).map(|k| left[3 * i + k] + s.bin_offset[k]).collect();
            box_distance(&c, &s.bin_half, &s.book_center, &s.book_half)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The operator of the adaptation's deformations (steps 2a, 2b): third-order finite
/// differences (2.6)-(2.10). Reading: with the thesis' graph Laplacian the displacement between
/// two pins is linear, so the velocity jumps at every pin that moves (0.40 m raise of the bag's
/// grips: a kink at the grasp); third-order rows make the displacement a smooth (quintic-like)
/// spline through the pins, with continuous acceleration.
fn smooth_operator() -> OperatorSpec {
    OperatorSpec::single(Operator::FiniteDifference { order: 3 })
}

/// Each pin `(i, p)` as three pins `i - 1, i, i + 1` (at the ends `0, 1, 2` / `n - 3 ..`) that
/// move the path rigidly by `p - path_i` there: with the third-order operator the displacement
/// then has zero slope and curvature at every pin, so it stays zero between unmoved pins (no
/// spline overshoot into the bin's carry) and a raised dwell stays a dwell.
fn held_pins(path: &[f64], pins: &[(usize, Vec<f64>)]) -> Vec<(usize, Vec<f64>)> {
    let n = path.len() / 3;
    let mut out = Vec::with_capacity(3 * pins.len());
    for (i, p) in pins {
        let c = (*i).clamp(1, n - 2);
        for j in c - 1..=c + 1 {
            out.push((j, (0..3).map(|k| p[k] + path[3 * j + k] - path[3 * i + k]).collect()));
        }
    }
    out
}

fn segment(points: &[f64], a: usize, b: usize, dt: f64) -> Result<Trajectory, BinLitterError> {
    Ok(Trajectory::equitemporal(points[3 * a..3 * (b + 1)].to_vec(), 3, dt)?)
}

/// Plans the imitation and the adaptation (see the module documentation).
pub fn plan(demo: &Demo, s: &Scene, ad: &Adaptation, lte: &LteSettings) -> Result<Plans, BinLitterError> {
    let n = demo.times.len();
    let dt = demo.times[1] - demo.times[0];
    let k = demo.keys;
    let raise = |p: [f64; 3], h: f64| vec![p[0], p[1], p[2] + h];
    let pins = |h: f64| -> [Vec<(usize, Vec<f64>)>; 2] {
        [
            vec![
                (0, s.l_start.to_vec()),
                (k.grasp_bin, s.handle_stand.to_vec()),
                (k.release_bin, s.handle_table.to_vec()),
                (k.grasp_bag, raise(s.bag_l, h)),
                (k.release_bag, s.dump_l.to_vec()),
                (n - 1, s.l_start.to_vec()),
            ],
            vec![
                (0, s.r_start.to_vec()),
                (k.grasp_bag, raise(s.bag_r, h)),
                (k.release_bag, s.dump_r.to_vec()),
                (n - 1, s.r_start.to_vec()),
            ],
        ]
    };
    // 1. imitation: multiresolution fit
    let options = MultiresOptions { support_points: lte.support_points, reconstruction: lte.reconstruction, ..MultiresOptions::default() };
    let base = pins(0.0);
    let mut imitation: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for h in 0..2 {
        let reference = Trajectory::equitemporal(demo.hands[h].clone(), 3, dt)?;
        imitation[h] = multires(&reference, &base[h], &options)?.trajectory.points().to_vec();
    }
    // 2a. the raised grips, by LTE on the imitation
    let raised = pins(ad.bag_raise);
    let mut adapted: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    for h in 0..2 {
        let reference = Trajectory::equitemporal(imitation[h].clone(), 3, dt)?;
        let mut problem = LteProblem::new(reference, smooth_operator())?;
        for (i, p) in held_pins(&imitation[h], &raised[h]) {
            problem.pin(i, &p)?;
        }
        adapted[h] = problem.weighted(lte.omega)?.solve()?.points().to_vec();
    }
    // 2b. cooperative deformation while the bag is held
    let (a, b) = (k.grasp_bag, k.release_bag);
    let agents = vec![segment(&imitation[0], a, b, dt)?, segment(&imitation[1], a, b, dt)?];
    let mut coop = CoopProblem::new(agents, smooth_operator())?;
    coop.couple(0, 1, lte.omega_c)?;
    for h in 0..2 {
        // three samples at each end: position, velocity and acceleration continue across
        for j in 0..3 {
            coop.pin(h, j, &adapted[h][3 * (a + j)..3 * (a + j) + 3])?;
            coop.pin(h, b - a - j, &adapted[h][3 * (b - j)..3 * (b - j) + 3])?;
        }
    }
    let solved = coop.weighted(lte.omega)?.solve()?;
    for h in 0..2 {
        adapted[h][3 * a..3 * (b + 1)].copy_from_slice(solved[h].points());
    }
    // 2c. force field around the book while the bin is carried (left hand)
    let (a, b) = (k.grasp_bin, k.release_bin);
    let mut field_iterations = 0;
    if ad.book {
        let obstacle = hand_obstacle(s)?;
        let reference = segment(&adapted[0], a, b, dt)?;
        let r = avoid(&reference, std::slice::from_ref(&obstacle), &lte.field)?;
        field_iterations = r.iterations;
        adapted[0][3 * a..3 * (b + 1)].copy_from_slice(r.trajectory.points());
    }
    // 3. smoothing of both runs, the pins held again
    let before = [peak_acceleration(&adapted[0], dt), peak_acceleration(&adapted[1], dt)];
    let sigma = lte.smoothing / dt;
    for h in 0..2 {
        imitation[h] = smooth(&imitation[h], sigma, &base[h], lte.omega, dt)?;
        adapted[h] = smooth(&adapted[h], sigma, &raised[h], lte.omega, dt)?;
    }
    let peak = [before[0], before[1], peak_acceleration(&adapted[0], dt), peak_acceleration(&adapted[1], dt)];
    let imitation_clearance = bin_clearance(s, &imitation[0], a, b);
    let adapted_clearance = bin_clearance(s, &adapted[0], a, b);
    Ok(Plans { imitation, adapted, field_iterations, planned_clearance: (imitation_clearance, adapted_clearance), peak_acceleration: peak })
}
