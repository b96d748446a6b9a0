//! Multiresolution LTE (Sec. 2.7): downsample to support points (2.29)-(2.30), adapt them with
//! ARAP, reconstruct all other points per segment (Laplacian with interpolated rotations, or
//! affine in 3D).

mod downsample;
mod interp;
mod reconstruct;
mod smooth;

use downsample::choose_support;
pub use interp::{RotationInterp, interpolate_rotation};
pub use reconstruct::affine_condition;
pub use smooth::{Smoothing, smooth};

use crate::arap::{ArapOptions, arap_problem, point_rotations};
use crate::error::{LteError, Result, check_finite};
use crate::operator::OperatorSpec;
use crate::problem::LteProblem;
use crate::rotation::apply;
use crate::trajectory::Trajectory;

/// How the points between support points are rebuilt.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reconstruction {
    /// LTE per segment with rotated Laplacian coordinates (any `m`).
    Laplacian(RotationInterp),
    /// Affine map per segment from its four boundary points (3D only); segments whose boundary
    /// system is singular fall back to Laplacian reconstruction.
    Affine,
}

/// Options of the multiresolution pipeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultiresOptions {
    /// Wanted number of support points (the ends and pins are always included).
    pub support_points: usize,
    pub smoothing: Smoothing,
    pub reconstruction: Reconstruction,
    /// ARAP on the support points.
    pub arap: ArapOptions,
    /// `(f1, f2)` of the reformulated downsampling objective with the condition-number term;
    /// `None` uses (2.30) alone.
    pub condition_weights: Option<(f64, f64)>,
}

impl Default for MultiresOptions {
    fn default() -> Self {
        Self {
            support_points: 50,
            smoothing: Smoothing::MovingAverage { half_window: 2 },
            reconstruction: Reconstruction::Laplacian(RotationInterp::Slerp),
            arap: ArapOptions { max_iterations: 200, tolerance: 1e-10 },
            condition_weights: None,
        }
    }
}

/// The multiresolution result.
#[derive(Debug, Clone)]
pub struct MultiresResult {
    pub trajectory: Trajectory,
    /// Support indices into the reference, ascending.
    pub support: Vec<usize>,
    /// The adapted support path.
    pub support_trajectory: Trajectory,
}

/// Deforms `reference` so that `pins` `(index, target)` hold, with nonlinear effects handled on
/// the support points only.
pub fn multires(reference: &Trajectory, pins: &[(usize, Vec<f64>)], options: &MultiresOptions) -> Result<MultiresResult> {
    let (n, m) = (reference.len(), reference.dim());
    if n < 3 {
        return Err(LteError::TooFewPoints { what: "multiresolution LTE", needed: 3, n });
    }
    if options.support_points < 3 {
        return Err(LteError::InvalidParameter { what: "support_points", value: options.support_points as f64, expected: "at least 3" });
    }
    if matches!(options.reconstruction, Reconstruction::Affine) && m != 3 {
        return Err(LteError::InvalidParameter {
            what: "dimension m for affine reconstruction",
            value: m as f64,
            expected: "m = 3 (use Laplacian reconstruction otherwise)",
        });
    }
    let mut forced = Vec::with_capacity(pins.len());
    for (i, c) in pins {
        if *i >= n {
            return Err(LteError::IndexOutOfRange { what: "multiresolution pin", index: *i, len: n });
        }
        if c.len() != m {
            return Err(LteError::ShapeMismatch { what: "multiresolution pin target", expected: m, got: c.len() });
        }
        check_finite("multiresolution pin target", c, m)?;
        forced.push(*i);
    }
    let p = reference.points();
    let smoothed = smooth(p, m, options.smoothing)?;
    let condition = match (options.reconstruction, options.condition_weights) {
        (Reconstruction::Affine, Some((f1, f2))) => Some((f1, f2, p)),
        _ => None,
    };
    let support = choose_support(&smoothed, m, options.support_points, &forced, condition);
    // Adaptation: ARAP on the support path (Sec. 2.7 "Path adaptation").
    let sp: Vec<f64> = support.iter().flat_map(|&i| reference.point(i).to_vec()).collect();
    let st: Vec<f64> = support.iter().map(|&i| reference.times()[i]).collect();
    let support_ref = Trajectory::new(sp, st, m)?;
    let mut problem = LteProblem::new(support_ref.clone(), OperatorSpec::laplacian())?;
    for (i, c) in pins {
        let k = support.binary_search(i).map_err(|_| LteError::IndexOutOfRange { what: "pin in support", index: *i, len: n })?;
        problem.pin(k, c)?;
    }
    let adapted = arap_problem(&problem, options.arap)?;
    let ps = adapted.trajectory.points();
    let ns = support.len();
    let mut rot = vec![0.0; ns * m * m];
    point_rotations(support_ref.points(), ps, m, &mut rot);
    // Reconstruction.
    let mut out = vec![0.0; n * m];
    let mut scratch = reconstruct::Scratch::default();
    let mm = m * m;
    let mut bnd = vec![0.0; 4 * m];
    for k in 0..ns - 1 {
        let (i, j) = (support[k], support[k + 1]);
        let (xi, xj) = (&ps[k * m..(k + 1) * m], &ps[(k + 1) * m..(k + 2) * m]);
        let (ri, rj) = (&rot[k * mm..(k + 1) * mm], &rot[(k + 1) * mm..(k + 2) * mm]);
        let done = match options.reconstruction {
            Reconstruction::Affine => {
                // Boundary targets: support positions and neighbours rotated with the support
                // rotation (C1 continuity).
                bnd[..3].copy_from_slice(xi);
                bnd[9..].copy_from_slice(xj);
                let (mut e1, mut e2) = ([0.0; 3], [0.0; 3]);
                let d1: Vec<f64> = (0..3).map(|d| p[(i + 1) * 3 + d] - p[i * 3 + d]).collect();
                let d2: Vec<f64> = (0..3).map(|d| p[(j - 1).max(i) * 3 + d] - p[j * 3 + d]).collect();
                apply(ri, &d1, &mut e1);
                apply(rj, &d2, &mut e2);
                for d in 0..3 {
                    bnd[3 + d] = xi[d] + e1[d];
                    bnd[6 + d] = xj[d] + e2[d];
                }
                reconstruct::affine_segment(p, i, j, &bnd, &mut out)
            }
            Reconstruction::Laplacian(_) => false,
        };
        if !done {
            let how = match options.reconstruction {
                Reconstruction::Laplacian(h) => h,
                Reconstruction::Affine => RotationInterp::Slerp,
            };
            reconstruct::laplacian_segment(p, m, i, j, xi, xj, ri, rj, how, &mut out, &mut scratch);
        }
    }
    Ok(MultiresResult { trajectory: reference.with_points(out), support, support_trajectory: adapted.trajectory })
}
