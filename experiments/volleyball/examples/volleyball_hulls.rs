//! Writes the data of the hull figure of docs/scenarios/volleyball.md (cf. Fig. 2.21 right):
//! one planned hitting motion (hit at 70 deg on the circle, far right, where the unshifted
//! hulls cross the workspace boundary), its path, the 16-point hull boxes of its pieces after
//! the avoidance, and the hulls without avoidance for comparison, as CSV on stdout.
//!
//! `cargo run --release -p mimic-volleyball --example volleyball_hulls > hulls.csv`
//! (`scripts/plots/volleyball_hulls.py` runs it and draws the figure.)

use mimic_volleyball::HitPlanner;
use mimic_volleyball::hull::{Workspace, piece_box};
use mimic_volleyball::impact::ImpactModel;
use mimic_volleyball::spline::DIM;

#[path = "../tests/common/volleyball_scene.rs"]
mod scene;

fn main() {
    let reference = scene::reference();
    // the unit's default impact model (hit_planner's restitution / stick defaults)
    let cfg = scene::config(ImpactModel { restitution: 0.083, stick: 0.344 });
    let flight = scene::throw(-0.85, 0.15, 70.0, 0.8);
    // without avoidance: the same plan with the workspace opened up (no shifts needed)
    let mut open = cfg.clone();
    open.workspace = Workspace { x: [-1.0, 1.0], y: [-1.0, 1.0] };
    let mut before = HitPlanner::new(open, reference.clone());
    before.plan(&flight, 0.08, reference.start()).expect("plan without avoidance");
    let mut after = HitPlanner::new(cfg, reference.clone());
    let rep = after.plan(&flight, 0.08, reference.start()).expect("plan with avoidance");
    println!("kind,k,a,b,c,d");
    for (name, p) in [("before", &before), ("after", &after)] {
        let map = *p.time_map().unwrap();
        let d = p.deformation();
        for k in 0..d.len() - 1 {
            let b = piece_box(d, k, &map, p.reference());
            println!("hull_{name},{k},{},{},{},{}", b[0], b[1], b[2], b[3]);
        }
        let (mut x, mut v, mut acc) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        let mut s = map.t_start;
        let mut i = 0;
        while s <= map.t_end() {
            p.sample(s, &mut x, &mut v, &mut acc);
            println!("path_{name},{i},{},{},{},{}", s, x[0], x[1], v[0].hypot(v[1]));
            s += 0.002;
            i += 1;
        }
    }
    eprintln!("avoidance rounds {}, clearance {:.4} m", rep.avoidance.iterations, rep.avoidance.clearance);
}
