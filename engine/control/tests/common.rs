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
