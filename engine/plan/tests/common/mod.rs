//! Scenes shared by the planner tests (also used by the figure example, which copies them).

#![allow(dead_code)]

use mimic_lte::Trajectory;
use mimic_plan::Obstacle;
use mimic_plan::rrt::Scene;

/// Fig. 2.14 scene: a sinusoidal 2D reference `y = 0.15 sin(2 pi x)` on `[0, 1]`, `n = 60`,
/// blocked by a disc and a box lying on it.
pub fn sinusoid_scene() -> (Trajectory, Scene) {
    let n = 60;
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let x = i as f64 / (n - 1) as f64;
            [x, 0.15 * (2.0 * std::f64::consts::PI * x).sin()]
        })
        .collect();
    let reference = Trajectory::equitemporal(pts, 2, 0.01).unwrap();
    let obstacles = vec![
        Obstacle::sphere(&[0.27, 0.13], 0.07).unwrap(),
        Obstacle::cuboid(&[0.72, -0.15], &[0.05, 0.05]).unwrap(),
    ];
    let scene = Scene::new(obstacles, &[-0.1, -0.5], &[1.1, 0.5], 0.005).unwrap();
    (reference, scene)
}

/// Fig. 2.17 scene: a straight reference from `(0, 0)` to `(1, 0)`, `n = 50`, a disc slightly
/// below the line (so the shorter way round is above).
pub fn straight_scene() -> (Trajectory, Scene) {
    let n = 50;
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| [i as f64 / (n - 1) as f64, 0.0])
        .collect();
    let reference = Trajectory::equitemporal(pts, 2, 0.01).unwrap();
    let obstacles = vec![Obstacle::sphere(&[0.5, -0.03], 0.12).unwrap()];
    let scene = Scene::new(obstacles, &[-0.1, -0.5], &[1.1, 0.5], 0.005).unwrap();
    (reference, scene)
}
