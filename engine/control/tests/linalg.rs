use mimic_control::linalg::{Wdls, manipulability};
use nalgebra::{DMatrix, DVector};

#[test]
fn wdls_matches_the_joint_space_formula_and_manipulability_the_determinant() {
    for (m, n) in [(3, 7), (6, 7), (3, 3), (2, 3)] {
        let j = DMatrix::from_fn(m, n, |r, c| (((r * n + c) as f64).powi(2) * 0.37 + 0.3).sin());
        let wx: Vec<f64> = (0..m).map(|i| 0.5 + i as f64).collect();
        let wq: Vec<f64> = (0..n).map(|i| 0.01 * (1.0 + i as f64)).collect();
        let xdot: Vec<f64> = (0..m).map(|i| (i as f64 - 1.0) * 0.2).collect();
        let mut out = vec![0.0; n];
        assert!(Wdls::new(m, n).solve(&j, &wx, &wq, &xdot, &mut out));
        let wxm = DMatrix::from_diagonal(&DVector::from_vec(wx.clone()));
        let wqm = DMatrix::from_diagonal(&DVector::from_vec(wq.clone()));
        let reference = (j.transpose() * &wxm * &j + wqm).try_inverse().unwrap() * j.transpose() * &wxm * DVector::from_vec(xdot.clone());
        let d = (DVector::from_vec(out) - &reference).amax();
        let w = manipulability(&j, &mut DMatrix::zeros(m, m));
        let w_ref = (&j * j.transpose()).determinant().sqrt();
        println!("{m}x{n}: WDLS vs (J^T Wx J + Wq)^-1 J^T Wx xdot {d:.1e}; w {w:.6} vs {w_ref:.6}");
        // the 1e-12 damping floor shifts Wq by ~3e-12, i.e. ~1e-10 relative here
        assert!(d < 1e-8 * reference.amax() && (w - w_ref).abs() < 1e-10 * w_ref);
    }
}
