//! Signed distance, gradient and support function of the primitives against finite
//! differences and brute force.

use mimic_plan::{Obstacle, PlanError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn shapes(m: usize) -> Vec<Obstacle> {
    let c = vec![0.3; m];
    let h: Vec<f64> = (0..m).map(|k| 0.2 + 0.1 * k as f64).collect();
    let b: Vec<f64> = (0..m).map(|k| if k == 0 { 1.0 } else { -0.4 }).collect();
    vec![Obstacle::sphere(&c, 0.5).unwrap(), Obstacle::cuboid(&c, &h).unwrap(), Obstacle::capsule(&c, &b, 0.25).unwrap()]
}

#[test]
fn gradient_matches_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut worst = 0.0f64;
    for m in [2, 3] {
        for o in shapes(m) {
            let mut checked = 0;
            while checked < 500 {
                let p: Vec<f64> = (0..m).map(|_| rng.random_range(-1.5..1.5)).collect();
                let mut g = vec![0.0; m];
                let s = o.distance_gradient(&p, &mut g);
                assert!((s - o.distance(&p)).abs() < 1e-14);
                let h = 1e-6;
                let mut fd = vec![0.0; m];
                for k in 0..m {
                    let (mut a, mut b) = (p.clone(), p.clone());
                    a[k] += h;
                    b[k] -= h;
                    fd[k] = (o.distance(&a) - o.distance(&b)) / (2.0 * h);
                }
                // skip points near the non-smooth set (medial axis of the box, capsule axis)
                let fdn = fd.iter().map(|x| x * x).sum::<f64>().sqrt();
                if (fdn - 1.0).abs() > 1e-4 {
                    continue;
                }
                let err = g.iter().zip(&fd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                worst = worst.max(err);
                checked += 1;
            }
        }
    }
    println!("max |grad - finite difference| = {worst:.2e}");
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn distance_is_zero_on_surface_and_support_matches_sampling() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for m in [2, 3] {
        for o in shapes(m) {
            for _ in 0..50 {
                let u: Vec<f64> = (0..m).map(|_| rng.random_range(-1.0..1.0)).collect();
                // brute force support over points of the shape found by sampling
                let mut best = f64::NEG_INFINITY;
                // surface points: project random outside points with p - s(p) grad s(p)
                let mut g = vec![0.0; m];
                for _ in 0..4000 {
                    let mut p: Vec<f64> = (0..m).map(|_| rng.random_range(-3.0..3.0)).collect();
                    let s = o.distance_gradient(&p, &mut g);
                    if s <= 0.0 {
                        continue;
                    }
                    p.iter_mut().zip(&g).for_each(|(x, gk)| *x -= s * gk);
                    assert!(o.distance(&p).abs() < 1e-12);
                    best = best.max(p.iter().zip(&u).map(|(a, b)| a * b).sum());
                }
                let h = o.support(&u);
                assert!(best <= h + 1e-12, "support below a member point");
                let un = u.iter().map(|x| x * x).sum::<f64>().sqrt();
                assert!(h - best < 0.05 * un, "support far above sampled points: {h} vs {best}");
            }
        }
    }
    let s = Obstacle::sphere(&[1.0, 2.0, 3.0], 0.5).unwrap();
    assert!(s.distance(&[1.5, 2.0, 3.0]).abs() < 1e-15);
    let b = Obstacle::cuboid(&[0.0, 0.0], &[1.0, 2.0]).unwrap();
    assert_eq!(b.distance(&[0.0, 0.0]), -1.0);
    assert!((b.distance(&[4.0, 6.0]) - 5.0).abs() < 1e-15);
}

#[test]
fn segment_distance_is_the_minimum_along_the_segment() {
    for m in [2, 3] {
        for o in shapes(m) {
            let p = vec![-1.0; m];
            let q: Vec<f64> = (0..m).map(|k| 1.5 - 0.7 * k as f64).collect();
            let (d, t) = o.segment_distance(&p, &q);
            let brute = (0..=20000)
                .map(|i| {
                    let s = i as f64 / 20000.0;
                    let x: Vec<f64> = (0..m).map(|k| p[k] + s * (q[k] - p[k])).collect();
                    o.distance(&x)
                })
                .fold(f64::INFINITY, f64::min);
            assert!((0.0..=1.0).contains(&t));
            assert!(d <= brute + 1e-9 && brute - d < 1e-4, "{d} vs {brute}");
        }
    }
}

#[test]
fn bad_obstacles_are_rejected() {
    assert!(matches!(Obstacle::sphere(&[0.0, f64::NAN], 1.0), Err(PlanError::InvalidObstacle { .. })));
    assert!(Obstacle::sphere(&[0.0, 0.0], 0.0).is_err());
    assert!(Obstacle::sphere(&[0.0, 0.0], -1.0).is_err());
    assert!(Obstacle::cuboid(&[0.0, 0.0], &[1.0]).is_err());
    assert!(Obstacle::cuboid(&[0.0, 0.0], &[1.0, 0.0]).is_err());
    assert!(Obstacle::capsule(&[0.0, 0.0], &[1.0, 0.0, 0.0], 1.0).is_err());
    assert!(matches!(Obstacle::sphere(&[0.0; 4], 1.0), Err(PlanError::DimensionMismatch { .. })));
}
