//! Path similarity measures E1-E4 (Sec. 2.5, (2.18)-(2.19)).

use crate::error::{LteError, Result};
use crate::operator::{OperatorSpec, Umbrella};
use crate::rotation::{apply, best_rotation_into};
use crate::rows::RowSystem;
use crate::trajectory::Trajectory;

fn same_shape(a: &Trajectory, b: &Trajectory) -> Result<()> {
    if a.points().len() != b.points().len() || a.dim() != b.dim() {
        return Err(LteError::ShapeMismatch {
            what: "deformed trajectory points (n x m)",
            expected: a.points().len(),
            got: b.points().len(),
        });
    }
    Ok(())
}

/// `E1 = ||L P_s - Delta||_F^2` (2.18) with `Delta = L P` for the operator stack `spec`.
pub fn e1(reference: &Trajectory, deformed: &Trajectory, spec: &OperatorSpec) -> Result<f64> {
    same_shape(reference, deformed)?;
    let mut sys = RowSystem::new(reference.len(), reference.dim());
    let mut spans = Vec::new();
    spec.append_rows(reference, |i| i, &mut sys, &mut spans)?;
    Ok(sys.residual_sq(deformed.points()))
}

/// `E2 = sum_i sum_{j in N_i} w_ij ||(p_j - p_i) - R_i (p_{j,s} - p_{i,s})||^2` where `R_i`
/// best maps the deformed edges at `i` onto the reference edges.
pub fn e2(reference: &Trajectory, deformed: &Trajectory, weights: Umbrella) -> Result<f64> {
    edge_energy(reference, deformed, weights, false)
}

/// `E3`: as `E2` but with the best per-point scale `c_i` as in (2.17): `||.. - c_i R_i (..)||^2`.
pub fn e3(reference: &Trajectory, deformed: &Trajectory, weights: Umbrella) -> Result<f64> {
    edge_energy(reference, deformed, weights, true)
}

/// `E4 = sum_i ||p_{i,s} - p_i||^2` (2.19).
pub fn e4(reference: &Trajectory, deformed: &Trajectory) -> Result<f64> {
    same_shape(reference, deformed)?;
    Ok(reference.points().iter().zip(deformed.points()).map(|(a, b)| (a - b) * (a - b)).sum())
}

fn edge_energy(reference: &Trajectory, deformed: &Trajectory, weights: Umbrella, scaled: bool) -> Result<f64> {
    same_shape(reference, deformed)?;
    let (n, m) = (reference.len(), reference.dim());
    let (p, q) = (reference.points(), deformed.points());
    let mut a = vec![0.0; 2 * m]; // deformed edges (weighted by sqrt w)
    let mut b = vec![0.0; 2 * m]; // reference edges (weighted by sqrt w)
    let mut r = vec![0.0; m * m];
    let mut y = vec![0.0; m];
    let mut total = 0.0;
    for i in 0..n {
        let mut k = 0;
        for j in [i.wrapping_sub(1), i + 1] {
            if j >= n {
                continue;
            }
            let w = match weights {
                Umbrella::Uniform => 1.0,
                Umbrella::ScaleDependent => {
                    let l = reference.distance(i, j);
                    if l > 0.0 { 1.0 / l } else { 0.0 }
                }
            };
            let sw = w.sqrt();
            for d in 0..m {
                b[k * m + d] = sw * (p[j * m + d] - p[i * m + d]);
                a[k * m + d] = sw * (q[j * m + d] - q[i * m + d]);
            }
            k += 1;
        }
        best_rotation_into(&a[..k * m], &b[..k * m], m, &mut r);
        let mut c = 1.0;
        if scaled {
            let (mut num, mut den) = (0.0, 0.0);
            for e in 0..k {
                apply(&r, &a[e * m..(e + 1) * m], &mut y);
                num += (0..m).map(|d| y[d] * b[e * m + d]).sum::<f64>();
                den += (0..m).map(|d| a[e * m + d] * a[e * m + d]).sum::<f64>();
            }
            if den > 0.0 {
                c = num / den;
            }
        }
        for e in 0..k {
            apply(&r, &a[e * m..(e + 1) * m], &mut y);
            total += (0..m).map(|d| (b[e * m + d] - c * y[d]).powi(2)).sum::<f64>();
        }
    }
    Ok(total)
}
