use mimic_kin::Model;
use std::path::PathBuf;

pub fn model(name: &str) -> Model {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models").join(name);
    Model::from_file(p).expect("model loads")
}
