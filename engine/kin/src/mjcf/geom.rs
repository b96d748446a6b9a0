//! `<geom>`: shape, pose (also from `fromto`) and mass.
//!
//! Sizes follow MuJoCo: sphere `r`; capsule and cylinder `r, half_length` along local z;
//! box and ellipsoid three half sizes. With `fromto="a b"` (capsule, cylinder) the geom sits at
//! `(a + b) / 2`, its z axis along `b - a` and `half_length = |b - a| / 2`.
//! Mass: `mass` if given, else `density` (default 1000 kg/m^3) times the volume
//! (capsule: `pi r^2 2h + 4/3 pi r^3`).

use std::f64::consts::PI;

use nalgebra::{UnitQuaternion, Vector3};

use super::attrs::Attrs;
use super::compiler::Compiler;
use super::defaults::ClassDefaults;
use super::orientation::{orientation, z_to_quat};
use crate::error::{KinError, Result};
use crate::model::{BodyId, Geom, Shape};
use crate::xml::Element;

/// A geom with the mass it contributes to its body when masses come from geoms.
pub(crate) struct ParsedGeom {
    pub geom: Geom,
    pub mass: f64,
}

pub(crate) fn parse_geom(el: &Element, body: BodyId, class: &ClassDefaults, c: &Compiler) -> Result<ParsedGeom> {
    let a = Attrs { el, class };
    let kind = a.get("type").unwrap_or("sphere");
    let size = a.prefix::<3>("size", "expected 1 to 3 numbers")?;
    let fromto = a.array::<6>("fromto", "expected 6 numbers x1 y1 z1 x2 y2 z2")?;
    let need = |n: usize| -> Result<[f64; 3]> {
        match size {
            Some((s, k)) if k >= n => Ok(s),
            _ => Err(KinError::BadAttribute {
                at: el.at(),
                element: "geom".into(),
                attribute: "size",
                value: a.get("size").unwrap_or("").into(),
                expected: match n {
                    1 => "a radius",
                    2 => "radius and half length",
                    _ => "three half sizes",
                },
            }),
        }
    };
    let mut pos = a.vec3("pos", Vector3::zeros())?;
    let mut quat = orientation(&a, c)?;
    let shape = match (kind, fromto) {
        ("capsule" | "cylinder", Some(ft)) => {
            let from = Vector3::new(ft[0], ft[1], ft[2]);
            let to = Vector3::new(ft[3], ft[4], ft[5]);
            pos = (from + to) / 2.0;
            quat = z_to_quat(&(to - from));
            let radius = need(1)?[0];
            let half_length = (to - from).norm() / 2.0;
            if kind == "capsule" { Shape::Capsule { radius, half_length } } else { Shape::Cylinder { radius, half_length } }
        }
        (_, Some(_)) => {
            return Err(KinError::UnsupportedValue {
                at: el.at(),
                element: "geom".into(),
                attribute: "fromto",
                value: a.get("fromto").unwrap_or("").into(),
                supported: "fromto on capsule and cylinder geoms",
            });
        }
        ("sphere", None) => Shape::Sphere { radius: need(1)?[0] },
        ("capsule", None) => {
            let s = need(2)?;
            Shape::Capsule { radius: s[0], half_length: s[1] }
        }
        ("cylinder", None) => {
            let s = need(2)?;
            Shape::Cylinder { radius: s[0], half_length: s[1] }
        }
        ("box", None) => Shape::Box { half_extents: Vector3::from(need(3)?) },
        ("ellipsoid", None) => Shape::Ellipsoid { radii: Vector3::from(need(3)?) },
        ("plane", None) => Shape::Plane,
        (v, None) => {
            return Err(KinError::UnsupportedValue {
                at: el.at(),
                element: "geom".into(),
                attribute: "type",
                value: v.into(),
                supported: "sphere, capsule, cylinder, box, ellipsoid, plane",
            });
        }
    };
    let mass = match a.scalar("mass")? {
        Some(m) => m,
        None => a.scalar("density")?.unwrap_or(1000.0) * volume(&shape),
    };
    Ok(ParsedGeom {
        geom: Geom {
            name: el.attr("name").map(str::to_string),
            body,
            shape,
            pos,
            quat: normalize(quat),
            contype: a.uint("contype", 1)?,
            conaffinity: a.uint("conaffinity", 1)?,
        },
        mass,
    })
}

fn normalize(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(q.into_inner())
}

/// Volume in m^3 (planes: 0).
fn volume(s: &Shape) -> f64 {
    match *s {
        Shape::Sphere { radius } => 4.0 / 3.0 * PI * radius.powi(3),
        Shape::Capsule { radius, half_length } => PI * radius * radius * 2.0 * half_length + 4.0 / 3.0 * PI * radius.powi(3),
        Shape::Cylinder { radius, half_length } => PI * radius * radius * 2.0 * half_length,
        Shape::Box { half_extents: h } => 8.0 * h.x * h.y * h.z,
        Shape::Ellipsoid { radii: r } => 4.0 / 3.0 * PI * r.x * r.y * r.z,
        Shape::Plane => 0.0,
    }
}
