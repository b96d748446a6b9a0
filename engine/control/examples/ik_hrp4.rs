//! The humanoid IK workload of `benches/peers/ik_vs_mink.py`: hrp4 from `qpos0`, level 1 both
//! soles' pose held, level 2 COM x-y to (0.03, 0), level 3 both hands to (0.4, +-0.3, 1.0) m;
//! `iterations` steps `q <- q (+) dq`. Prints one JSON line: mean / median time per step
//! (FK + Jacobians + prioritized solve), and the final task errors.
//!
//! ```sh
//! cargo run --release -p mimic-control --example ik_hrp4 -- [iterations] [collision]
//! ```
//!
//! With `collision`, a collision level (forearm / forearm and upper arm / other forearm,
//! activation 5 cm) sits between the feet and the COM; `crossing` adds it and crosses the
//! hand targets over, so that the forearms meet and the level is active. `min_gap_m` is the
//! smallest surface distance of the three pairs along the run (measured in every mode).
use mimic_control::ik::{Ik, IkParams, Task, integrate};
use mimic_kin::Model;
use nalgebra::Vector3;
use std::time::Instant;

fn main() {
    let iterations: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(100);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../py-sims/models/hrp4.xml");
    let m = Model::from_file(path).expect("hrp4 model");
    let site = |n: &str| m.site_id(n).expect("site");
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let pose = |ws: &mimic_kin::Workspace, n: &str| (*ws.site_position(site(n)), ws.site_rotation(site(n)));
    let ((lp, lr), (rp, rr)) = (pose(&ws, "l_sole"), pose(&ws, "r_sole"));
    let mode = std::env::args().nth(2).unwrap_or_default();
    // `crossing`: the hands cross over (the forearms meet, the collision level is active)
    let hands = if mode == "crossing" {
        [Vector3::new(0.30, -0.12, 1.0), Vector3::new(0.30, 0.12, 1.0)]
    } else {
        [Vector3::new(0.4, 0.3, 1.0), Vector3::new(0.4, -0.3, 1.0)]
    };
    let com = Vector3::new(0.03, 0.0, 0.0);
    let levels = vec![
        vec![
            Task::position(site("l_sole"), lp),
            Task::orientation(site("l_sole"), lr),
            Task::position(site("r_sole"), rp),
            Task::orientation(site("r_sole"), rr),
        ],
        vec![Task::com(com).axes([true, true, false])],
        vec![Task::position(site("l_hand"), hands[0]), Task::position(site("r_hand"), hands[1])],
    ];
    let params = IkParams { damping: 1e-4, max_step: if mode == "crossing" { 0.05 } else { 0.1 }, ..IkParams::default() };
    let collision = mode == "collision" || mode == "crossing";
    let g = |n: &str| m.geom_id(n).expect("geom");
    let ca = mimic_control::collision::CollisionAvoidance {
        pairs: vec![
            (g("l_forearm_geom"), g("r_forearm_geom")),
            (g("l_upper_arm_geom"), g("r_forearm_geom")),
            (g("r_upper_arm_geom"), g("l_forearm_geom")),
        ],
        d_act: 0.05,
        gain: 0.5,
    };
    let mut ik = if collision {
        Ik::with_collision(&m, levels, params, 1, ca.clone()).expect("IK")
    } else {
        Ik::new(&m, levels, params).expect("IK")
    };
    let mut dq = vec![0.0; m.nv];
    let mut times = Vec::with_capacity(iterations);
    let mut min_gap = f64::INFINITY;
    let mut active_times = Vec::with_capacity(iterations);
    let mut passes = 0usize;
    for _ in 0..iterations {
        let t0 = Instant::now();
        ik.step(&m, &q, &mut dq).expect("IK step");
        times.push(t0.elapsed().as_secs_f64() * 1e6);
        passes += ik.passes();
        if collision && ik.active_rows(1) > 0 {
            active_times.push(*times.last().unwrap());
        }
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        // the smallest surface distance of the pairs along the run (not timed)
        m.forward(&q, &mut ws).unwrap();
        for i in 0..ca.pairs.len() {
            min_gap = min_gap.min(ca.distance(&m, &ws, i).unwrap());
        }
    }
    m.forward(&q, &mut ws).unwrap();
    let hand_err = ((ws.site_position(site("l_hand")) - hands[0]).norm() + (ws.site_position(site("r_hand")) - hands[1]).norm()) / 2.0;
    let foot_err = ((ws.site_position(site("l_sole")) - lp).norm()).max((ws.site_position(site("r_sole")) - rp).norm());
    let c = ws.subtree_com(mimic_kin::BodyId(0));
    let com_err = ((c.x - com.x).powi(2) + (c.y - com.y).powi(2)).sqrt();
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    active_times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let active_median = active_times.get(active_times.len() / 2).copied().unwrap_or(f64::NAN);
    let mut sorted = times.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    println!(
        "{{\"iterations\": {iterations}, \"collision\": {collision}, \"mean_step_us\": {mean:.3}, \"median_step_us\": {:.3}, \"hand_error_m\": {hand_err:.3e}, \"foot_error_m\": {foot_err:.3e}, \"com_error_m\": {com_err:.3e}, \"min_gap_m\": {min_gap:.4e}, \"collision_active_steps\": {}, \"median_active_step_us\": {:.3}, \"mean_passes\": {:.3}}}",
        sorted[sorted.len() / 2],
        active_times.len(),
        active_median,
        passes as f64 / iterations as f64
    );
}
