//! Every MJCF file in `py-sims/models` (robots and the scenes that include them) loads and
//! agrees with MuJoCo at qpos0: sizes, body masses (explicit and geom-inferred), body and site
//! positions, centre of mass, geom order and the geom pairs MuJoCo's collision filter tests
//! (`tests/data/models_summary.json`, from `gen_kin_golden.py`).

use std::path::PathBuf;

use mimic_kin::{BodyId, Model, SiteId};
use serde_json::Value;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn every_shipped_model_matches_mujoco_at_qpos0() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("tests/data/models_summary.json")).unwrap();
    let summary: Value = serde_json::from_str(&text).unwrap();
    let files: Vec<_> = std::fs::read_dir(root.join("../../py-sims/models"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".xml"))
        .collect();
    assert!(files.len() >= 7, "{files:?}");
    for file in files {
        let g = &summary[&file];
        assert!(g.is_object(), "{file} missing from models_summary.json: rerun gen_kin_golden.py");
        let model = Model::from_file(root.join("../..").join(g["model"].as_str().unwrap())).unwrap_or_else(|e| panic!("{file}: {e}"));
        let count = |k: &str| g[k].as_u64().unwrap() as usize;
        assert_eq!(model.nq, count("nq"), "{file} nq");
        assert_eq!(model.nv, count("nv"), "{file} nv");
        assert_eq!(model.bodies.len(), count("nbody"), "{file} nbody");
        assert_eq!(model.joints.len(), count("njnt"), "{file} njnt");
        assert_eq!(model.sites.len(), count("nsite"), "{file} nsite");
        assert_eq!(model.geoms.len(), count("ngeom"), "{file} ngeom");
        let masses: Vec<f64> = model.bodies.iter().map(|b| b.mass).collect();
        assert!(max_diff(&masses, &floats(&g["body_mass"])) < 1e-9, "{file} body masses");
        assert!((model.total_mass() - g["total_mass"].as_f64().unwrap()).abs() < 1e-9);
        assert!(max_diff(&model.qpos0, &floats(&g["qpos0"])) < 1e-11, "{file} qpos0");
        let mut ws = model.workspace();
        model.forward(&model.qpos0, &mut ws).unwrap();
        let pos: Vec<f64> = (0..model.bodies.len()).flat_map(|b| ws.body_position(BodyId(b)).iter().copied().collect::<Vec<_>>()).collect();
        assert!(max_diff(&pos, &floats(&g["body_pos"])) < 1e-9, "{file} body positions");
        let sites: Vec<f64> =
            (0..model.sites.len()).flat_map(|s| ws.site_position(SiteId(s)).iter().copied().collect::<Vec<_>>()).collect();
        assert!(max_diff(&sites, &floats(&g["site_pos"])) < 1e-9, "{file} site positions");
        assert!(max_diff(ws.subtree_com(BodyId(0)).as_slice(), &floats(&g["com"])) < 1e-9, "{file} com");
        let names: Vec<&str> = g["geom_names"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
        for (i, geom) in model.geoms.iter().enumerate() {
            assert_eq!(geom.name.as_deref().unwrap_or(""), names[i], "{file} geom order");
        }
        let mine: Vec<(usize, usize)> = model.collision_pairs().iter().map(|&(a, b)| (a.0, b.0)).collect();
        let theirs: Vec<(usize, usize)> = g["collision_pairs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| (p[0].as_u64().unwrap() as usize, p[1].as_u64().unwrap() as usize))
            .collect();
        let only_mine: Vec<_> = mine.iter().filter(|p| !theirs.contains(p)).map(|&(a, b)| (names[a], names[b])).collect();
        let only_theirs: Vec<_> = theirs.iter().filter(|p| !mine.contains(p)).map(|&(a, b)| (names[a], names[b])).collect();
        assert!(
            only_mine.is_empty() && only_theirs.is_empty(),
            "{file} collision pairs: only mimic-kin {only_mine:?}, only MuJoCo {only_theirs:?}"
        );
    }
}
