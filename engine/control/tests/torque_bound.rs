use mimic_control::ControlError;
use mimic_control::torque_bound::{DynamicsBounds, bernstein_bounds, deformation_respects_torque};

/// de Casteljau evaluation at s in [0, 1].
fn eval(points: &[Vec<f64>], s: f64) -> Vec<f64> {
    let mut p: Vec<Vec<f64>> = points.to_vec();
    for n in (1..p.len()).rev() {
        for i in 0..n {
            let next = p[i + 1].clone();
            for (a, b) in p[i].iter_mut().zip(next) {
                *a = (1.0 - s) * *a + s * b;
            }
        }
    }
    p.swap_remove(0)
}

/// Max speed and acceleration over time t = s T by central differences on a dense grid.
fn sampled(points: &[Vec<f64>], t_total: f64) -> (f64, f64) {
    let (mut v, mut a) = (0.0f64, 0.0f64);
    let h = 1e-4;
    for i in 0..=2000 {
        let t = (h + (t_total - 2.0 * h) * i as f64 / 2000.0).clamp(h, t_total - h);
        let (xm, x0, xp) = (eval(points, (t - h) / t_total), eval(points, t / t_total), eval(points, (t + h) / t_total));
        let vel: f64 = xm.iter().zip(&xp).map(|(m, p)| ((p - m) / (2.0 * h)).powi(2)).sum::<f64>().sqrt();
        let acc: f64 = (0..x0.len()).map(|k| ((xp[k] - 2.0 * x0[k] + xm[k]) / (h * h)).powi(2)).sum::<f64>().sqrt();
        v = v.max(vel);
        a = a.max(acc);
    }
    (v, a)
}

#[test]
fn bernstein_bounds_contain_the_sampled_derivatives() {
    for seed in 0..20 {
        let pts: Vec<Vec<f64>> = (0..6).map(|k| (0..3).map(|d| (1.7 * (seed * 18 + k * 3 + d) as f64).sin() * 0.2).collect()).collect();
        let (v, a) = bernstein_bounds(&pts, 2.0, 0.0, 0.0).unwrap();
        let (vs, as_) = sampled(&pts, 2.0);
        assert!(vs <= v * (1.0 + 1e-6) && as_ <= a * (1.0 + 1e-4), "seed {seed}: {vs} <= {v}, {as_} <= {a}");
    }
    // Equally spaced points on a line: constant speed, the velocity bound is exact.
    let line: Vec<Vec<f64>> = (0..5).map(|k| vec![0.1 * k as f64, -0.05 * k as f64]).collect();
    let (v, a) = bernstein_bounds(&line, 0.5, 0.0, 0.0).unwrap();
    let (vs, _) = sampled(&line, 0.5);
    println!("line: bound {v:.6}, sampled {vs:.6}, acceleration bound {a:.1e}");
    assert!((v - vs).abs() < 1e-6 && a < 1e-12);
}

#[test]
fn pendulum_torques_stay_below_theorem_3() {
    // 1-DOF pendulum, task = arc length x = l q: J = l, J^+ = 1/l, Jdot = 0,
    // M = m l^2, C = 0, g(q) = m g0 l sin q.
    let (m, l, g0) = (1.5, 0.4, 9.81);
    let b = DynamicsBounds { m_max: m * l * l, c_max: 0.0, g_max: m * g0 * l, j_max: 0.0, s_max: 1.0 / l };
    let pts: Vec<Vec<f64>> = [0.0, 0.05, 0.2, 0.35, 0.3].iter().map(|x| vec![*x]).collect();
    for t_total in [0.5, 1.0, 3.0] {
        let (tau_max, _) = deformation_respects_torque(&b, &pts, t_total, 0.0, 0.0, f64::INFINITY).unwrap();
        let mut worst: f64 = 0.0;
        let h = 1e-4;
        for i in 1..2000 {
            let t = t_total * i as f64 / 2000.0;
            let x = |t: f64| eval(&pts, (t / t_total).clamp(0.0, 1.0))[0];
            let qdd = (x(t + h) - 2.0 * x(t) + x(t - h)) / (h * h) / l;
            let tau = m * l * l * qdd + m * g0 * l * (x(t) / l).sin();
            worst = worst.max(tau.abs());
        }
        println!("pendulum T = {t_total}: sampled max |tau| {worst:.3} N m <= bound {tau_max:.3} N m");
        assert!(worst <= tau_max);
    }
    // Decision: the slow deformation respects a 8 N m limit, the fast one does not.
    assert!(deformation_respects_torque(&b, &pts, 3.0, 0.0, 0.0, 8.0).unwrap().1);
    assert!(!deformation_respects_torque(&b, &pts, 0.5, 0.0, 0.0, 8.0).unwrap().1);
}

#[test]
fn bad_input_is_an_error() {
    let b = DynamicsBounds { m_max: 1.0, c_max: 1.0, g_max: 1.0, j_max: 1.0, s_max: 1.0 };
    let pts = vec![vec![0.0], vec![1.0]];
    assert!(matches!(bernstein_bounds(&[], 1.0, 0.0, 0.0), Err(ControlError::Parameter(_))));
    assert!(matches!(bernstein_bounds(&pts, 0.0, 0.0, 0.0), Err(ControlError::Parameter(_))));
    assert!(matches!(bernstein_bounds(&[vec![0.0], vec![f64::NAN]], 1.0, 0.0, 0.0), Err(ControlError::NonFinite(_))));
    assert!(matches!(bernstein_bounds(&[vec![0.0], vec![1.0, 2.0]], 1.0, 0.0, 0.0), Err(ControlError::Dimension { .. })));
    let bad = DynamicsBounds { s_max: f64::INFINITY, ..b };
    assert!(matches!(bad.tau_max(1.0, 1.0), Err(ControlError::Parameter(_))));
}
