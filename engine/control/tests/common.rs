#![allow(dead_code)]
use mimic_kin::Model;
use std::path::PathBuf;

pub fn model(name: &str) -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models").join(name);
    Model::from_file(p).expect("model loads")
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// J (rows of a level) times dq.
pub fn jdq(j: &nalgebra::DMatrix<f64>, dq: &[f64]) -> Vec<f64> {
    (0..j.nrows()).map(|r| (0..j.ncols()).map(|c| j[(r, c)] * dq[c]).sum()).collect()
}

/// Both soles held where they are in `ws` (position and orientation tasks).
pub fn feet(m: &Model, ws: &mimic_kin::Workspace) -> Vec<mimic_control::ik::Task> {
    use mimic_control::ik::Task;
    let site = |n: &str| m.site_id(n).unwrap();
    let mut t = Vec::new();
    for f in ["l_sole", "r_sole"] {
        t.push(Task::position(site(f), *ws.site_position(site(f))));
        t.push(Task::orientation(site(f), ws.site_rotation(site(f))));
    }
    t
}

/// The largest change of any of the first `levels` task velocities `J_l dq` between the
/// step `dq` (with the lower levels) and `dq_solo` (without them): 0 under strict priority.
pub fn higher_levels_change(ik: &mimic_control::ik::Ik, levels: usize, dq: &[f64], dq_solo: &[f64]) -> f64 {
    (0..levels)
        .map(|l| {
            let j = ik.level_system(l).0;
            jdq(j, dq).iter().zip(jdq(j, dq_solo)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}
