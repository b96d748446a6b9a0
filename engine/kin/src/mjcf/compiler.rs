//! The global `<compiler>` settings that change how numbers are read.
//!
//! MuJoCo merges every `<compiler>` element (also from included files) into one global setting,
//! later attributes overriding earlier ones; mimic-kin does the same.

use super::attrs::Attrs;
use super::defaults::ClassDefaults;
use crate::error::{KinError, Result};
use crate::xml::Element;

/// How `inertiafromgeom` decides where body masses come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum InertiaFromGeom {
    /// Geoms only for bodies without `<inertial>` (MuJoCo's default).
    Auto,
    /// Always from geoms.
    Always,
    /// Never: bodies without `<inertial>` are massless.
    Never,
}

/// The compiler settings mimic-kin honours.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Compiler {
    /// `angle="degree"` (the MJCF default) or `"radian"`.
    pub degree: bool,
    /// `eulerseq`, three of `xyzXYZ` (default `xyz`: intrinsic).
    pub eulerseq: [u8; 3],
    /// `autolimits` (default true): a joint with `range` is limited unless `limited="false"`.
    pub autolimits: bool,
    pub inertia_from_geom: InertiaFromGeom,
}

impl Default for Compiler {
    fn default() -> Self {
        Compiler { degree: true, eulerseq: *b"xyz", autolimits: true, inertia_from_geom: InertiaFromGeom::Auto }
    }
}

impl Compiler {
    /// Converts an angle written in the file to radians.
    pub fn angle(&self, x: f64) -> f64 {
        if self.degree { x.to_radians() } else { x }
    }

    /// Applies one `<compiler>` element on top of the current settings.
    pub fn apply(&mut self, el: &Element) -> Result<()> {
        let none = ClassDefaults::default();
        let a = Attrs { el, class: &none };
        let unsupported = |attribute: &'static str, value: &str, supported: &'static str| KinError::UnsupportedValue {
            at: el.at(),
            element: el.tag.clone(),
            attribute,
            value: value.to_string(),
            supported,
        };
        if let Some(v) = a.get("angle") {
            self.degree = match v {
                "degree" => true,
                "radian" => false,
                _ => return Err(unsupported("angle", v, "degree, radian")),
            };
        }
        if let Some(v) = a.get("eulerseq") {
            let b = v.as_bytes();
            if b.len() != 3 || !b.iter().all(|c| b"xyzXYZ".contains(c)) {
                return Err(unsupported("eulerseq", v, "three of x y z X Y Z"));
            }
            self.eulerseq = [b[0], b[1], b[2]];
        }
        if let Some(v) = a.boolean("autolimits")? {
            self.autolimits = v;
        }
        if let Some(v) = a.get("inertiafromgeom") {
            self.inertia_from_geom = match v {
                "auto" => InertiaFromGeom::Auto,
                "true" => InertiaFromGeom::Always,
                "false" => InertiaFromGeom::Never,
                _ => return Err(unsupported("inertiafromgeom", v, "auto, true, false")),
            };
        }
        if let Some(v) = a.get("coordinate")
            && v != "local"
        {
            return Err(unsupported("coordinate", v, "local"));
        }
        Ok(())
    }
}
