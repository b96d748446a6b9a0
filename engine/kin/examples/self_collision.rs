//! Closest robot-robot geom pairs of the humanoid in a given posture: loads the MJCF, runs
//! forward kinematics, and measures every pair MuJoCo's collision filter would test between
//! two moving bodies.
//!
//! `cargo run --release -p mimic-kin --example self_collision -- [knee angle in rad]`

use std::path::PathBuf;

use mimic_kin::{GeomShapes, Model};

fn main() -> mimic_kin::Result<()> {
    let knee: f64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1.5);
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models/hrp4.xml");
    let model = Model::from_file(path)?;
    let mut q = model.qpos0.clone();
    for (name, value) in [("l_knee", knee), ("r_knee", knee), ("l_hip_pitch", -knee), ("r_hip_pitch", -knee)] {
        q[model.joints[model.joint_id(name)?.0].qpos_adr] = value;
    }
    let mut ws = model.workspace();
    model.forward(&q, &mut ws)?;
    let shapes = GeomShapes::new(&model);
    let name = |g: mimic_kin::GeomId| model.geoms[g.0].name.clone().unwrap_or_default();
    let mut rows = Vec::new();
    for &(a, b) in model.collision_pairs() {
        let moving = |g: mimic_kin::GeomId| model.geoms[g.0].body.0 != 0;
        if moving(a) && moving(b) {
            rows.push((shapes.distance(&model, &ws, a, b)?, name(a), name(b)));
        }
    }
    rows.sort_by(|x, y| x.0.total_cmp(&y.0));
    println!("{} self-collision pairs; closest at knee = {knee} rad:", rows.len());
    for (d, a, b) in rows.iter().take(5) {
        println!("  {d:8.4} m  {a} - {b}");
    }
    Ok(())
}
