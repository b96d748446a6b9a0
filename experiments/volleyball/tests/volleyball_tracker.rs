//! The tracker's least-squares flight fit (A.1) and its noise: exact on noise-free frames,
//! unbiased with the error predicted by least squares under noise, deterministic per seed.

use mimic_volleyball::impact::Parabola;
use mimic_volleyball::tracker::{FlightFit, Noise};

const G: f64 = 2.539;

#[test]
fn noise_free_frames_give_the_flight_exactly() {
    let f = Parabola { t0: 0.0, p0: [-0.9, 0.1], v0: [1.5, 1.2], g: G };
    let mut fit = FlightFit::new(20, G);
    for k in 0..19 {
        let t = 0.004 * k as f64;
        let p = f.position(t);
        fit.push(t, p[0], p[1]);
        assert!(fit.fit().is_none(), "needs 20 frames");
    }
    for k in 19..40 {
        let t = 0.004 * k as f64;
        let p = f.position(t);
        fit.push(t, p[0], p[1]);
        let e = fit.fit().expect("20 frames");
        assert_eq!(e.t0, t, "state at the newest frame");
        let (pe, ve) = (f.position(t), f.velocity(t));
        assert!((e.p0[0] - pe[0]).abs() < 1e-12 && (e.p0[1] - pe[1]).abs() < 1e-12);
        assert!((e.v0[0] - ve[0]).abs() < 1e-10 && (e.v0[1] - ve[1]).abs() < 1e-10, "{e:?}");
    }
    assert_eq!(fit.len(), 20);
    fit.clear();
    assert!(fit.is_empty() && fit.fit().is_none());
}

#[test]
fn noisy_fit_is_unbiased_with_the_least_squares_spread() {
    let (sigma, n, dt) = (0.001, 20usize, 0.004);
    let f = Parabola { t0: 0.0, p0: [-0.9, 0.1], v0: [1.5, 1.2], g: G };
    let mut noise = Noise::new(42);
    let trials = 2000;
    let (mut bias, mut sq) = (0.0, 0.0);
    for _ in 0..trials {
        let mut fit = FlightFit::new(n, G);
        for k in 0..n {
            let t = dt * k as f64;
            let p = f.position(t);
            fit.push(t, p[0] + sigma * noise.normal(), p[1] + sigma * noise.normal());
        }
        let e = fit.fit().unwrap();
        let err = e.v0[0] - f.velocity(e.t0)[0];
        bias += err;
        sq += err * err;
    }
    let (bias, sd) = (bias / trials as f64, (sq / trials as f64).sqrt());
    // slope of a straight-line fit: sd = sigma / sqrt(sum (t_i - t_mean)^2)
    let tm = dt * (n - 1) as f64 / 2.0;
    let sxx: f64 = (0..n).map(|k| (dt * k as f64 - tm).powi(2)).sum();
    let predicted = sigma / sxx.sqrt();
    println!("vx error: bias {bias:.2e}, sd {sd:.4} m/s, predicted {predicted:.4} m/s");
    assert!((sd / predicted - 1.0).abs() < 0.1, "sd {sd} vs {predicted}");
    assert!(bias.abs() < 4.0 * predicted / (trials as f64).sqrt());
}

#[test]
fn noise_is_standard_normal_and_seeded() {
    let mut a = Noise::new(7);
    let xs: Vec<f64> = (0..20000).map(|_| a.normal()).collect();
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64;
    assert!(mean.abs() < 0.03 && (var - 1.0).abs() < 0.04, "mean {mean}, var {var}");
    let mut b = Noise::new(7);
    assert!(xs.iter().take(10).all(|&x| x == b.normal()));
}
