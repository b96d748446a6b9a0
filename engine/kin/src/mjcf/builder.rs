//! Walks `<worldbody>` and builds the [`Model`]: bodies in depth-first order, their joints,
//! sites, geoms and masses.

use nalgebra::{UnitQuaternion, Vector3};

use super::attrs::Attrs;
use super::compiler::{Compiler, InertiaFromGeom};
use super::defaults::Defaults;
use super::geom::{ParsedGeom, parse_geom};
use super::orientation::orientation;
use crate::error::{KinError, Result};
use crate::model::{Body, BodyId, Joint, JointKind, Model, Site};
use crate::xml::Element;

/// Elements that may appear inside a body and change nothing kinematic.
const IGNORED_IN_BODY: [&str; 2] = ["camera", "light"];

/// Elements inside a body that mimic-kin refuses, with a hint.
fn unsupported_hint(tag: &str) -> Option<&'static str> {
    Some(match tag {
        "frame" => "write the frame's pose into its children",
        "replicate" => "write the copies out",
        "composite" | "flexcomp" | "flex" | "skin" => "deformable objects have no kinematic tree",
        "attach" => "include the model's bodies instead",
        "plugin" => "plugins are not supported",
        _ => return None,
    })
}

struct Builder<'d> {
    compiler: Compiler,
    defaults: &'d Defaults,
    model: Model,
}

/// Builds the model from the include-resolved `<mujoco>` root.
pub(crate) fn build(root: &Element) -> Result<Model> {
    let mut compiler = Compiler::default();
    for c in root.children.iter().filter(|c| c.tag == "compiler") {
        compiler.apply(c)?;
    }
    let defaults = Defaults::from_root(root)?;
    let mut b = Builder {
        compiler,
        defaults: &defaults,
        model: Model {
            name: root.attr("model").unwrap_or("").to_string(),
            bodies: vec![Body {
                name: Some("world".into()),
                parent: BodyId(0),
                pos: Vector3::zeros(),
                quat: UnitQuaternion::identity(),
                joints: 0..0,
                mocap: false,
                mass: 0.0,
                com_in_body: Vector3::zeros(),
            }],
            joints: Vec::new(),
            sites: Vec::new(),
            geoms: Vec::new(),
            nq: 0,
            nv: 0,
            qpos0: Vec::new(),
            subtree_mass: Vec::new(),
            body_dofs: Vec::new(),
            subtree_end: Vec::new(),
            collision_pairs: Vec::new(),
        },
    };
    // MuJoCo merges all <worldbody> sections (the main file's and included ones) into one
    // world body: its own geoms and sites come before every other body's.
    let mut sections = root.children.iter().filter(|c| c.tag == "worldbody");
    if let Some(first) = sections.next() {
        let mut world = first.clone();
        for more in sections {
            world.children.extend(more.children.iter().cloned());
        }
        b.children(&world, BodyId(0), None)?;
    }
    let mut model = b.model;
    model.subtree_mass = subtree_mass(&model);
    model.body_dofs = body_dofs(&model);
    model.subtree_end = subtree_end(&model);
    Ok(model)
}

impl Builder<'_> {
    /// Handles the children of the world body or of a body `id` (joints first, as MuJoCo
    /// orders them, then sites, geoms and child bodies in document order).
    fn children(&mut self, el: &Element, id: BodyId, childclass: Option<&str>) -> Result<()> {
        let mut inertial: Option<(f64, Vector3<f64>)> = None;
        let mut geoms: Vec<ParsedGeom> = Vec::new();
        let first_joint = self.model.joints.len();
        for c in &el.children {
            if let Some(hint) = unsupported_hint(&c.tag) {
                return Err(KinError::UnsupportedElement { at: c.at(), element: c.tag.clone(), hint });
            }
            match c.tag.as_str() {
                "joint" | "freejoint" if id.0 != 0 => self.joint(c, id, childclass)?,
                "inertial" if id.0 != 0 => {
                    let class = self.defaults.class_for(c, childclass)?;
                    let a = Attrs { el: c, class };
                    let mass = a.scalar("mass")?.ok_or_else(|| KinError::MissingAttribute {
                        at: c.at(),
                        element: "inertial".into(),
                        attribute: "mass",
                    })?;
                    inertial = Some((mass, a.vec3("pos", Vector3::zeros())?));
                }
                "site" => self.site(c, id, childclass)?,
                "geom" => geoms.push(parse_geom(c, id, self.defaults.class_for(c, childclass)?, &self.compiler)?),
                "body" | "joint" | "freejoint" | "inertial" => {}
                t if IGNORED_IN_BODY.contains(&t) => {}
                _ => {
                    return Err(KinError::UnsupportedElement {
                        at: c.at(),
                        element: c.tag.clone(),
                        hint: "not a known body child (body, joint, freejoint, inertial, geom, site, camera, light)",
                    });
                }
            }
            if (c.tag == "joint" || c.tag == "freejoint") && id.0 == 0 {
                return Err(KinError::UnsupportedElement { at: c.at(), element: c.tag.clone(), hint: "the world body cannot have joints" });
            }
        }
        if id.0 != 0 {
            self.model.bodies[id.0].joints = first_joint..self.model.joints.len();
            self.check_free_joint(el, id)?;
            let (mass, com) = self.body_mass(inertial, &geoms);
            self.model.bodies[id.0].mass = mass;
            self.model.bodies[id.0].com_in_body = com;
        }
        self.model.geoms.extend(geoms.into_iter().map(|g| g.geom));
        for c in el.children.iter().filter(|c| c.tag == "body") {
            self.body(c, id, childclass)?;
        }
        Ok(())
    }

    /// As MuJoCo: a free joint only in a child of the world, and as its body's only joint.
    fn check_free_joint(&self, el: &Element, id: BodyId) -> Result<()> {
        let body = &self.model.bodies[id.0];
        let joints = &self.model.joints[body.joints.clone()];
        if joints.iter().any(|j| j.kind == JointKind::Free) {
            let hint = if body.parent.0 != 0 {
                "a free joint can only be used in a child of the world body"
            } else if joints.len() > 1 {
                "a free joint must be its body's only joint"
            } else {
                return Ok(());
            };
            return Err(KinError::UnsupportedElement { at: el.at(), element: "body".into(), hint });
        }
        Ok(())
    }

    fn body(&mut self, el: &Element, parent: BodyId, childclass: Option<&str>) -> Result<()> {
        let class = self.defaults.class_for(el, childclass)?;
        let a = Attrs { el, class };
        let mocap = a.boolean("mocap")?.unwrap_or(false);
        if mocap && parent.0 != 0 {
            return Err(KinError::UnsupportedElement {
                at: el.at(),
                element: "body".into(),
                hint: "mocap bodies must be children of the world body",
            });
        }
        let id = BodyId(self.model.bodies.len());
        self.model.bodies.push(Body {
            name: el.attr("name").map(str::to_string),
            parent,
            pos: a.vec3("pos", Vector3::zeros())?,
            quat: orientation(&a, &self.compiler)?,
            joints: 0..0,
            mocap,
            mass: 0.0,
            com_in_body: Vector3::zeros(),
        });
        let inner = el.attr("childclass").or(childclass);
        if let Some(cc) = el.attr("childclass") {
            // Fail here, at the body, when the class does not exist.
            let probe = Element { attrs: vec![("class".into(), cc.into())], children: Vec::new(), ..el.clone() };
            self.defaults.class_for(&probe, None)?;
        }
        self.children(el, id, inner)
    }

    fn joint(&mut self, el: &Element, body: BodyId, childclass: Option<&str>) -> Result<()> {
        let class = self.defaults.class_for(el, childclass)?;
        let a = Attrs { el, class };
        let kind = if el.tag == "freejoint" {
            JointKind::Free
        } else {
            match a.get("type").unwrap_or("hinge") {
                "hinge" => JointKind::Hinge,
                "slide" => JointKind::Slide,
                "ball" => JointKind::Ball,
                "free" => JointKind::Free,
                v => {
                    return Err(KinError::UnsupportedValue {
                        at: el.at(),
                        element: "joint".into(),
                        attribute: "type",
                        value: v.into(),
                        supported: "hinge, slide, ball, free",
                    });
                }
            }
        };
        let (pos, axis) = if kind == JointKind::Free {
            (Vector3::zeros(), Vector3::z())
        } else {
            let axis = a.vec3("axis", Vector3::z())?;
            if axis.norm() < 1e-12 {
                return Err(KinError::BadAttribute {
                    at: el.at(),
                    element: el.tag.clone(),
                    attribute: "axis",
                    value: a.get("axis").unwrap_or("").into(),
                    expected: "a non-zero axis",
                });
            }
            (a.vec3("pos", Vector3::zeros())?, axis.normalize())
        };
        let range = a.array::<2>("range", "expected 2 numbers lower upper")?;
        let limited = match a.get("limited") {
            Some("true") => true,
            Some("false") => false,
            _ => self.compiler.autolimits && range.is_some(),
        };
        let angular = matches!(kind, JointKind::Hinge | JointKind::Ball);
        let conv = |x: f64| if angular { self.compiler.angle(x) } else { x };
        let range = match (limited, range) {
            (true, Some([lo, hi])) => Some(match kind {
                JointKind::Ball => (0.0, conv(hi)),
                _ => (conv(lo), conv(hi)),
            }),
            _ => None,
        };
        let reference = conv(a.scalar("ref")?.unwrap_or(0.0));
        let qpos_adr = self.model.nq;
        let dof_adr = self.model.nv;
        match kind {
            JointKind::Free => {
                let b = &self.model.bodies[body.0];
                let q = b.quat.quaternion();
                self.model.qpos0.extend([b.pos.x, b.pos.y, b.pos.z, q.w, q.i, q.j, q.k]);
            }
            JointKind::Ball => self.model.qpos0.extend([1.0, 0.0, 0.0, 0.0]),
            _ => self.model.qpos0.push(reference),
        }
        self.model.nq += kind.nq();
        self.model.nv += kind.nv();
        self.model.joints.push(Joint { name: el.attr("name").map(str::to_string), kind, body, pos, axis, qpos_adr, dof_adr, range });
        Ok(())
    }

    fn site(&mut self, el: &Element, body: BodyId, childclass: Option<&str>) -> Result<()> {
        let class = self.defaults.class_for(el, childclass)?;
        let a = Attrs { el, class };
        if a.get("fromto").is_some() {
            return Err(KinError::UnsupportedValue {
                at: el.at(),
                element: "site".into(),
                attribute: "fromto",
                value: a.get("fromto").unwrap_or("").into(),
                supported: "pos with quat/axisangle/euler/xyaxes/zaxis",
            });
        }
        self.model.sites.push(Site {
            name: el.attr("name").map(str::to_string),
            body,
            pos: a.vec3("pos", Vector3::zeros())?,
            quat: orientation(&a, &self.compiler)?,
        });
        Ok(())
    }

    /// Body mass and centre of mass: the `<inertial>` when given (and geoms are not forced),
    /// else the geoms' masses at their centres, `m = sum m_g`, `c = sum m_g p_g / m`.
    fn body_mass(&self, inertial: Option<(f64, Vector3<f64>)>, geoms: &[ParsedGeom]) -> (f64, Vector3<f64>) {
        let from_geoms = match self.compiler.inertia_from_geom {
            InertiaFromGeom::Always => true,
            InertiaFromGeom::Never => false,
            InertiaFromGeom::Auto => inertial.is_none(),
        };
        if !from_geoms {
            return inertial.unwrap_or((0.0, Vector3::zeros()));
        }
        let mass: f64 = geoms.iter().map(|g| g.mass).sum();
        if mass <= 0.0 {
            return (0.0, Vector3::zeros());
        }
        let com = geoms.iter().map(|g| g.geom.pos * g.mass).sum::<Vector3<f64>>() / mass;
        (mass, com)
    }
}

/// `subtree_mass[b]` = mass of `b` and all its descendants (parents precede children).
fn subtree_mass(m: &Model) -> Vec<f64> {
    let mut s: Vec<f64> = m.bodies.iter().map(|b| b.mass).collect();
    for b in (1..m.bodies.len()).rev() {
        let p = m.bodies[b].parent.0;
        s[p] += s[b];
    }
    s
}

/// Each body's columns of the velocity space.
fn body_dofs(m: &Model) -> Vec<std::ops::Range<usize>> {
    m.bodies
        .iter()
        .map(|b| match (b.joints.start..b.joints.end).len() {
            0 => 0..0,
            _ => {
                let first = &m.joints[b.joints.start];
                let last = &m.joints[b.joints.end - 1];
                first.dof_adr..last.dof_adr + last.kind.nv()
            }
        })
        .collect()
}

/// `subtree_end[b]`: one past the last descendant of `b` in depth-first order.
fn subtree_end(m: &Model) -> Vec<usize> {
    let n = m.bodies.len();
    let mut end: Vec<usize> = (1..=n).collect();
    for b in (1..n).rev() {
        let p = m.bodies[b].parent.0;
        end[p] = end[p].max(end[b]);
    }
    end
}
