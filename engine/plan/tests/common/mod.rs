//! Scenes shared by the planner tests (also included with `#[path]` by the `rrt_peer` example and
//! by the `planning_figures` and `plan_scaling` examples of experiments/trajectory_figures).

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
    let obstacles = vec![Obstacle::sphere(&[0.27, 0.13], 0.07).unwrap(), Obstacle::cuboid(&[0.72, -0.15], &[0.05, 0.05]).unwrap()];
    let scene = Scene::new(obstacles, &[-0.1, -0.5], &[1.1, 0.5], 0.005).unwrap();
    (reference, scene)
}

/// Fig. 2.17 scene: a straight reference from `(0, 0)` to `(1, 0)`, `n = 50`, a disc slightly
/// below the line (so the shorter way round is above).
pub fn straight_scene() -> (Trajectory, Scene) {
    let n = 50;
    let pts: Vec<f64> = (0..n).flat_map(|i| [i as f64 / (n - 1) as f64, 0.0]).collect();
    let reference = Trajectory::equitemporal(pts, 2, 0.01).unwrap();
    let obstacles = vec![Obstacle::sphere(&[0.5, -0.03], 0.12).unwrap()];
    let scene = Scene::new(obstacles, &[-0.1, -0.5], &[1.1, 0.5], 0.005).unwrap();
    (reference, scene)
}

/// Lift-the-cup scene (Sec. 2.10.3, Fig. 2.27), metres, robot at the origin facing +x: the
/// right hand brings a cup from under the table top (z in [0.70, 0.74], front edge x = 0.40)
/// back, up and onto the table; a stack of books stands at the front edge on the
/// demonstrated path. `n = 80` samples of a cubic Bezier demonstration.
pub fn cup_scene() -> (Trajectory, Scene) {
    let n = 80;
    let c = [[0.50, -0.20, 0.55], [0.22, -0.20, 0.58], [0.26, -0.20, 0.95], [0.58, -0.20, 0.80]];
    let pts: Vec<f64> = (0..n)
        .flat_map(|i| {
            let t = i as f64 / (n - 1) as f64;
            let w = [(1.0 - t).powi(3), 3.0 * t * (1.0 - t).powi(2), 3.0 * t * t * (1.0 - t), t.powi(3)];
            (0..3).map(move |k| (0..4).map(|j| w[j] * c[j][k]).sum::<f64>())
        })
        .collect();
    let reference = Trajectory::equitemporal(pts, 3, 4.0 / (n - 1) as f64).unwrap();
    let obstacles = vec![
        Obstacle::cuboid(&[0.55, -0.20, 0.72], &[0.15, 0.40, 0.02]).unwrap(),
        Obstacle::cuboid(&[0.45, -0.11, 0.84], &[0.04, 0.10, 0.10]).unwrap(),
    ];
    let scene = Scene::new(obstacles, &[0.1, -0.6, 0.4], &[0.8, 0.2, 1.2], 0.01).unwrap();
    (reference, scene)
}
