//! The geom pairs MuJoCo's collision filter would test: the candidates for self-collision and
//! obstacle distance checks.
//!
//! As in MuJoCo (`mj_collision`): every geom pair `(g1, g2)`, `g1 < g2`, such that
//! 1. `contype1 & conaffinity2 != 0 || contype2 & conaffinity1 != 0`;
//! 2. their weld bodies differ (a body without joints that is not mocap is welded to its
//!    parent; the world and everything welded to it is body 0), and not both of them are
//!    static (the world or a mocap body: MuJoCo never collides static with static, so a mocap
//!    body meets neither the world nor another mocap body; checked against MuJoCo in
//!    `tests/all_models.rs`);
//! 3. neither weld body is the other's weld parent, unless one of them is the world
//!    (MuJoCo's default `filterparent`);
//! 4. the body pair is not in a `<contact><exclude>`.
//!
//! Every explicit `<contact><pair>` is added.

use crate::model::{BodyId, GeomId, Model};

/// Body pairs never tested and geom pairs always tested, from every `<contact>` section
/// (filled by the MJCF reader, `mjcf/contact.rs`).
pub(crate) struct ContactRules {
    pub exclude: Vec<(BodyId, BodyId)>,
    pub pairs: Vec<(GeomId, GeomId)>,
}

/// `weld[b]`: the moving body that `b` is rigidly attached to (0 for the world and static
/// bodies).
pub(crate) fn weld_ids(model: &Model) -> Vec<usize> {
    let mut weld = vec![0; model.bodies.len()];
    for b in 1..model.bodies.len() {
        let body = &model.bodies[b];
        weld[b] = if !body.joints.is_empty() || body.mocap { b } else { weld[body.parent.0] };
    }
    weld
}

pub(crate) fn collision_pairs(model: &Model, rules: &ContactRules) -> Vec<(GeomId, GeomId)> {
    let weld = weld_ids(model);
    let weld_parent = |w: usize| weld[model.bodies[w].parent.0];
    let mut out = Vec::new();
    for (i, g1) in model.geoms.iter().enumerate() {
        for (k, g2) in model.geoms.iter().enumerate().skip(i + 1) {
            let compatible = g1.contype & g2.conaffinity != 0 || g2.contype & g1.conaffinity != 0;
            if !compatible {
                continue;
            }
            let (b1, b2) = (g1.body.0, g2.body.0);
            let (w1, w2) = (weld[b1], weld[b2]);
            let is_static = |w: usize| w == 0 || model.bodies[w].mocap;
            if w1 == w2 || (is_static(w1) && is_static(w2)) {
                continue;
            }
            if w1 != 0 && w2 != 0 && (w1 == weld_parent(w2) || w2 == weld_parent(w1)) {
                continue;
            }
            let excluded = rules.exclude.iter().any(|&(x, y)| (x.0 == b1 && y.0 == b2) || (x.0 == b2 && y.0 == b1));
            if excluded {
                continue;
            }
            out.push((GeomId(i), GeomId(k)));
        }
    }
    for &(a, b) in &rules.pairs {
        let p = if a.0 < b.0 { (a, b) } else { (b, a) };
        if !out.contains(&p) {
            out.push(p);
        }
    }
    out.sort_by_key(|&(a, b)| (a.0, b.0));
    out
}
