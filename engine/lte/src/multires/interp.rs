//! Interpolation of support rotations along a segment (Sec. 2.7, reconstruction): SLERP or
//! NLERP of quaternions in 3D, angle interpolation in 2D, and for other `m` a linear blend
//! projected back onto the rotations (polar decomposition).

use crate::error::{LteError, Result, check_finite};
use nalgebra::DMatrix;

/// Quaternion interpolation flavour for 3D.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RotationInterp {
    /// Spherical linear interpolation, `q(s) = (q_k sin((1-s) Theta) + q_{k+1} sin(s Theta)) /
    /// sin Theta` (the thesis' formula has `sin((j-o)/(j-i))`; we read it with the missing
    /// `Theta`, as in Shoemake, thesis ref. \[272\]).
    #[default]
    Slerp,
    /// Normalised linear interpolation.
    Nlerp,
}

/// Row-major 3x3 rotation to a unit quaternion `(w, x, y, z)`.
pub(crate) fn quat_from_matrix(r: &[f64]) -> [f64; 4] {
    let t = r[0] + r[4] + r[8];
    let q = if t > 0.0 {
        let s = (t + 1.0).sqrt() * 2.0;
        [0.25 * s, (r[7] - r[5]) / s, (r[2] - r[6]) / s, (r[3] - r[1]) / s]
    } else if r[0] > r[4] && r[0] > r[8] {
        let s = (1.0 + r[0] - r[4] - r[8]).sqrt() * 2.0;
        [(r[7] - r[5]) / s, 0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s]
    } else if r[4] > r[8] {
        let s = (1.0 + r[4] - r[0] - r[8]).sqrt() * 2.0;
        [(r[2] - r[6]) / s, (r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s]
    } else {
        let s = (1.0 + r[8] - r[0] - r[4]).sqrt() * 2.0;
        [(r[3] - r[1]) / s, (r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    [q[0] / n, q[1] / n, q[2] / n, q[3] / n]
}

/// Unit quaternion to a row-major 3x3 rotation.
pub(crate) fn matrix_from_quat(q: [f64; 4], out: &mut [f64]) {
    let [w, x, y, z] = q;
    out.copy_from_slice(&[
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
        2.0 * (x * y + w * z),
        1.0 - 2.0 * (x * x + z * z),
        2.0 * (y * z - w * x),
        2.0 * (x * z - w * y),
        2.0 * (y * z + w * x),
        1.0 - 2.0 * (x * x + y * y),
    ]);
}

/// Interpolates between rotations `a` and `b` (row-major `(m, m)`) at `s in [0, 1]`.
///
/// Errors: `InvalidDimension` for `m = 0`, `ShapeMismatch` unless `a`, `b`, `out` have `m * m`
/// entries, `InvalidParameter` for `s` outside `[0, 1]`, `NonFinite` for NaN/inf in `a`, `b`.
pub fn interpolate_rotation(a: &[f64], b: &[f64], s: f64, m: usize, how: RotationInterp, out: &mut [f64]) -> Result<()> {
    if m == 0 {
        return Err(LteError::InvalidDimension { m });
    }
    for (what, len) in [("rotation a (m x m)", a.len()), ("rotation b (m x m)", b.len()), ("rotation output (m x m)", out.len())] {
        if len != m * m {
            return Err(LteError::ShapeMismatch { what, expected: m * m, got: len });
        }
    }
    check_finite("rotation a", a, m)?;
    check_finite("rotation b", b, m)?;
    if !(0.0..=1.0).contains(&s) {
        return Err(LteError::InvalidParameter { what: "interpolation parameter s", value: s, expected: "0 <= s <= 1" });
    }
    RotationPath::new(a, b, m, how).at(s, out);
    Ok(())
}

/// The interpolation between two rotations, set up once per segment (quaternions, angles)
/// and evaluated per point.
#[derive(Debug, Clone)]
pub(crate) struct RotationPath {
    kind: PathKind,
}

#[derive(Debug, Clone)]
enum PathKind {
    Scalar,
    Angle { ta: f64, tb: f64 },
    Quat { qa: [f64; 4], qb: [f64; 4], theta: f64, slerp: bool },
    Blend { a: Vec<f64>, b: Vec<f64>, m: usize },
}

impl RotationPath {
    /// Prepares the path from `a` (at `s = 0`) to `b` (at `s = 1`).
    pub(crate) fn new(a: &[f64], b: &[f64], m: usize, how: RotationInterp) -> Self {
        let kind = match m {
            1 => PathKind::Scalar,
            2 => {
                let ta = a[2].atan2(a[0]);
                let mut tb = b[2].atan2(b[0]);
                let two_pi = 2.0 * std::f64::consts::PI;
                while tb - ta > std::f64::consts::PI {
                    tb -= two_pi;
                }
                while tb - ta < -std::f64::consts::PI {
                    tb += two_pi;
                }
                PathKind::Angle { ta, tb }
            }
            3 => {
                let qa = quat_from_matrix(a);
                let mut qb = quat_from_matrix(b);
                let mut dot: f64 = qa.iter().zip(&qb).map(|(x, y)| x * y).sum();
                if dot < 0.0 {
                    qb.iter_mut().for_each(|v| *v = -*v);
                    dot = -dot;
                }
                let slerp = how == RotationInterp::Slerp && dot < 0.9995;
                PathKind::Quat { qa, qb, theta: dot.min(1.0).acos(), slerp }
            }
            _ => PathKind::Blend { a: a.to_vec(), b: b.to_vec(), m },
        };
        Self { kind }
    }

    /// The rotation at `s in [0, 1]`, row-major `(m, m)` into `out`.
    pub(crate) fn at(&self, s: f64, out: &mut [f64]) {
        match &self.kind {
            PathKind::Scalar => out[0] = 1.0,
            PathKind::Angle { ta, tb } => {
                let (sn, cs) = ((1.0 - s) * ta + s * tb).sin_cos();
                out.copy_from_slice(&[cs, -sn, sn, cs]);
            }
            PathKind::Quat { qa, qb, theta, slerp } => {
                let (wa, wb) =
                    if *slerp { (((1.0 - s) * theta).sin() / theta.sin(), (s * theta).sin() / theta.sin()) } else { (1.0 - s, s) };
                let mut q = [0.0; 4];
                for k in 0..4 {
                    q[k] = wa * qa[k] + wb * qb[k];
                }
                let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
                q.iter_mut().for_each(|v| *v /= n);
                matrix_from_quat(q, out);
            }
            PathKind::Blend { a, b, m } => {
                let m = *m;
                let blend = DMatrix::from_fn(m, m, |i, j| (1.0 - s) * a[i * m + j] + s * b[i * m + j]);
                let svd = blend.svd(true, true);
                let (u, vt) = (svd.u.unwrap(), svd.v_t.unwrap());
                let d = (u.determinant() * vt.determinant()).signum();
                for i in 0..m {
                    for j in 0..m {
                        out[i * m + j] = (0..m).map(|k| u[(i, k)] * if k == m - 1 { d } else { 1.0 } * vt[(k, j)]).sum();
                    }
                }
            }
        }
    }
}
