//! Theorem 4 (3.30): integral curves started inside the convergence region reach the end
//! point, over random trajectories (proptest, fixed seed); and (3.30) is sharp: on the
//! inner side of a bend, the field points past the next hyperplane exactly when it holds.
mod pl_common;
use mimic_control::pl_field::PlField;
use pl_common::{Rng, crossings, dist, mid, on_hyperplane, random_field};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// RK4 step and horizon for a field: 40 steps per shortest segment traversal; the
/// reference duration twice plus 12 time constants of the end attractor.
fn horizon(f: &PlField) -> (f64, usize) {
    let dt = (0..f.segments()).map(|i| f.segment_length(i) / f.parallel_speed(i)).fold(f64::INFINITY, f64::min) / 40.0;
    let t = 2.0 * (f.times()[f.len() - 1] - f.times()[0]) + 12.0 / f.end_gain();
    (dt, (t / dt).ceil() as usize)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(0x7e0_4e4),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn integral_curves_from_the_region_converge_to_the_end(
        seed in any::<u64>(),
        m in 2usize..=3,
        segments in 2usize..10,
        frac in 0.05f64..0.95,
    ) {
        let mut rng = Rng(seed);
        let f = random_field(&mut rng, m, segments, 1.0, (0.5, 6.0));
        // start on h_0 inside (3.30) for every transition (and within 0.2 m)
        let limit = (0..segments).map(|i| f.admissible_offset(i)).fold(0.2f64, f64::min);
        let x0 = on_hyperplane(&mut rng, &f, 0, frac * limit);
        prop_assert!(f.in_convergence_region(&x0).unwrap());
        let (dt, steps) = horizon(&f);
        let curve = f.integral_curve(&x0, dt, steps).unwrap();
        let end = &curve[steps * m..];
        let miss = dist(end, f.end());
        prop_assert!(miss < 1e-4, "ended {miss} m from p_n");
        // transition convergence: every mid plane is passed, in order
        let cross = crossings(&f, &curve, dt);
        let mut last = 0.0;
        for (i, c) in cross.iter().enumerate().skip(1) {
            let (t, _) = c.as_ref().ok_or_else(|| TestCaseError::fail(format!("h_{i} never passed")))?;
            prop_assert!(*t >= last, "h_{i} passed before h_{}", i - 1);
            last = *t;
        }
    }
}

/// Segment 0 along x, segment 1 turned by `gamma` toward +y; on h_0 at offset `d` toward
/// +y (the inner side), `xdot . a_1 = |v| cos(gamma) - d kappa sin(gamma)`.
#[test]
fn condition_3_30_is_sharp_on_the_inner_side() {
    for (gamma_deg, kappa, speed) in [(20.0f64, 2.0, 0.3), (45.0, 5.0, 0.5), (70.0, 1.0, 0.2)] {
        let g = gamma_deg.to_radians();
        let p = [0.0, 0.0, 0.2, 0.0, 0.2 + 0.2 * g.cos(), 0.2 * g.sin(), 0.2 + 0.4 * g.cos(), 0.4 * g.sin()];
        let t = [0.0, 0.2 / speed, 0.4 / speed, 0.6 / speed];
        let f = PlField::new(&p, &t, &[kappa, kappa, kappa], 2).unwrap();
        let d_adm = f.admissible_offset(0);
        assert!((d_adm - speed * g.cos() / (kappa * g.sin())).abs() < 1e-12);
        let a1 = f.direction(1);
        let pm = mid(&f, 0);
        let mut v = [0.0; 2];
        for (scale, inside) in [(0.99, true), (1.01, false)] {
            let x = [pm[0], pm[1] + scale * d_adm];
            let e = f.velocity(&x, &mut v).unwrap();
            let forward = v[0] * a1[0] + v[1] * a1[1];
            assert!((e.weight - 1.0).abs() < 1e-9 || e.weight < 1e-9);
            assert_eq!(forward > 0.0, inside, "gamma {gamma_deg}: xdot . a_1 = {forward} at {scale} d_adm");
            assert_eq!(f.in_convergence_region(&x).unwrap(), inside);
        }
    }
}
