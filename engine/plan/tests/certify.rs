//! Convex-hull certification (Sec. 2.9.1): certified paths have no sample inside an obstacle.

use mimic_lte::Trajectory;
use mimic_plan::certify::{HullParams, avoid_hull, certified_gap, path_point};
use mimic_plan::{Obstacle, PlanError};
use proptest::prelude::*;

fn line(n: usize, m: usize) -> Trajectory {
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let mut p = vec![0.0; m];
            p[0] = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
            p
        })
        .collect();
    Trajectory::equitemporal(pts, m, 0.01).unwrap()
}

/// Smallest signed distance over the continuous path sampled 20x finer than the points.
fn fine_clearance(r: &Trajectory, res: &mimic_plan::certify::HullResult, obs: &[Obstacle]) -> f64 {
    let m = r.dim();
    let t = r.times();
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let k = 20 * t.len();
    let mut x = vec![0.0; m];
    let mut worst = f64::INFINITY;
    for i in 0..=k {
        path_point(r, &res.spline, t0 + (t1 - t0) * i as f64 / k as f64, &mut x);
        worst = worst.min(mimic_plan::obstacle::min_distance(obs, &x));
    }
    worst
}

#[test]
fn sphere_on_a_straight_line_is_certified_clear() {
    for m in [2, 3] {
        let r = line(101, m);
        let mut c = vec![0.0; m];
        c[1] = -0.02;
        let obs = [Obstacle::sphere(&c, 0.2).unwrap()];
        let p = HullParams { clearance: 0.02, ..HullParams::default() };
        let res = avoid_hull(&r, &obs, &p).unwrap();
        let fine = fine_clearance(&r, &res, &obs);
        let pts = res.trajectory.points();
        let end = (pts[0] + 1.0).abs() + (pts[(r.len() - 1) * m] - 1.0).abs();
        println!(
            "m = {m}: certified {} after {} rounds, certified gap {:.4}, sampled clearance {fine:.4}, end error {end:.1e}",
            res.certified,
            res.iterations,
            certified_gap(&res.spline, &obs)
        );
        assert!(res.certified);
        assert!(res.violations.is_empty());
        assert!(fine >= 0.02 - 1e-9);
        assert!(end < 1e-9);
        // Without shifting rounds the result is not certified and says why: the two segments
        // around x = 0 (of 8 on [-1, 1]) overlap the sphere.
        let none = avoid_hull(&r, &obs, &HullParams { iterations: 0, ..p.clone() }).unwrap();
        assert!(!none.certified);
        let segments: Vec<usize> = none.violations.iter().map(|v| v.segment).collect();
        println!("m = {m}: no rounds: {:?}", none.violations);
        assert!(segments.contains(&3) && segments.contains(&4), "{segments:?}");
        assert!(none.violations.iter().all(|v| v.obstacle == 0 && v.gap < 0.0));
    }
}

#[test]
fn bad_parameters() {
    let r = line(21, 2);
    let obs = [Obstacle::sphere(&[1.0, 0.0], 0.1).unwrap()];
    assert!(matches!(avoid_hull(&r, &obs, &HullParams::default()), Err(PlanError::EndpointInCollision { which: "goal", .. })));
    let p = HullParams { eta: 1.0, ..HullParams::default() };
    assert!(matches!(avoid_hull(&r, &[], &p), Err(PlanError::InvalidParameter { name: "eta", .. })));
    let p = HullParams { segments: 0, ..HullParams::default() };
    assert!(avoid_hull(&r, &[], &p).is_err());
}

fn obstacle(m: usize) -> impl Strategy<Value = Obstacle> {
    let v = move || prop::collection::vec(-0.8f64..0.8, m);
    prop_oneof![
        (v(), 0.05f64..0.3).prop_map(|(c, r)| Obstacle::sphere(&c, r).unwrap()),
        (v(), prop::collection::vec(0.03f64..0.25, m)).prop_map(|(c, h)| Obstacle::cuboid(&c, &h).unwrap()),
        (v(), v(), 0.03f64..0.2).prop_map(|(a, b, r)| Obstacle::capsule(&a, &b, r).unwrap()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn certified_paths_have_no_sample_inside_an_obstacle(
        m in 2usize..=3,
        seed in prop::collection::vec(obstacle(3), 1..4),
        segments in 4usize..12,
    ) {
        // reuse the 3D strategy for 2D by dropping the last coordinate
        let obs: Vec<Obstacle> = seed.into_iter().map(|o| match o {
            Obstacle::Sphere { c, r } => Obstacle::sphere(&c[..m], r).unwrap(),
            Obstacle::Box { c, h } => Obstacle::cuboid(&c[..m], &h[..m]).unwrap(),
            Obstacle::Capsule { a, b, r } => Obstacle::capsule(&a[..m], &b[..m], r).unwrap(),
            mesh @ Obstacle::ConvexMesh(_) => mesh, // the strategy makes none
        }).collect();
        let r = line(81, m);
        let p = HullParams { segments, iterations: 25, ..HullParams::default() };
        match avoid_hull(&r, &obs, &p) {
            Ok(res) => {
                if res.certified {
                    prop_assert!(res.violations.is_empty());
                    let fine = fine_clearance(&r, &res, &obs);
                    prop_assert!(fine > 0.0, "certified but a sample is inside: {fine}");
                } else {
                    // An uncertified result names the segment bounds and obstacles that are
                    // still too close, worst first, with their certified gaps.
                    prop_assert!(!res.violations.is_empty());
                    prop_assert!(res.violations.windows(2).all(|w| w[0].gap <= w[1].gap));
                    for v in &res.violations {
                        prop_assert!(v.segment < segments && v.obstacle < obs.len());
                        prop_assert!(v.gap <= p.clearance);
                    }
                }
            }
            Err(PlanError::EndpointInCollision { .. }) => {}
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}
