#![allow(clippy::needless_range_loop)]
use mimic_control::ControlError;
use mimic_control::lqr::{dare_hewer, dare_residual, finite_horizon};
use nalgebra::{DMatrix, DVector};

fn double_integrator(dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    (DMatrix::from_row_slice(2, 2, &[1.0, dt, 0.0, 1.0]), DMatrix::from_row_slice(2, 1, &[0.5 * dt * dt, dt]))
}

#[test]
fn infinite_horizon_limit_matches_dare_and_is_stable() {
    let (a, b) = double_integrator(0.1);
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::from_element(1, 1, 0.1);
    let fh = finite_horizon(&a, &b, &q, &r, &q, 400).unwrap();
    let k0 = DMatrix::from_row_slice(1, 2, &[-10.0, -5.0]); // stabilizing start for Hewer
    let (k, v) = dare_hewer(&a, &b, &q, &r, &k0, 1e-13, 100).unwrap();
    let dk = (&fh.gains[0] - &k).amax();
    let dv = (&fh.cost[0] - &v).amax();
    let res = dare_residual(&a, &b, &q, &r, &v);
    let acl = &a + &b * &k;
    let (tr, det) = (acl.trace(), acl.determinant());
    let disc = tr * tr - 4.0 * det;
    let rho = if disc >= 0.0 { ((tr.abs() + disc.sqrt()) / 2.0).abs() } else { det.sqrt() };
    println!("LQR horizon 400 vs Hewer DARE: |dK| = {dk:.1e}, |dV| = {dv:.1e}, DARE residual {res:.1e}, K = {k}, spectral radius {rho:.4}");
    assert!(dk < 1e-9 && dv < 1e-8 && res < 1e-9 && rho < 1.0);
    // closed-loop regulation to zero
    let mut x = DVector::from_vec(vec![1.0, -0.5]);
    for kk in 0..400 {
        x = &a * &x + &b * (&fh.gains[kk] * &x);
    }
    assert!(x.norm() < 1e-6);
}

/// Independent reference: the horizon problem as one least-squares problem in all inputs.
#[test]
fn finite_horizon_matches_batch_least_squares() {
    let (a, b) = double_integrator(0.05);
    let q = DMatrix::from_diagonal(&DVector::from_vec(vec![2.0, 0.3]));
    let r = DMatrix::from_element(1, 1, 0.05);
    let qf = DMatrix::from_diagonal(&DVector::from_vec(vec![10.0, 1.0]));
    let n = 30;
    let fh = finite_horizon(&a, &b, &q, &r, &qf, n).unwrap();
    let x0 = DVector::from_vec(vec![0.7, -0.2]);
    // x_k = Phi_k x0 + Gamma_k u  (u stacks u_0..u_{n-1})
    let mut phi = vec![DMatrix::identity(2, 2)];
    for k in 0..n {
        let next = &a * &phi[k];
        phi.push(next);
    }
    let gamma = |k: usize| {
        let mut g = DMatrix::zeros(2, n);
        for i in 0..k {
            g.column_mut(i).copy_from(&(&phi[k - 1 - i] * &b).column(0));
        }
        g
    };
    let mut h = DMatrix::from_diagonal_element(n, n, r[(0, 0)]);
    let mut f = DVector::zeros(n);
    let mut c0 = 0.0;
    for k in 0..=n {
        let w = if k == n { &qf } else { &q };
        let g = gamma(k);
        let px = &phi[k] * &x0;
        h += g.transpose() * w * &g;
        f += g.transpose() * w * &px;
        c0 += (px.transpose() * w * &px)[(0, 0)];
    }
    let u = -h.clone().cholesky().unwrap().solve(&f);
    let cost = (u.transpose() * &h * &u)[(0, 0)] + 2.0 * f.dot(&u) + c0;
    let u0 = (&fh.gains[0] * &x0)[(0, 0)];
    let v_cost = (x0.transpose() * &fh.cost[0] * &x0)[(0, 0)];
    println!("horizon {n}: u0 Riccati {u0:.12} batch {:.12}; cost Riccati {v_cost:.12} batch {cost:.12}", u[0]);
    assert!((u0 - u[0]).abs() < 1e-9 && (cost - v_cost).abs() < 1e-9);
}

#[test]
fn bad_input_is_an_error() {
    let (a, b) = double_integrator(0.1);
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::from_element(1, 1, 0.1);
    assert!(matches!(finite_horizon(&a, &b, &q, &r, &q, 0), Err(ControlError::Parameter(_))));
    let q3 = DMatrix::identity(3, 3);
    assert!(matches!(finite_horizon(&a, &b, &q3, &r, &q3, 5), Err(ControlError::Dimension { .. })));
    let mut an = a.clone();
    an[(0, 0)] = f64::NAN;
    assert!(matches!(finite_horizon(&an, &b, &q, &r, &q, 5), Err(ControlError::NonFinite(_))));
    let rneg = DMatrix::from_element(1, 1, -1.0);
    let z = DMatrix::zeros(2, 2);
    assert!(matches!(finite_horizon(&a, &b, &z, &rneg, &z, 5), Err(ControlError::NotPositiveDefinite(_))));
    let k_bad = DMatrix::from_row_slice(1, 2, &[10.0, 10.0]);
    assert!(dare_hewer(&a, &b, &q, &r, &k_bad, 1e-12, 50).is_err());
}
