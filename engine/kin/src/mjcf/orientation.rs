//! MJCF's five ways to write a frame orientation, converted to a unit quaternion
//! `quat_frame_to_parent` exactly as MuJoCo's compiler does.
//!
//! - `quat="w x y z"`: normalized.
//! - `axisangle="x y z a"`: rotation by `a` (compiler angle unit) about the normalized axis.
//! - `euler="a b c"` with `<compiler eulerseq>`: q = q_1 q_2 q_3 for intrinsic (lower-case)
//!   axes, q = q_3 q_2 q_1 for extrinsic (upper-case); each q_i rotates about its axis.
//! - `xyaxes="x1 x2 x3 y1 y2 y3"`: x normalized, y orthogonalized against x, z = x cross y.
//! - `zaxis="x y z"`: the smallest rotation taking (0, 0, 1) to the normalized vector.

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};

use super::attrs::Attrs;
use super::compiler::Compiler;
use crate::error::{KinError, Result};

const FORMS: [&str; 5] = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];

/// The orientation the element writes (or, failing that, its default class), else identity.
pub(crate) fn orientation(a: &Attrs, c: &Compiler) -> Result<UnitQuaternion<f64>> {
    let own: Vec<&str> = FORMS.iter().copied().filter(|f| a.own(f)).collect();
    if own.len() > 1 {
        return Err(KinError::BadAttribute {
            at: a.el.at(),
            element: a.el.tag.clone(),
            attribute: "quat",
            value: own.join(" + "),
            expected: "at most one of quat, axisangle, euler, xyaxes, zaxis",
        });
    }
    let form = own.first().copied().or_else(|| FORMS.iter().copied().find(|f| a.get(f).is_some()));
    match form {
        None => Ok(UnitQuaternion::identity()),
        Some("quat") => {
            let q = a.array::<4>("quat", "expected 4 numbers w x y z")?.unwrap_or([1.0, 0.0, 0.0, 0.0]);
            Ok(UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])))
        }
        Some("axisangle") => {
            let v = a.array::<4>("axisangle", "expected 4 numbers x y z angle")?.unwrap_or_default();
            let axis = Unit::new_normalize(Vector3::new(v[0], v[1], v[2]));
            Ok(UnitQuaternion::from_axis_angle(&axis, c.angle(v[3])))
        }
        Some("euler") => {
            let e = a.array::<3>("euler", "expected 3 angles")?.unwrap_or_default();
            Ok(euler_to_quat(e.map(|x| c.angle(x)), c.eulerseq))
        }
        Some("xyaxes") => {
            let v = a.array::<6>("xyaxes", "expected 6 numbers")?.unwrap_or_default();
            let x = Vector3::new(v[0], v[1], v[2]).normalize();
            let y0 = Vector3::new(v[3], v[4], v[5]);
            let y = (y0 - x * x.dot(&y0)).normalize();
            let z = x.cross(&y);
            let m = Matrix3::from_columns(&[x, y, z]);
            Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)))
        }
        Some("zaxis") => {
            let v = a.vec3("zaxis", Vector3::z())?;
            Ok(z_to_quat(&v))
        }
        Some(_) => unreachable!("FORMS lists every case"),
    }
}

/// Composes single-axis rotations in the `<compiler eulerseq>` order (angles in radians).
pub(crate) fn euler_to_quat(angles: [f64; 3], seq: [u8; 3]) -> UnitQuaternion<f64> {
    let mut q = UnitQuaternion::identity();
    for (angle, ch) in angles.into_iter().zip(seq) {
        let axis = match ch.to_ascii_lowercase() {
            b'x' => Vector3::x_axis(),
            b'y' => Vector3::y_axis(),
            _ => Vector3::z_axis(),
        };
        let qi = UnitQuaternion::from_axis_angle(&axis, angle);
        q = if ch.is_ascii_lowercase() { q * qi } else { qi * q };
    }
    q
}

/// The smallest rotation taking (0, 0, 1) to `v` (MuJoCo's `z2quat`; half turn about x for -z).
pub(crate) fn z_to_quat(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    let v = v.normalize();
    let z = Vector3::z();
    let cross = z.cross(&v);
    let s = cross.norm();
    if s < 1e-10 {
        if v.z >= 0.0 { UnitQuaternion::identity() } else { UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI) }
    } else {
        let axis = Unit::new_unchecked(cross / s);
        UnitQuaternion::from_axis_angle(&axis, s.atan2(v.z))
    }
}
