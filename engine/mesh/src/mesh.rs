//! The distance mesh of a robot and its scene (thesis Sec. 3.6): `n` points `x_i` (link
//! origins, sites, object points) give the vector of all pairwise distances
//!
//! `d = (‖x_1 − x_2‖, ‖x_1 − x_3‖, …, ‖x_{n−1} − x_n‖) ∈ R^{n(n−1)/2}`,
//!
//! in that order (pair `(i, j)`, `i < j`, row-major over the strict upper triangle). Its
//! Jacobian with respect to the robot's velocity coordinates has the rows
//!
//! `∂d_ij/∂q = u_ijᵀ (J_i − J_j)`, `u_ij = (x_i − x_j) / d_ij`,
//!
//! with `J_i` the position Jacobian of point `i` (zero for a point of an object, which the
//! robot does not move), and the manipulability weights `D_man` of Sec. 3.6 ("Handling
//! modeling/measurement errors"): for element `(G, F)` the inter-link Jacobian (the thesis'
//! equation after `W_t = D_man Σ̂⁻¹`, from its reference [289])
//!
//! `J_{G/F} = J_G − J_F + [x_G − x_F]_× J_{F,ω}`
//!
//! (the velocity of point `G` seen from link `F`; expressed in world axes: the rotation
//! `R_0` of the thesis' formula turns both `J` and the direction `r` alike and leaves the
//! quadratic form unchanged), the direction `r = u_GF` the element measures, and the speed
//! `‖ẋ‖` along `r` that reaches the manipulability ellipsoid `ẋᵀ (J Jᵀ)⁻¹ ẋ = 1`:
//!
//! `D_man = ‖ẋ‖² = 1 / (rᵀ (J_{G/F} J_{G/F}ᵀ + λ² I)⁻¹ r)`
//! ([`Manipulability::Ellipsoid`], `λ` keeping the inverse finite).
//!
//! Reading: taken literally, that speed is (nearly) zero for every link pair whose relative
//! Jacobian has rank below 3 — any two links separated by fewer than three joints, and
//! every pair of a planar arm — because the ellipsoid is flat and `r` must lie in it
//! exactly; nearly all close pairs of a humanoid would lose their weight, whether or not
//! their distance can change. The thesis' stated purpose ("elements of the distance mesh
//! leading to singular configurations are weighted less") is met by the rate at which unit
//! joint speed changes the element, `ḋ = rᵀ J q̇`:
//!
//! `D_man = ‖J_{G/F}ᵀ r‖² = rᵀ J_{G/F} J_{G/F}ᵀ r` ([`Manipulability::Transmission`], the default),
//!
//! which equals the ellipsoid reading when `r` is a principal axis of the ellipsoid, is
//! never below it (Cauchy-Schwarz), and is zero exactly when the element's distance cannot
//! change (a stretched arm along its reach). Since `r` is parallel to `x_G − x_F`, the
//! rotational term drops out of `rᵀ J_{G/F}`: the transmission is `‖∂d_GF/∂q‖²`, the squared
//! norm of the element's Jacobian row. Both readings are implemented and tested.

use crate::MeshError;
use mimic_kin::{BodyId, Model, SiteId, Workspace};
use nalgebra::{DMatrix, Matrix3, Matrix3xX, Vector3};

/// Damping `λ` of the ellipsoid reading (m/s per unit joint speed; squared in the formula).
pub const DEFAULT_DAMPING: f64 = 1e-3;

/// How `D_man` is read from the thesis (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Manipulability {
    /// `‖J_{G/F}ᵀ r‖²`: how fast unit joint speed changes the element (default).
    Transmission,
    /// `1 / (rᵀ (J Jᵀ + λ² I)⁻¹ r)`: the speed along `r` on the manipulability ellipsoid,
    /// with damping `λ`.
    Ellipsoid {
        /// The damping `λ`.
        lambda: f64,
    },
}

/// One point of the mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MeshPoint {
    /// The origin of a body (a link) of the robot.
    Body(BodyId),
    /// A site of the robot (a hand, a sole).
    Site(SiteId),
    /// Point `k` of the object points given to [`DistanceMesh::update`] (world frame).
    Object(usize),
}

/// The points, their positions and Jacobians at the last [`DistanceMesh::update`], and the
/// pair list; buffers are sized once, so updates allocate nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceMesh {
    points: Vec<MeshPoint>,
    pairs: Vec<(u32, u32)>,
    nv: usize,
    objects: usize,
    pos: Vec<Vector3<f64>>,
    jac_pos: Vec<Matrix3xX<f64>>,
    jac_rot: Vec<Matrix3xX<f64>>,
    moves: Vec<bool>,
    /// Per-element scratch (distances, manipulability weights) and per-point forces, for
    /// [`DistanceMesh::cost_gradient`].
    scratch_d: Vec<f64>,
    scratch_w: Vec<f64>,
    force: Vec<Vector3<f64>>,
}

impl DistanceMesh {
    /// A mesh over `points` of `model` (at least two; bodies and sites must exist).
    pub fn new(model: &Model, points: Vec<MeshPoint>) -> Result<Self, MeshError> {
        let n = points.len();
        if n < 2 {
            return Err(MeshError::WrongSize { what: "distance mesh points", expected: 2, got: n });
        }
        let mut objects = 0;
        for p in &points {
            match *p {
                MeshPoint::Body(b) if b.0 >= model.bodies.len() => {
                    return Err(MeshError::WrongSize { what: "body index of a mesh point", expected: model.bodies.len(), got: b.0 });
                }
                MeshPoint::Site(s) if s.0 >= model.sites.len() => {
                    return Err(MeshError::WrongSize { what: "site index of a mesh point", expected: model.sites.len(), got: s.0 });
                }
                MeshPoint::Object(k) => objects = objects.max(k + 1),
                _ => {}
            }
        }
        let pairs = (0..n as u32).flat_map(|i| (i + 1..n as u32).map(move |j| (i, j))).collect();
        let moves = points.iter().map(|p| !matches!(p, MeshPoint::Object(_))).collect();
        Ok(DistanceMesh {
            points,
            pairs,
            nv: model.nv,
            objects,
            pos: vec![Vector3::zeros(); n],
            jac_pos: vec![model.jacobian_buffer(); n],
            jac_rot: vec![model.jacobian_buffer(); n],
            moves,
            scratch_d: vec![0.0; n * (n - 1) / 2],
            scratch_w: vec![0.0; n * (n - 1) / 2],
            force: vec![Vector3::zeros(); n],
        })
    }

    /// The mesh of every body origin of `model` but the world, plus `objects` object points:
    /// `n = bodies − 1 + objects` points.
    pub fn all_bodies(model: &Model, objects: usize) -> Result<Self, MeshError> {
        let points = (1..model.bodies.len()).map(|b| MeshPoint::Body(BodyId(b))).chain((0..objects).map(MeshPoint::Object)).collect();
        Self::new(model, points)
    }

    /// Number of elements, `n (n − 1) / 2`.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }
    /// Whether the mesh has no element (never: it has at least two points).
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }
    /// The points, in order.
    pub fn points(&self) -> &[MeshPoint] {
        &self.points
    }
    /// The point pair `(i, j)`, `i < j`, of each element.
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }
    /// The point positions at the last update.
    pub fn positions(&self) -> &[Vector3<f64>] {
        &self.pos
    }

    /// Reads the points' positions and Jacobians from `ws` (filled by [`Model::forward`])
    /// and the object points from `objects` (world frame, as many as the mesh names).
    pub fn update(&mut self, model: &Model, ws: &Workspace, objects: &[Vector3<f64>]) -> Result<(), MeshError> {
        if objects.len() < self.objects {
            return Err(MeshError::WrongSize { what: "object points", expected: self.objects, got: objects.len() });
        }
        if let Some(bad) = objects.iter().flat_map(|p| p.iter()).find(|x| !x.is_finite()) {
            return Err(MeshError::BadValue { what: "object point coordinate", value: *bad, expected: "finite" });
        }
        for (k, p) in self.points.iter().enumerate() {
            match *p {
                MeshPoint::Body(b) => {
                    self.pos[k] = *ws.body_position(b);
                    model.point_jacobian(ws, b, &self.pos[k], &mut self.jac_pos[k], &mut self.jac_rot[k])?;
                }
                MeshPoint::Site(s) => {
                    self.pos[k] = *ws.site_position(s);
                    model.site_jacobian(ws, s, &mut self.jac_pos[k], &mut self.jac_rot[k])?;
                }
                MeshPoint::Object(o) => {
                    self.pos[k] = objects[o];
                    self.jac_pos[k].fill(0.0);
                    self.jac_rot[k].fill(0.0);
                }
            }
        }
        Ok(())
    }

    /// The distances `d` (length [`DistanceMesh::len`]).
    pub fn distances(&self, d: &mut [f64]) -> Result<(), MeshError> {
        self.check_len("distances", d.len())?;
        for (out, &(i, j)) in d.iter_mut().zip(&self.pairs) {
            *out = (self.pos[i as usize] - self.pos[j as usize]).norm();
        }
        Ok(())
    }

    /// The Jacobian `∂d/∂q`, (len, nv), overwritten. An element whose two points coincide
    /// has no direction and gets a zero row.
    pub fn jacobian(&self, jac: &mut DMatrix<f64>) -> Result<(), MeshError> {
        if jac.nrows() != self.len() || jac.ncols() != self.nv {
            return Err(MeshError::WrongSize {
                what: "mesh Jacobian elements (rows x columns)",
                expected: self.len() * self.nv,
                got: jac.len(),
            });
        }
        for (row, &(i, j)) in self.pairs.iter().enumerate() {
            let (i, j) = (i as usize, j as usize);
            let diff = self.pos[i] - self.pos[j];
            let dist = diff.norm();
            if dist < 1e-12 || !(self.moves[i] || self.moves[j]) {
                jac.row_mut(row).fill(0.0);
                continue;
            }
            let u = diff / dist;
            for c in 0..self.nv {
                let a = self.jac_pos[i].column(c);
                let b = self.jac_pos[j].column(c);
                jac[(row, c)] = u.x * (a[0] - b[0]) + u.y * (a[1] - b[1]) + u.z * (a[2] - b[2]);
            }
        }
        Ok(())
    }

    /// The manipulability weights `D_man` of every element, read as `reading` (module
    /// doc); 0 for an element of two object points or of coinciding points.
    pub fn manipulability(&mut self, reading: Manipulability, dman: &mut [f64]) -> Result<(), MeshError> {
        self.check_len("manipulability weights", dman.len())?;
        if let Manipulability::Ellipsoid { lambda } = reading
            && !(lambda.is_finite() && lambda > 0.0)
        {
            return Err(MeshError::BadValue { what: "manipulability damping", value: lambda, expected: "finite and > 0" });
        }
        for (k, &(g, f)) in self.pairs.iter().enumerate() {
            let (g, f) = (g as usize, f as usize);
            let diff = self.pos[g] - self.pos[f];
            let dist = diff.norm();
            if dist < 1e-12 || !(self.moves[g] || self.moves[f]) {
                dman[k] = 0.0;
                continue;
            }
            let r = diff / dist;
            dman[k] = match reading {
                // rᵀ [x_G − x_F]_× J_{F,ω} = 0 (r is parallel to x_G − x_F), so the
                // transmission is the squared norm of the element's Jacobian row.
                Manipulability::Transmission => {
                    let (a, b) = (self.jac_pos[g].as_slice(), self.jac_pos[f].as_slice());
                    a.chunks_exact(3)
                        .zip(b.chunks_exact(3))
                        .map(|(a, b)| (r.x * (a[0] - b[0]) + r.y * (a[1] - b[1]) + r.z * (a[2] - b[2])).powi(2))
                        .sum()
                }
                Manipulability::Ellipsoid { lambda } => {
                    // J_{G/F} = J_G − J_F + [x_G − x_F]_× J_{F,ω}, and A = J Jᵀ + λ² I summed
                    // column by column (3 x 3, on the stack: no allocation)
                    let mut a = Matrix3::identity() * (lambda * lambda);
                    for c in 0..self.nv {
                        let w = self.jac_rot[f].column(c);
                        let cross = diff.cross(&Vector3::new(w[0], w[1], w[2]));
                        let col: Vector3<f64> = self.jac_pos[g].column(c) - self.jac_pos[f].column(c) + cross;
                        a += col * col.transpose();
                    }
                    let q = a.cholesky().map_or(f64::INFINITY, |ch| r.dot(&ch.solve(&r)));
                    if q.is_finite() && q > 0.0 { 1.0 / q } else { 0.0 }
                }
            };
        }
        Ok(())
    }

    /// The cost of Sec. 3.6 at the last update and its gradient with respect to `q`:
    ///
    /// `d_rel[i] = (d̃[i] − d̂[i]) / d̂[i]`, `c_cf = Σ_i W[i] d_rel[i]²`,
    /// `∂c_cf/∂q = Σ_i (2 W[i] d_rel[i] / d̂[i]) u_iᵀ (J_a − J_b)`,
    ///
    /// with `W = weights` (from `f(Σ̂⁻¹)`, [`crate::cost`]; elements of weight 0 are left
    /// out, and only they may have `d̂[i] = 0`), times `D_man` at the current
    /// posture when `manipulability` is given (`W_t = D_man Σ̂⁻¹`). The sum is gathered per
    /// point (`J_aᵀ` times the summed pulls on point `a`), so it costs `O(m + n nv)`
    /// rather than forming the `(m, nv)` Jacobian. Allocates nothing. Returns `c_cf`.
    pub fn cost_gradient(
        &mut self,
        reference: &[f64],
        weights: &[f64],
        manipulability: Option<Manipulability>,
        grad: &mut [f64],
    ) -> Result<f64, MeshError> {
        self.check_len("reference mesh", reference.len())?;
        self.check_len("mesh weights", weights.len())?;
        if grad.len() != self.nv {
            return Err(MeshError::WrongSize { what: "cost gradient", expected: self.nv, got: grad.len() });
        }
        if let Some(&bad) = weights.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
            return Err(MeshError::BadValue { what: "mesh weight", value: bad, expected: "finite and >= 0" });
        }
        // Elements of weight 0 take no part: points that coincide (d̂ = 0, no relative
        // deviation) or constant distances the robot's geometry imposes carry weight 0.
        if let Some((&bad, _)) = reference.iter().zip(weights).find(|(d, w)| **w > 0.0 && !(d.is_finite() && **d > 0.0)) {
            return Err(MeshError::BadValue {
                what: "reference mesh element",
                value: bad,
                expected: "finite and > 0 where its weight is > 0",
            });
        }
        let mut d = std::mem::take(&mut self.scratch_d);
        let mut dman = std::mem::take(&mut self.scratch_w);
        self.distances(&mut d)?;
        match manipulability {
            Some(reading) => self.manipulability(reading, &mut dman)?,
            None => dman.fill(1.0),
        }
        self.force.fill(Vector3::zeros());
        let mut cost = 0.0;
        for (k, &(a, b)) in self.pairs.iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            if weights[k] == 0.0 {
                continue;
            }
            let w = weights[k] * dman[k];
            let rel = (d[k] - reference[k]) / reference[k];
            cost += w * rel * rel;
            if d[k] < 1e-12 {
                continue;
            }
            let pull = (self.pos[a] - self.pos[b]) * (2.0 * w * rel / (reference[k] * d[k]));
            self.force[a] += pull;
            self.force[b] -= pull;
        }
        self.scratch_d = d;
        self.scratch_w = dman;
        grad.fill(0.0);
        for (p, f) in self.force.iter().enumerate() {
            if !self.moves[p] {
                continue;
            }
            let j = &self.jac_pos[p];
            for (c, g) in grad.iter_mut().enumerate() {
                *g += f.x * j[(0, c)] + f.y * j[(1, c)] + f.z * j[(2, c)];
            }
        }
        Ok(cost)
    }

    fn check_len(&self, what: &'static str, got: usize) -> Result<(), MeshError> {
        if got == self.len() { Ok(()) } else { Err(MeshError::WrongSize { what, expected: self.len(), got }) }
    }
}
