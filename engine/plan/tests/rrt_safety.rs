//! No returned trajectory intersects an obstacle (parry3d, segment-wise, property test over
//! random scenes); bad input gives typed errors or "no solution within N iterations".

use mimic_lte::Trajectory;
use mimic_plan::collide::ParryScene;
use mimic_plan::rrt::{AlwaysValid, LaplacianParams, RrtStarParams, Scene, laplacian_rrt_star, rrt_star};
use mimic_plan::{Obstacle, PlanError};
use proptest::prelude::*;

fn line(n: usize, m: usize) -> Trajectory {
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let x = i as f64 / (n - 1) as f64;
            let mut p = vec![x, 0.1 * (3.0 * x).sin()];
            if m == 3 {
                p.push(0.05 * x);
            }
            p
        })
        .collect();
    Trajectory::equitemporal(pts, m, 0.01).unwrap()
}

fn obstacle(kind: u8, m: usize, c: &[f64], s: f64) -> Obstacle {
    match (kind % 4, m) {
        (0, _) => Obstacle::sphere(c, s).unwrap(),
        (1, _) => Obstacle::cuboid(c, &vec![s * 0.8; m]).unwrap(),
        (2, _) => {
            let mut b = c.to_vec();
            b[1] += s;
            Obstacle::capsule(c, &b, 0.5 * s).unwrap()
        }
        (_, 3) => {
            // A random-ish tetrahedron-plus hull around c.
            let mut pts = Vec::new();
            for (dx, dy, dz) in [(1.0, 0.0, -0.5), (-0.6, 0.8, -0.5), (-0.6, -0.8, -0.5), (0.0, 0.0, 1.0)] {
                pts.extend_from_slice(&[c[0] + s * dx, c[1] + s * dy, c[2] + s * dz]);
            }
            Obstacle::convex_mesh(&pts).unwrap()
        }
        _ => Obstacle::sphere(c, s).unwrap(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Random scenes of 1-4 obstacles (spheres, boxes, capsules, 3D convex meshes) placed on
    /// the reference, 2D and 3D: every path Laplacian-RRT* (biased) or RRT* returns is clear of
    /// every obstacle by the margin, checked segment by segment with parry3d (exact for the
    /// straight segments, i.e. at any resolution finer than the sampling).
    #[test]
    fn returned_paths_never_intersect_obstacles(
        m in 2usize..=3,
        obs in prop::collection::vec((0u8..4, 0.2f64..0.8, 0.03f64..0.08), 1..=4),
        seed in 0u64..1000,
    ) {
        let reference = line(40, m);
        let obstacles: Vec<Obstacle> = obs
            .iter()
            .map(|&(kind, x, s)| {
                let mut c = vec![x, 0.1 * (3.0 * x).sin() + 0.01];
                if m == 3 {
                    c.push(0.05 * x);
                }
                obstacle(kind, m, &c, s)
            })
            .collect();
        let margin = 0.002;
        let lo = vec![-0.1; m];
        let mut hi = vec![1.1; m];
        hi[1] = 0.5;
        let mut lo2 = lo.clone();
        lo2[1] = -0.5;
        let scene = Scene::new(obstacles.clone(), &lo2, &hi, margin).unwrap();
        let parry = ParryScene::new(&obstacles, m).unwrap();
        match laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(4000, 0.05, seed), &mut AlwaysValid) {
            Ok(r) => {
                let v = parry.first_violation(r.path.points(), 0.999 * margin);
                prop_assert!(v.is_none(), "Laplacian-RRT* path violates: {v:?}");
            }
            Err(PlanError::NoSolution { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
        let rrt = RrtStarParams { iterations: 2000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed };
        match rrt_star(reference.point(0), reference.point(39), &scene, &rrt, &mut AlwaysValid) {
            Ok(r) => {
                let v = parry.first_violation(&r.path, 0.999 * margin);
                prop_assert!(v.is_none(), "RRT* path violates: {v:?}");
            }
            Err(PlanError::NoSolution { .. }) => {}
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

/// Closed-form / golden-section segment distances agree with parry's GJK.
#[test]
fn segment_distances_agree_with_parry() {
    let obstacles = vec![
        Obstacle::sphere(&[0.5, 0.1, 0.0], 0.1).unwrap(),
        Obstacle::cuboid(&[0.2, -0.1, 0.1], &[0.05, 0.1, 0.08]).unwrap(),
        Obstacle::capsule(&[0.7, 0.0, 0.0], &[0.8, 0.2, 0.1], 0.04).unwrap(),
        obstacle(3, 3, &[0.4, 0.3, 0.2], 0.1),
    ];
    let parry = ParryScene::new(&obstacles, 3).unwrap();
    let mut s = 11u64;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let p = [rnd(), rnd() - 0.5, rnd() - 0.5];
        let q = [rnd(), rnd() - 0.5, rnd() - 0.5];
        for (k, o) in obstacles.iter().enumerate() {
            let ours = o.segment_distance(&p, &q).0.max(0.0);
            let theirs = parry.segment_distance(k, &p, &q);
            worst = worst.max((ours - theirs).abs());
        }
    }
    println!("max |closed form - parry| over 8000 segment queries: {worst:.2e}");
    // parry's GJK stops at about 1e-5 on boxes (mimic-kin measured the same against MuJoCo).
    assert!(worst < 5e-5, "{worst}");
}

/// A cube given as a convex mesh has the distance, gradient and support of the closed-form box.
#[test]
fn convex_mesh_cube_matches_the_box() {
    let mut pts = Vec::new();
    for x in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for z in [-1.0, 1.0] {
                pts.extend_from_slice(&[0.3 + 0.1 * x, 0.2 * y, -0.1 + 0.15 * z]);
            }
        }
    }
    let mesh = Obstacle::convex_mesh(&pts).unwrap();
    let cube = Obstacle::cuboid(&[0.3, 0.0, -0.1], &[0.1, 0.2, 0.15]).unwrap();
    let (mut g1, mut g2) = ([0.0; 3], [0.0; 3]);
    for i in 0..500 {
        let t = i as f64 * 0.37;
        let p = [0.3 + 0.4 * t.sin(), 0.5 * (1.3 * t).cos(), -0.1 + 0.4 * (0.7 * t).sin()];
        let (a, b) = (mesh.distance_gradient(&p, &mut g1), cube.distance_gradient(&p, &mut g2));
        assert!((a - b).abs() < 1e-9, "distance {a} vs {b} at {p:?}");
        if a > 1e-6 {
            for k in 0..3 {
                assert!((g1[k] - g2[k]).abs() < 1e-6);
            }
        }
        let u = [t.cos(), t.sin(), 0.3];
        assert!((mesh.support(&u) - cube.support(&u)).abs() < 1e-12);
    }
}

/// A convex mesh moved by its `offset` (the reactive avoider's moving mesh) is the box moved
/// by the same vector: distance, gradient, support and the parry scene's segment distance.
#[test]
fn translated_convex_mesh_matches_the_moved_box() {
    let mut pts = Vec::new();
    for x in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for z in [-1.0, 1.0] {
                pts.extend_from_slice(&[0.1 * x, 0.2 * y, 0.15 * z]);
            }
        }
    }
    let mut mesh = Obstacle::convex_mesh(&pts).unwrap();
    let t = [0.3, -0.25, 0.4];
    if let Obstacle::ConvexMesh(m) = &mut mesh {
        m.offset = t;
    }
    let cube = Obstacle::cuboid(&t, &[0.1, 0.2, 0.15]).unwrap();
    let (mut g1, mut g2) = ([0.0; 3], [0.0; 3]);
    let (pm, pc) = (ParryScene::new(std::slice::from_ref(&mesh), 3).unwrap(), ParryScene::new(std::slice::from_ref(&cube), 3).unwrap());
    let mut worst: f64 = 0.0;
    for i in 0..500 {
        let s = i as f64 * 0.37;
        let p = [t[0] + 0.4 * s.sin(), t[1] + 0.5 * (1.3 * s).cos(), t[2] + 0.4 * (0.7 * s).sin()];
        let (a, b) = (mesh.distance_gradient(&p, &mut g1), cube.distance_gradient(&p, &mut g2));
        worst = worst.max((a - b).abs());
        if a > 1e-6 {
            for k in 0..3 {
                assert!((g1[k] - g2[k]).abs() < 1e-6);
            }
        }
        let u = [s.cos(), s.sin(), 0.3];
        assert!((mesh.support(&u) - cube.support(&u)).abs() < 1e-12);
        let q = [p[0] - 0.3, p[1] + 0.2, p[2] - 0.1];
        let (dm, dc) = (pm.segment_distance(0, &p, &q), pc.segment_distance(0, &p, &q));
        assert!((dm - dc).abs() < 1e-4, "parry {dm} vs {dc}");
    }
    assert!(worst < 1e-9, "distance differs by {worst}");
}

#[test]
fn bad_input_gives_typed_errors_never_a_hang() {
    let reference = line(30, 2);
    let lo = [-0.1, -0.5];
    let hi = [1.1, 0.5];
    let run = |obstacles: Vec<Obstacle>, it: usize| {
        let scene = Scene::new(obstacles, &lo, &hi, 0.0).unwrap();
        laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(it, 0.05, 0), &mut AlwaysValid)
    };
    // Start enclosed by an obstacle.
    let e = run(vec![Obstacle::sphere(&[0.0, 0.0], 0.05).unwrap()], 100).unwrap_err();
    assert!(matches!(e, PlanError::EndpointInCollision { which: "start", .. }), "{e}");
    // Goal enclosed.
    let g = reference.point(29).to_vec();
    let e = run(vec![Obstacle::sphere(&g, 0.05).unwrap()], 100).unwrap_err();
    assert!(matches!(e, PlanError::EndpointInCollision { which: "goal", .. }), "{e}");
    // A wall across the whole box: no free path; the run ends after its iterations.
    let wall = Obstacle::cuboid(&[0.5, 0.0], &[0.02, 1.0]).unwrap();
    let t = std::time::Instant::now();
    let e = run(vec![wall.clone()], 3000).unwrap_err();
    assert!(matches!(e, PlanError::NoSolution { iterations: 3000, .. }), "{e}");
    println!("walled-off: {e} after {:.3} s", t.elapsed().as_secs_f64());
    let scene = Scene::new(vec![wall], &lo, &hi, 0.0).unwrap();
    let rrt = RrtStarParams { iterations: 3000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed: 0 };
    let e = rrt_star(reference.point(0), reference.point(29), &scene, &rrt, &mut AlwaysValid).unwrap_err();
    assert!(matches!(e, PlanError::NoSolution { .. }), "{e}");
    // A validity check that vetoes everything.
    let scene = Scene::new(vec![], &lo, &hi, 0.0).unwrap();
    let mut never = |_: &[f64], _: &[f64], _: usize| false;
    let e = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(500, 0.05, 0), &mut never).unwrap_err();
    assert!(matches!(e, PlanError::NoSolution { .. }), "{e}");
    // Degenerate shapes.
    assert!(matches!(Obstacle::sphere(&[0.0, 0.0], 0.0), Err(PlanError::InvalidObstacle { .. })));
    assert!(matches!(Obstacle::sphere(&[f64::NAN, 0.0], 0.1), Err(PlanError::InvalidObstacle { .. })));
    let flat = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0];
    assert!(matches!(Obstacle::convex_mesh(&flat), Err(PlanError::InvalidObstacle { .. })));
    assert!(matches!(Obstacle::convex_mesh(&[0.0; 7]), Err(PlanError::InvalidObstacle { .. })));
    // Bad box, margin, dimension mismatch.
    assert!(matches!(Scene::new(vec![], &[0.0, 1.0], &[1.0, 0.0], 0.0), Err(PlanError::InvalidParameter { .. })));
    assert!(matches!(Scene::new(vec![], &lo, &hi, f64::NAN), Err(PlanError::InvalidParameter { .. })));
    let s3 = Scene::new(vec![], &[0.0; 3], &[1.0; 3], 0.0).unwrap();
    let e = laplacian_rrt_star(&reference, &s3, &LaplacianParams::biased(10, 0.05, 0), &mut AlwaysValid).unwrap_err();
    assert!(matches!(e, PlanError::DimensionMismatch { .. }), "{e}");
    // NaN parameters.
    let scene = Scene::new(vec![], &lo, &hi, 0.0).unwrap();
    let mut p = LaplacianParams::biased(10, 0.05, 0);
    p.phi_r = f64::NAN;
    let e = laplacian_rrt_star(&reference, &scene, &p, &mut AlwaysValid).unwrap_err();
    assert!(matches!(e, PlanError::InvalidParameter { name: "phi_r", .. }), "{e}");
    let mut p = LaplacianParams::biased(10, 0.05, 0);
    p.near_radius = 0.0;
    assert!(laplacian_rrt_star(&reference, &scene, &p, &mut AlwaysValid).is_err());
    // NaN in the reference is rejected by the trajectory type itself.
    assert!(Trajectory::equitemporal(vec![0.0, f64::NAN, 1.0, 1.0], 2, 0.1).is_err());
    // Start outside the box.
    let far = Trajectory::equitemporal(vec![5.0, 0.0, 0.5, 0.0, 1.0, 0.0], 2, 0.1).unwrap();
    let e = laplacian_rrt_star(&far, &scene, &LaplacianParams::biased(10, 0.05, 0), &mut AlwaysValid).unwrap_err();
    assert!(matches!(e, PlanError::InvalidParameter { name: "start", .. }), "{e}");
}
