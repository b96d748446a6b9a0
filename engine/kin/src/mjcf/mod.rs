//! Reading MJCF into a [`crate::Model`].
//!
//! Supported: `<compiler angle eulerseq autolimits inertiafromgeom>`, `<default>` classes
//! (nested, `class`, `childclass`), `<include>`, and in `<worldbody>`: `body` (`pos`, the five
//! orientation forms, `mocap`, `childclass`), `joint` (hinge, slide, ball, free; `pos`, `axis`,
//! `range`, `limited`, `ref`), `freejoint`, `inertial` (`mass`, `pos`), `site`, `geom`
//! (sphere, capsule, cylinder, box, ellipsoid, plane; `fromto`, `mass`, `density`,
//! `contype`, `conaffinity`); `<contact>` `exclude` and `pair` feed [`Model::collision_pairs`].
//! Sections without kinematic content (`option`, `asset`, `actuator`, `sensor`, `keyframe`,
//! ...) are skipped. Anything that would change the kinematics and is not implemented
//! (`frame`, `replicate`, `composite`, `attach`, mesh geoms, ...) is an error naming the
//! element and its file:line:column.

mod attrs;
mod builder;
mod compiler;
mod contact;
mod defaults;
mod geom;
mod orientation;

use std::path::Path;

use crate::error::Result;
use crate::model::Model;
use crate::xml;

impl Model {
    /// Loads an MJCF file, resolving `<include>`s relative to its folder.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Model> {
        let root = xml::load_mjcf(path.as_ref())?;
        finish(&root)
    }

    /// Loads MJCF text; `path` names it in errors and anchors `<include>`s.
    pub fn from_str_at(text: &str, path: impl AsRef<Path>) -> Result<Model> {
        let root = xml::parse_mjcf_str(text, path.as_ref())?;
        finish(&root)
    }
}

fn finish(root: &xml::Element) -> Result<Model> {
    let mut model = builder::build(root)?;
    let rules = contact::contact_rules(root, &model)?;
    model.collision_pairs = crate::collision_pairs::collision_pairs(&model, &rules);
    Ok(model)
}
