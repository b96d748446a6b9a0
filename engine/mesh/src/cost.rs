//! Importance weights, the relative-deviation cost `c_cf` and the complexity reductions of
//! thesis Sec. 3.6.
//!
//! **Weights.** The thesis takes `W_t = f(Σ̂_s,t⁻¹)` "such that `W_t` is positive definite"
//! and leaves `f` open. Here (`W_t` diagonal, as `Σ̂_s,t` is)
//!
//! ```text
//! W_t[i] = max( (1/Σ̂_s,t,i) / max_j (1/Σ̂_s,t,j),  floor ) = max( min_j Σ̂_s,t,j / Σ̂_s,t,i, floor )
//! ```
//!
//! ([`weights_from_variance`]): the inverse variance normalised so that its largest element
//! is 1, which makes `c_cf` dimensionless and comparable across time steps and tasks, and an
//! optional floor `0 ≤ floor ≤ 1`. Every `W_t[i]` is already `> 0` for finite variances, so
//! `W_t` is positive definite with `floor = 0`; the floor bounds its condition number by
//! `1/floor` where variances span many magnitudes (which the thesis notes they do).
//! Elements of weight 0 take no part in the cost (the convention of
//! [`crate::mesh::DistanceMesh::cost_gradient`]); the reductions below produce such weights
//! ([`restrict_weights`]).
//!
//! **Cost.** With the reproduced mesh `d̃_t(q_t)` and the reference `d̂_t`,
//!
//! ```text
//! d_rel[i] = (d̃[i] - d̂[i]) / d̂[i],    c_cf = d_relᵀ W_t d_rel = Σ_i W[i] d_rel[i]²,
//! ∂c_cf/∂d̃[i] = 2 W[i] d_rel[i] / d̂[i]
//! ```
//!
//! ([`cost_cf`]; chain it with the mesh Jacobian `∂d̃/∂q` for the IK), or as a residual
//! `r[i] = √W[i] d_rel[i]` with `∂r/∂d̃ = diag(√W[i]/d̂[i])` for a Gauss-Newton / DLS task
//! ([`weighted_residual`]).
//!
//! **Complexity reductions** (thesis Sec. 3.6, "Complexity reduction"), both computed once
//! from the weights and the reference summed (or averaged — the selections are invariant to
//! a common scale) over time, as the thesis recommends to avoid discontinuities:
//! [`select_largest`] keeps the largest weights; [`select_springs`] ranks by the spring
//! energy ellipsoids of (3.25) and `c_r`.

use crate::MeshError;
use nalgebra::{Matrix3, Vector3};

fn check_same(what: &'static str, got: usize, expected: usize) -> Result<(), MeshError> {
    if got != expected {
        return Err(MeshError::WrongSize { what, expected, got });
    }
    Ok(())
}

fn check_weights(w: &[f64]) -> Result<(), MeshError> {
    if let Some(&bad) = w.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        return Err(MeshError::BadValue { what: "mesh weight", value: bad, expected: "finite and >= 0" });
    }
    Ok(())
}

/// `W_t = f(Σ̂_s,t⁻¹)`: `w[i] = max(min_j var[j] / var[i], floor)` (module docs), from the
/// GMR variance `var` (the diagonal of `Σ̂_s,t`). No allocation.
///
/// # Errors
/// [`MeshError::WrongSize`] for `w.len() != var.len()`, [`MeshError::Empty`] for no
/// elements, [`MeshError::BadValue`] for a variance that is not finite and `> 0` or a floor
/// outside `[0, 1]`.
pub fn weights_from_variance(var: &[f64], floor: f64, w: &mut [f64]) -> Result<(), MeshError> {
    check_same("weights", w.len(), var.len())?;
    if var.is_empty() {
        return Err(MeshError::Empty { what: "mesh variance" });
    }
    if !(0.0..=1.0).contains(&floor) {
        return Err(MeshError::BadValue { what: "weight floor", value: floor, expected: "in [0, 1]" });
    }
    if let Some(&bad) = var.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        return Err(MeshError::BadValue { what: "mesh variance", value: bad, expected: "finite and > 0" });
    }
    let min = var.iter().copied().fold(f64::INFINITY, f64::min);
    for (wi, &vi) in w.iter_mut().zip(var) {
        *wi = (min / vi).max(floor);
    }
    Ok(())
}

/// The relative deviation `d_rel[i] = (d̃[i] - d̂[i]) / d̂[i]` into `out`.
///
/// # Errors
/// [`MeshError::WrongSize`] for slices of different lengths, [`MeshError::BadValue`] for a
/// reference element that is not finite and `> 0`.
pub fn relative_deviation(d_tilde: &[f64], d_hat: &[f64], out: &mut [f64]) -> Result<(), MeshError> {
    check_same("reproduced mesh", d_tilde.len(), d_hat.len())?;
    check_same("relative deviation", out.len(), d_hat.len())?;
    for ((o, &dt), &dh) in out.iter_mut().zip(d_tilde).zip(d_hat) {
        if !(dh.is_finite() && dh > 0.0) {
            return Err(MeshError::BadValue { what: "reference mesh element", value: dh, expected: "finite and > 0" });
        }
        *o = (dt - dh) / dh;
    }
    Ok(())
}

/// Checks the cost inputs: equal lengths, weights finite `>= 0`, `d̂ > 0` where `w > 0`.
fn check_cost_inputs(d_tilde: &[f64], d_hat: &[f64], w: &[f64]) -> Result<(), MeshError> {
    check_same("reproduced mesh", d_tilde.len(), d_hat.len())?;
    check_same("mesh weights", w.len(), d_hat.len())?;
    check_weights(w)?;
    if let Some((&bad, _)) = d_hat.iter().zip(w).find(|(d, w)| **w > 0.0 && !(d.is_finite() && **d > 0.0)) {
        return Err(MeshError::BadValue { what: "reference mesh element", value: bad, expected: "finite and > 0 where its weight is > 0" });
    }
    Ok(())
}

/// The cost `c_cf = Σ_i W[i] ((d̃[i] - d̂[i]) / d̂[i])²` and, if `grad` is given, its
/// gradient `∂c_cf/∂d̃[i] = 2 W[i] (d̃[i] - d̂[i]) / d̂[i]²` (0 where `W[i] = 0`). Elements
/// of weight 0 take no part and may have `d̂[i] = 0`. `O(m)`, no allocation.
///
/// # Errors
/// [`MeshError::WrongSize`] for slices of different lengths, [`MeshError::BadValue`] for a
/// weight that is not finite and `>= 0` or a reference element not `> 0` where its weight
/// is `> 0`.
pub fn cost_cf(d_tilde: &[f64], d_hat: &[f64], w: &[f64], grad: Option<&mut [f64]>) -> Result<f64, MeshError> {
    check_cost_inputs(d_tilde, d_hat, w)?;
    let mut cost = 0.0;
    match grad {
        Some(grad) => {
            check_same("cost gradient", grad.len(), d_hat.len())?;
            for i in 0..w.len() {
                if w[i] == 0.0 {
                    grad[i] = 0.0;
                    continue;
                }
                let rel = (d_tilde[i] - d_hat[i]) / d_hat[i];
                cost += w[i] * rel * rel;
                grad[i] = 2.0 * w[i] * rel / d_hat[i];
            }
        }
        None => {
            for i in 0..w.len() {
                if w[i] != 0.0 {
                    let rel = (d_tilde[i] - d_hat[i]) / d_hat[i];
                    cost += w[i] * rel * rel;
                }
            }
        }
    }
    Ok(cost)
}

/// `c_cf` as a least-squares residual for a Gauss-Newton or damped-least-squares IK task:
/// `r[i] = √W[i] (d̃[i] - d̂[i]) / d̂[i]`, so `c_cf = ‖r‖²`, and the row scales
/// `scale[i] = √W[i] / d̂[i] = ∂r[i]/∂d̃[i]`, so the task Jacobian is
/// `diag(scale) · ∂d̃/∂q`. Both 0 where `W[i] = 0`. No allocation.
///
/// # Errors
/// As [`cost_cf`], and [`MeshError::WrongSize`] for `r` or `scale` of the wrong length.
pub fn weighted_residual(d_tilde: &[f64], d_hat: &[f64], w: &[f64], r: &mut [f64], scale: &mut [f64]) -> Result<(), MeshError> {
    check_cost_inputs(d_tilde, d_hat, w)?;
    check_same("residual", r.len(), d_hat.len())?;
    check_same("residual scale", scale.len(), d_hat.len())?;
    for i in 0..w.len() {
        if w[i] == 0.0 {
            r[i] = 0.0;
            scale[i] = 0.0;
        } else {
            scale[i] = w[i].sqrt() / d_hat[i];
            r[i] = scale[i] * (d_tilde[i] - d_hat[i]);
        }
    }
    Ok(())
}

/// How many mesh elements a reduction keeps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Keep {
    /// A fraction in `[0, 1]` of the `M` elements: `round(fraction · M)` of them.
    Fraction(f64),
    /// An exact count `<= M`.
    Count(usize),
}

impl Keep {
    /// The number of elements kept out of `total`.
    ///
    /// # Errors
    /// [`MeshError::BadValue`] for a fraction outside `[0, 1]` or a count above `total`.
    pub fn count(self, total: usize) -> Result<usize, MeshError> {
        match self {
            Keep::Fraction(f) if (0.0..=1.0).contains(&f) => Ok(((f * total as f64).round() as usize).min(total)),
            Keep::Fraction(f) => Err(MeshError::BadValue { what: "fraction of mesh elements kept", value: f, expected: "in [0, 1]" }),
            Keep::Count(n) if n <= total => Ok(n),
            Keep::Count(n) => Err(MeshError::BadValue {
                what: "count of mesh elements kept",
                value: n as f64,
                expected: "at most the number of mesh elements",
            }),
        }
    }
}

/// The first reduction of the thesis: the indices (ascending) of the `keep` largest weights
/// (ties: the lower index first). Pass the weights summed over time for one subset for the
/// whole motion. The thesis warns that this may leave links out of the cost, which then
/// drift in the null space; [`select_springs`] does not.
///
/// # Errors
/// [`MeshError::BadValue`] for a weight not finite and `>= 0` or a bad `keep`.
pub fn select_largest(w: &[f64], keep: Keep) -> Result<Vec<usize>, MeshError> {
    check_weights(w)?;
    let n = keep.count(w.len())?;
    let mut idx: Vec<usize> = (0..w.len()).collect();
    idx.sort_by(|&a, &b| w[b].total_cmp(&w[a]).then(a.cmp(&b)));
    idx.truncate(n);
    idx.sort_unstable();
    Ok(idx)
}

/// The weights restricted to a selection: `out[i] = w[i]` for `i` in `kept`, else 0 (the
/// elements of weight 0 take no part in [`cost_cf`] or the mesh's cost gradient).
///
/// # Errors
/// [`MeshError::WrongSize`] for `out.len() != w.len()`, [`MeshError::OutOfRange`] for an
/// index past the mesh.
pub fn restrict_weights(w: &[f64], kept: &[usize], out: &mut [f64]) -> Result<(), MeshError> {
    check_same("restricted weights", out.len(), w.len())?;
    if let Some(&bad) = kept.iter().find(|&&i| i >= w.len()) {
        return Err(MeshError::OutOfRange { what: "kept mesh element", index: bad, len: w.len() });
    }
    out.fill(0.0);
    for &i in kept {
        out[i] = w[i];
    }
    Ok(())
}

/// The springs of a mesh for (3.25): per element `j` between points `(a, b)`, the stiffness
/// matrix `D_j = D_j R_j diag(1,0,0) R_jᵀ = (W_jj / (d̂_jᵀ d̂_j)) u_j u_jᵀ`, with the
/// reference difference vector `d̂_j = x̂_a - x̂_b ∈ R³` and `u_j = d̂_j/‖d̂_j‖`.
struct Springs {
    n: usize,
    ends: Vec<(usize, usize)>,
    stiffness: Vec<Matrix3<f64>>,
    /// Per point, the springs attached to it.
    attached: Vec<Vec<usize>>,
}

impl Springs {
    fn new(points: &[Vector3<f64>], pairs: &[(u32, u32)], w: &[f64]) -> Result<Self, MeshError> {
        check_same("mesh weights", w.len(), pairs.len())?;
        check_weights(w)?;
        let n = points.len();
        if let Some(p) = points.iter().find(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(MeshError::BadValue {
                what: "reference point coordinate",
                value: p.iter().copied().find(|c| !c.is_finite()).unwrap_or(f64::NAN),
                expected: "finite",
            });
        }
        let mut ends = Vec::with_capacity(pairs.len());
        let mut stiffness = Vec::with_capacity(pairs.len());
        let mut attached = vec![Vec::new(); n];
        for (j, (&(a, b), &wj)) in pairs.iter().zip(w).enumerate() {
            let (a, b) = (a as usize, b as usize);
            for p in [a, b] {
                if p >= n {
                    return Err(MeshError::OutOfRange { what: "mesh pair point", index: p, len: n });
                }
            }
            if a == b {
                return Err(MeshError::BadValue {
                    what: "mesh pair joining a point to itself",
                    value: a as f64,
                    expected: "two different points",
                });
            }
            let d = points[a] - points[b];
            let dd = d.norm_squared();
            let k = if wj == 0.0 {
                Matrix3::zeros()
            } else if dd > 0.0 {
                d * d.transpose() * (wj / (dd * dd))
            } else {
                return Err(MeshError::BadValue { what: "reference distance of a weighted spring", value: dd.sqrt(), expected: "> 0" });
            };
            ends.push((a, b));
            stiffness.push(k);
            attached[a].push(j);
            attached[b].push(j);
        }
        Ok(Self { n, ends, stiffness, attached })
    }

    /// `Σ_j D_j` over the active springs at point `i`, leaving out `skip`.
    fn point_stiffness(&self, i: usize, active: &[bool], skip: Option<usize>) -> Matrix3<f64> {
        let mut k = Matrix3::zeros();
        for &j in &self.attached[i] {
            if active[j] && Some(j) != skip {
                k += self.stiffness[j];
            }
        }
        k
    }
}

/// The volume `v = √det((Σ_j D_j)⁻¹) = 1/√det(Σ_j D_j)` of the unit energy ellipsoid, or
/// `None` where it is unbounded: `det K ≤ 1e-12 (tr K)³`, i.e. the point can move along a
/// direction no spring resists.
fn volume(k: &Matrix3<f64>) -> Option<f64> {
    let det = k.determinant();
    let tr = k.trace();
    if tr > 0.0 && det > 1e-12 * tr * tr * tr { Some(1.0 / det.sqrt()) } else { None }
}

/// The spring-volume cost of a selection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringCost {
    /// `c_r = Σ_i v_i`; `+∞` when some point is not held in all three directions.
    pub c_r: f64,
    /// The number of points whose energy ellipsoid is unbounded.
    pub singular_points: usize,
    /// `Σ v_i` over the points whose ellipsoid is bounded.
    pub finite_sum: f64,
}

/// `c_r` of (3.25) for the springs `kept` of a mesh with reference points `points` (`x̂_i`,
/// `n`), element end points `pairs` (`M`, as [`crate::mesh::DistanceMesh::pairs`]) and
/// weights `w` (`M`):
///
/// ```text
/// E_i = ½ Δs_iᵀ (Σ_j D_j) Δs_i                     (3.25, springs j attached to x_i)
/// v_i = √det((Σ_j D_j)⁻¹),   c_r = Σ_{i=1..n} v_i
/// D_j = W_jj / (d̂_jᵀ d̂_j) · R_j diag(1,0,0) R_jᵀ = W_jj d̂_j d̂_jᵀ / ‖d̂_j‖⁴
/// ```
///
/// `d̂_j` is read as the reference *difference vector* `x̂_a - x̂_b` of element `j` (the
/// thesis uses it as a 3-vector: `R_j` aligns `[1,0,0]ᵀ` with it), so `D_j ‖d̂_j‖² = W_jj`
/// matches `c_cf`'s `W_jj (s_j/‖d̂_j‖)²` with the spring displacement `s_j = d̃_j - d̂_j`:
/// each spring's energy is its share of `c_cf`. As in the thesis, each point is looked at
/// with the other end points held.
///
/// # Errors
/// [`MeshError::WrongSize`] for `w.len() != pairs.len()`, [`MeshError::OutOfRange`] for a
/// pair or kept index out of range, [`MeshError::BadValue`] for bad weights or points or a
/// weighted spring of zero length.
pub fn spring_cost(points: &[Vector3<f64>], pairs: &[(u32, u32)], w: &[f64], kept: &[usize]) -> Result<SpringCost, MeshError> {
    let springs = Springs::new(points, pairs, w)?;
    let mut active = vec![false; pairs.len()];
    for &j in kept {
        if j >= pairs.len() {
            return Err(MeshError::OutOfRange { what: "kept mesh element", index: j, len: pairs.len() });
        }
        active[j] = true;
    }
    let mut cost = SpringCost { c_r: 0.0, singular_points: 0, finite_sum: 0.0 };
    for i in 0..springs.n {
        match volume(&springs.point_stiffness(i, &active, None)) {
            Some(v) => cost.finite_sum += v,
            None => cost.singular_points += 1,
        }
    }
    cost.c_r = if cost.singular_points > 0 { f64::INFINITY } else { cost.finite_sum };
    Ok(cost)
}

/// The result of [`select_springs`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpringSelection {
    /// The kept mesh elements, ascending.
    pub kept: Vec<usize>,
    /// The removed elements in the order they were removed (first removed first): the
    /// selection for any smaller count is `kept` plus none of these, for any larger count
    /// `kept` plus the last ones of this list.
    pub removal_order: Vec<usize>,
    /// The spring-volume cost of `kept`.
    pub cost: SpringCost,
}

/// The change of the cost when one spring is removed: (points turned singular, change of
/// the finite volume sum), compared lexicographically.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
struct Delta {
    singular: i64,
    volume: f64,
}

/// The second, "elaborate" reduction of the thesis: successive removal of springs ranked by
/// the energy ellipsoids of (3.25) ([`spring_cost`]).
///
/// Reading: "Through a successive removal of springs it is investigated how well the points
/// are fixed … During the selection process only the elements minimizing `c_r` are chosen"
/// is implemented as greedy backward elimination: starting from all `M` springs, remove at
/// each step the spring whose removal leaves the smallest `c_r`, until `keep` remain. While
/// every point is held, `c_r` is finite and the rule is exactly that; once points can no
/// longer all be held (fewer springs than the points need, or a point whose last springs
/// are coplanar) `c_r = ∞` for every choice, so the rule is made lexicographic: first the
/// fewest unbounded ellipsoids, then the smallest `Σ v_i` over the bounded ones. Ties (equal
/// change, e.g. springs of weight 0, which change nothing) go to the lower weight, then the
/// lower index. Removing one spring changes only its two end points' ellipsoids, so each
/// step re-ranks only the springs at those points: `O(M (n + deg))` per step.
///
/// Pass weights and reference points summed or averaged over time (the ranking is
/// invariant to a common scale of `w` and to a translation of the points) for one subset
/// for the whole motion, as the thesis recommends.
///
/// # Errors
/// As [`spring_cost`], and [`MeshError::BadValue`] for a bad `keep`.
pub fn select_springs(points: &[Vector3<f64>], pairs: &[(u32, u32)], w: &[f64], keep: Keep) -> Result<SpringSelection, MeshError> {
    let springs = Springs::new(points, pairs, w)?;
    let m = pairs.len();
    let target = keep.count(m)?;
    let mut active = vec![true; m];
    let mut vol: Vec<Option<f64>> = (0..springs.n).map(|i| volume(&springs.point_stiffness(i, &active, None))).collect();
    let delta_of = |j: usize, active: &[bool], vol: &[Option<f64>]| {
        let (a, b) = springs.ends[j];
        let mut d = Delta { singular: 0, volume: 0.0 };
        for p in [a, b] {
            match vol[p] {
                Some(v) => d.volume -= v,
                None => d.singular -= 1,
            }
            match volume(&springs.point_stiffness(p, active, Some(j))) {
                Some(v) => d.volume += v,
                None => d.singular += 1,
            }
        }
        d
    };
    let mut delta: Vec<Delta> = (0..m).map(|j| delta_of(j, &active, &vol)).collect();
    let mut removal_order = Vec::with_capacity(m - target);
    for _ in target..m {
        let mut best: Option<usize> = None;
        for j in (0..m).filter(|&j| active[j]) {
            best = match best {
                None => Some(j),
                Some(b) => {
                    let better = match delta[j].partial_cmp(&delta[b]) {
                        Some(std::cmp::Ordering::Less) => true,
                        Some(std::cmp::Ordering::Equal) => w[j] < w[b],
                        _ => false,
                    };
                    Some(if better { j } else { b })
                }
            };
        }
        let Some(j) = best else { break };
        active[j] = false;
        removal_order.push(j);
        let (a, b) = springs.ends[j];
        for p in [a, b] {
            vol[p] = volume(&springs.point_stiffness(p, &active, None));
        }
        for p in [a, b] {
            for &s in &springs.attached[p] {
                if active[s] {
                    delta[s] = delta_of(s, &active, &vol);
                }
            }
        }
    }
    let kept: Vec<usize> = (0..m).filter(|&j| active[j]).collect();
    let cost = spring_cost(points, pairs, w, &kept)?;
    Ok(SpringSelection { kept, removal_order, cost })
}
