//! The avoider's obstacle inputs: spheres, axis-aligned boxes, capsules and convex meshes
//! (parry3d-f64 hulls), read from the parameters at build time and updated in place from the
//! inputs every step (no allocation; a bad record fails the step naming the obstacle).
//!
//! | kind | parameter (start value of the input) | input | record per obstacle |
//! |---|---|---|---|
//! | sphere | `spheres` | `spheres` | `[c_1..c_m, r]` |
//! | box | `boxes` | `boxes` | `[c_1..c_m, h_1..h_m]` (half extents) |
//! | capsule | `capsules` | `capsules` | `[a_1..a_m, b_1..b_m, r]` |
//! | convex mesh (3D) | `mesh_vertices` (`[x, y, z]*`) and `mesh_counts` (vertices per mesh; default: one mesh) | `mesh_offsets` | `[t_x, t_y, t_z]` (translation of the hull) |
//!
//! Only the kinds given in the parameters get an input.

use mimic_cosim::{ParamError, Params};
use mimic_plan::Obstacle;

use super::invalid;

/// An obstacle kind and the layout of its records.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Sphere,
    Box,
    Capsule,
    Mesh,
}

impl Kind {
    /// The input (and, except meshes, parameter) name.
    pub fn input(self) -> &'static str {
        match self {
            Kind::Sphere => "spheres",
            Kind::Box => "boxes",
            Kind::Capsule => "capsules",
            Kind::Mesh => "mesh_offsets",
        }
    }

    fn noun(self) -> &'static str {
        match self {
            Kind::Sphere => "sphere",
            Kind::Box => "box",
            Kind::Capsule => "capsule",
            Kind::Mesh => "mesh",
        }
    }

    /// Numbers per obstacle in dimension `m`.
    pub fn record(self, m: usize) -> usize {
        match self {
            Kind::Sphere => m + 1,
            Kind::Box => 2 * m,
            Kind::Capsule => 2 * m + 1,
            Kind::Mesh => 3,
        }
    }

    fn layout(self, m: usize) -> String {
        match self {
            Kind::Sphere => format!("[c_1..c_{m}, r] per sphere"),
            Kind::Box => format!("[c_1..c_{m}, h_1..h_{m}] per box"),
            Kind::Capsule => format!("[a_1..a_{m}, b_1..b_{m}, r] per capsule"),
            Kind::Mesh => "[t_x, t_y, t_z] per mesh".into(),
        }
    }
}

/// One kind's obstacles: `obstacles[first..first + count]`, and the start value of its input.
#[derive(Debug, Clone)]
pub struct Group {
    pub kind: Kind,
    pub first: usize,
    pub count: usize,
    pub start: Vec<f64>,
}

/// All obstacles of the avoider, grouped by kind.
#[derive(Debug, Clone)]
pub struct ObstacleInputs {
    m: usize,
    pub groups: Vec<Group>,
    pub obstacles: Vec<Obstacle>,
}

impl ObstacleInputs {
    /// Reads the obstacle parameters for a reference of dimension `m`.
    pub fn from_params(p: &Params, m: usize) -> Result<Self, ParamError> {
        let mut me = Self { m, groups: Vec::new(), obstacles: Vec::new() };
        for kind in [Kind::Sphere, Kind::Box, Kind::Capsule] {
            let flat = p.f64_vec_or(kind.input(), &[])?;
            if flat.is_empty() {
                continue;
            }
            let rec = kind.record(m);
            if flat.len() % rec != 0 {
                return Err(invalid(
                    kind.input(),
                    format!("{} numbers", flat.len()),
                    format!("expected a multiple of {rec} ({})", kind.layout(m)),
                ));
            }
            let first = me.obstacles.len();
            for (k, r) in flat.chunks_exact(rec).enumerate() {
                let o = match kind {
                    Kind::Sphere => Obstacle::sphere(&r[..m], r[m]),
                    Kind::Box => Obstacle::cuboid(&r[..m], &r[m..]),
                    _ => Obstacle::capsule(&r[..m], &r[m..2 * m], r[2 * m]),
                }
                .map_err(|e| invalid(kind.input(), format!("{} {k}", kind.noun()), e))?;
                me.obstacles.push(o);
            }
            me.groups.push(Group { kind, first, count: flat.len() / rec, start: flat });
        }
        let vertices = p.f64_vec_or("mesh_vertices", &[])?;
        let counts = p.f64_vec_or("mesh_counts", &[])?;
        if vertices.is_empty() {
            if !counts.is_empty() {
                return Err(invalid("mesh_counts", format!("{counts:?}"), "given without mesh_vertices"));
            }
            return Ok(me);
        }
        if m != 3 {
            return Err(invalid(
                "mesh_vertices",
                format!("{} numbers", vertices.len()),
                format!("convex meshes are 3D, the reference is {m}D"),
            ));
        }
        if vertices.len() % 3 != 0 {
            return Err(invalid("mesh_vertices", format!("{} numbers", vertices.len()), "expected [x, y, z] per vertex"));
        }
        let total = vertices.len() / 3;
        let counts: Vec<usize> = if counts.is_empty() {
            vec![total]
        } else {
            counts
                .iter()
                .map(|&c| {
                    (c.is_finite() && c >= 4.0 && c.fract() == 0.0)
                        .then_some(c as usize)
                        .ok_or_else(|| invalid("mesh_counts", c, "vertex counts must be integers >= 4"))
                })
                .collect::<Result<_, _>>()?
        };
        if counts.iter().sum::<usize>() != total {
            return Err(invalid("mesh_counts", format!("{counts:?}"), format!("must add up to the {total} vertices of mesh_vertices")));
        }
        let first = me.obstacles.len();
        let mut at = 0;
        for (k, &c) in counts.iter().enumerate() {
            let o = Obstacle::convex_mesh(&vertices[3 * at..3 * (at + c)]).map_err(|e| invalid("mesh_vertices", format!("mesh {k}"), e))?;
            me.obstacles.push(o);
            at += c;
        }
        me.groups.push(Group { kind: Kind::Mesh, first, count: counts.len(), start: vec![0.0; 3 * counts.len()] });
        Ok(me)
    }

    /// Copies the input `flat` of group `g` into its obstacles in place. A non-finite number,
    /// a radius or half extent `<= 0` is an error naming the obstacle.
    pub fn update(&mut self, g: usize, flat: &[f64]) -> Result<(), String> {
        let m = self.m;
        let group = &self.groups[g];
        let kind = group.kind;
        let rec = kind.record(m);
        let obstacles = &mut self.obstacles[group.first..group.first + group.count];
        for (k, (r, o)) in flat.chunks_exact(rec).zip(obstacles).enumerate() {
            let finite = r.iter().all(|v| v.is_finite());
            let ok = finite
                && match kind {
                    Kind::Sphere => r[m] > 0.0,
                    Kind::Box => r[m..].iter().all(|&h| h > 0.0),
                    Kind::Capsule => r[2 * m] > 0.0,
                    Kind::Mesh => true,
                };
            if !ok {
                let what = match kind {
                    Kind::Sphere => "a non-finite centre or a radius <= 0",
                    Kind::Box => "a non-finite centre or a half extent <= 0",
                    Kind::Capsule => "non-finite end points or a radius <= 0",
                    Kind::Mesh => "a non-finite offset",
                };
                return Err(format!("{} input: {} {k} has {what} ({r:?})", kind.input(), kind.noun()));
            }
            match o {
                Obstacle::Sphere { c, r: radius } => {
                    c.copy_from_slice(&r[..m]);
                    *radius = r[m];
                }
                Obstacle::Box { c, h } => {
                    c.copy_from_slice(&r[..m]);
                    h.copy_from_slice(&r[m..]);
                }
                Obstacle::Capsule { a, b, r: radius } => {
                    a.copy_from_slice(&r[..m]);
                    b.copy_from_slice(&r[m..2 * m]);
                    *radius = r[2 * m];
                }
                Obstacle::ConvexMesh(mesh) => mesh.offset.copy_from_slice(r),
            }
        }
        Ok(())
    }
}
