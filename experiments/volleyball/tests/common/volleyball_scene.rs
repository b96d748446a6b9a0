//! The volleyball test scene shared by the hit-planner tests, its benchmark and the hull
//! figure example (included with `#[path]`): the planar arm under the air-hockey table's
//! inclined gravity, the workspace and waypoints of `scenarios/volleyball.toml`, and throws
//! from the far end of the table onto the 0.5 m circle.

#![allow(dead_code)]

use mimic_volleyball::PlannerConfig;
use mimic_volleyball::arm::Arm;
use mimic_volleyball::hull::Workspace;
use mimic_volleyball::impact::{ImpactModel, Parabola};
use mimic_volleyball::reference::Reference;
use std::path::PathBuf;

/// In-plane gravity of the inclined table, m/s^2.
pub const G: f64 = 2.539;

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The demonstrated hitting motion of the scenario (hit at 0.35 s, 50 ms segments).
pub fn reference() -> Reference {
    Reference::read_csv(&repo().join("scenarios/data/volleyball_reference.csv"), 0.35, 0.05).expect("reference")
}

/// The planner configuration of the scene with the given impact model.
pub fn config(impact: ImpactModel) -> PlannerConfig {
    PlannerConfig {
        arm: Arm::default(),
        impact,
        g: G,
        base: [0.0, 0.0],
        rc: 0.5,
        arc_deg: [40.0, 150.0],
        waypoints: [[-0.40, 0.34], [-0.80, 0.0]],
        puck_radius: 0.032,
        min_reach: 0.2,
        max_reach: 0.45,
        freeze: 0.04,
        horizon: 1.5,
        inner: None,
        max_plate_speed: 3.0,
        workspace: Workspace { x: [-0.33, 0.33], y: [0.0, 0.68] },
        eta: 1.5,
        max_iter: 20,
        joint_margin: 0.02,
        check_step: 0.005,
    }
}

/// A throw from `(x0, y0)` reaching the point at `angle` deg on the 0.5 m circle after `t`.
pub fn throw(x0: f64, y0: f64, angle: f64, t: f64) -> Parabola {
    let (xt, yt) = (0.5 * angle.to_radians().cos(), 0.5 * angle.to_radians().sin());
    Parabola { t0: 0.0, p0: [x0, y0], v0: [(xt - x0) / t, (yt - y0 + 0.5 * G * t * t) / t], g: G }
}
