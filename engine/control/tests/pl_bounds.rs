//! Bounding volume (3.33)-(3.35), transition times and the tube of (3.36) against simulated
//! integral curves (RK4, dt = 1 ms; crossings of the mid planes interpolated).
mod pl_common;
use mimic_control::pl_field::PlField;
use pl_common::{Rng, crossings, dist, mid, on_hyperplane, random_field};

#[test]
fn bounding_volume_contains_simulated_curves_and_transition_times_mostly_hold() {
    let mut rng = Rng(99);
    let (mut worst_bv, mut transitions, mut outside_time, mut worst_late) = (0.0f64, 0, 0, 0.0f64);
    for case in 0..60 {
        let m = 2 + case % 2;
        let f = random_field(&mut rng, m, 8, 0.8, (0.5, 6.0));
        let limit = (0..f.segments()).map(|i| f.admissible_offset(i)).fold(0.1f64, f64::min);
        let d0 = rng.range(0.1, 0.9) * limit;
        let x0 = on_hyperplane(&mut rng, &f, 0, d0);
        let dt = 1e-3;
        let curve = f.integral_curve(&x0, dt, 12000).unwrap();
        let bv = f.bounding_volume(d0).unwrap();
        let cross = crossings(&f, &curve, dt);
        let (mut t0, mut d_prev) = (0.0, d0);
        for i in 1..f.segments() {
            let (t, x) = cross[i].as_ref().expect("every mid plane is passed");
            let d = dist(x, &mid(&f, i));
            worst_bv = worst_bv.max(d / bv[i]);
            let tt = f.transition_time(i - 1, d_prev).unwrap();
            transitions += 1;
            if t - t0 < tt.lower - 1e-9 || t - t0 > tt.upper + 1e-9 {
                outside_time += 1;
                worst_late = worst_late.max((t - t0) / tt.upper - 1.0);
            }
            (t0, d_prev) = (*t, d);
        }
    }
    println!(
        "bounding volume: worst d / bound = {worst_bv:.3}; transition times outside [t_l, t_u]: {outside_time} of {transitions}, worst {:.1} % late",
        100.0 * worst_late
    );
    assert!(worst_bv <= 1.0, "a curve left the bounding volume (3.33)-(3.35): ratio {worst_bv}");
    // The temporal bounds neglect the blend of the next segment's speed before h_{i+1}:
    // measured 4 of 420 transitions (1 %) up to 2 % later than t_u (seed 99).
    assert!(outside_time * 50 <= transitions && worst_late < 0.05);
}

/// Collinear segments: `(strengths, speeds)` constant / varying.
fn collinear(rng: &mut Rng, vary_kappa: bool, vary_speed: bool) -> PlField {
    let n = 8;
    let (mut p, mut t, mut x) = (vec![0.0, 0.0, 0.0], vec![0.0], 0.0);
    for _ in 0..n {
        let l = rng.range(0.05, 0.3);
        x += l;
        p.extend_from_slice(&[x, 0.0, 0.0]);
        let speed = if vary_speed { rng.range(0.1, 0.5) } else { 0.3 };
        t.push(t[t.len() - 1] + l / speed);
    }
    let k: Vec<f64> = (0..n).map(|_| if vary_kappa { rng.range(0.5, 6.0) } else { 3.0 }).collect();
    PlField::new(&p, &t, &k, 3).unwrap()
}

/// Simulated offset / tube radius on every mid plane, for curves started on the tube.
fn tube_ratios(f: &PlField, rng: &mut Rng, conservative: bool) -> Vec<f64> {
    let d0 = 0.05;
    let curve = f.integral_curve(&on_hyperplane(rng, f, 0, d0), 1e-3, 20000).unwrap();
    let tube = if conservative { f.tube_radius_conservative(d0) } else { f.tube_radius(d0) }.unwrap();
    let cross = crossings(f, &curve, 1e-3);
    (1..f.segments()).map(|i| dist(&cross[i].as_ref().unwrap().1, &mid(f, i)) / tube[i]).collect()
}

#[test]
fn tube_radius_3_36_contains_curves_started_on_it() {
    let mut rng = Rng(4);
    // Under the assumptions of (3.36) (gamma = 0, equal speeds, here one strength) the
    // approximation is exact: the curve stays on the tube.
    let r: Vec<f64> = (0..20).flat_map(|_| tube_ratios(&collinear(&mut rng, false, false), &mut rng, false)).collect();
    let (lo, hi) = r.iter().fold((f64::INFINITY, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
    println!("(3.36), constant kappa and speed: d / radius in [{lo:.6}, {hi:.6}]");
    assert!(lo > 1.0 - 1e-4 && hi < 1.0 + 1e-4);
    // Varying strengths and speeds break the approximation (measured up to x8 and x1900 in a
    // 50-case study); the conservative variant still contains every curve.
    let mut worst = 0.0f64;
    for (vk, vs) in [(true, false), (false, true), (true, true)] {
        for _ in 0..15 {
            let f = collinear(&mut rng, vk, vs);
            worst = worst.max(tube_ratios(&f, &mut rng, true).into_iter().fold(0.0, f64::max));
        }
    }
    println!("conservative tube, varying kappa / speed: worst d / radius = {worst:.4}");
    assert!(worst <= 1.0 + 1e-6);
}
