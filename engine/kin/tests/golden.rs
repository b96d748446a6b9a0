//! mimic-kin against MuJoCo: golden data written by `tests/py/gen_kin_golden.py`
//! (`mj_kinematics`, `mj_comPos`, `mj_jacSite`, `mj_jacSubtreeCom`, `mj_geomDistance` on random
//! configurations). Positions, rotations and Jacobians must agree to 1e-9; geom distances
//! to 1e-9 for sphere/capsule pairs (closed form on both sides) and to 5e-5 for pairs with a
//! box or cylinder (GJK here, MuJoCo's convex solver there); penetration counts as 0.
//!
//! `MIMIC_KIN_GOLDEN_DIR` points the test at freshly generated files (the pytest
//! `tests/py/test_kin_golden.py` does that with 1000 configurations per model).

use std::path::PathBuf;

use mimic_kin::{BodyId, GeomShapes, Model, Shape};
use serde_json::Value;

const TOL: f64 = 1e-9;
/// Sphere/capsule pairs are closed-form on both sides.
const TOL_DIST_EXACT: f64 = 1e-9;
/// Pairs with a box or cylinder: GJK here (parry), MuJoCo's convex solver there.
const TOL_DIST_GJK: f64 = 5e-5;

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn golden_dir() -> PathBuf {
    std::env::var_os("MIMIC_KIN_GOLDEN_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data"))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// Largest absolute difference seen per quantity, for the report.
#[derive(Default)]
struct MaxErr(Vec<(String, f64)>);

impl MaxErr {
    fn see(&mut self, what: &str, mine: &[f64], theirs: &[f64]) {
        assert_eq!(mine.len(), theirs.len(), "{what}: length");
        let e = mine.iter().zip(theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        match self.0.iter_mut().find(|(w, _)| w == what) {
            Some(slot) => slot.1 = slot.1.max(e),
            None => self.0.push((what.to_string(), e)),
        }
    }
}

fn check_model(name: &str) {
    let path = golden_dir().join(format!("golden_{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let g: Value = serde_json::from_str(&text).expect("golden JSON");
    let model = Model::from_file(repo_root().join(g["model"].as_str().unwrap())).expect("model loads");

    assert_eq!(model.nq, g["nq"].as_u64().unwrap() as usize, "nq");
    assert_eq!(model.nv, g["nv"].as_u64().unwrap() as usize, "nv");
    let mass = g["total_mass"].as_f64().unwrap();
    assert!((model.total_mass() - mass).abs() < TOL, "mass {} vs {mass}", model.total_mass());
    let names: Vec<Option<&str>> = model.bodies.iter().map(|b| b.name.as_deref()).collect();
    let g_bodies: Vec<&str> = g["body_names"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    for (i, gb) in g_bodies.iter().enumerate().skip(1) {
        assert_eq!(names[i].unwrap_or(""), *gb, "body order");
    }
    for lj in g["limited_joints"].as_array().unwrap() {
        let j = model.joint_id(lj["name"].as_str().unwrap()).unwrap();
        let (lo, hi) = model.joints[j.0].range.expect("limited");
        assert!((lo - lj["lo"].as_f64().unwrap()).abs() < 1e-12, "range of {:?}", model.joints[j.0].name);
        assert!((hi - lj["hi"].as_f64().unwrap()).abs() < 1e-12, "range of {:?}", model.joints[j.0].name);
    }
    let n_limited = model.joint_limits().count();
    assert_eq!(n_limited, g["limited_joints"].as_array().unwrap().len(), "limited joints");

    let sites: Vec<_> = g["site_names"].as_array().unwrap().iter().map(|s| model.site_id(s.as_str().unwrap()).unwrap()).collect();
    let jac_sites: Vec<(String, _)> = g["jac_sites"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s.as_str().unwrap().to_string(), model.site_id(s.as_str().unwrap()).unwrap()))
        .collect();
    let root = model.body_id(g["root"].as_str().unwrap()).unwrap();
    let pairs: Vec<_> = g["geom_pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (model.geom_id(p[0].as_str().unwrap()).unwrap(), model.geom_id(p[1].as_str().unwrap()).unwrap()))
        .collect();
    let shapes = GeomShapes::new(&model);
    let exact: Vec<String> = model
        .geoms
        .iter()
        .filter(|g| matches!(g.shape, Shape::Sphere { .. } | Shape::Capsule { .. }))
        .filter_map(|g| g.name.clone())
        .collect();

    let mut ws = model.workspace();
    let (mut jp, mut jr, mut jc) = (model.jacobian_buffer(), model.jacobian_buffer(), model.jacobian_buffer());
    let mut err = MaxErr::default();
    let row_major = |m: &nalgebra::Matrix3xX<f64>| -> Vec<f64> { m.transpose().iter().copied().collect() };
    let configs = g["configs"].as_array().unwrap();
    for c in configs {
        let q = floats(&c["q"]);
        model.forward(&q, &mut ws).unwrap();
        if let Some(bp) = c.get("body_pos") {
            let mine: Vec<f64> =
                (0..model.bodies.len()).flat_map(|b| ws.body_position(BodyId(b)).iter().copied().collect::<Vec<_>>()).collect();
            err.see("body_pos", &mine, &floats(bp));
        }
        let mine: Vec<f64> = sites.iter().flat_map(|&s| ws.site_position(s).iter().copied().collect::<Vec<_>>()).collect();
        err.see("site_pos", &mine, &floats(&c["site_pos"]));
        let mine: Vec<f64> = sites.iter().flat_map(|&s| ws.site_rotation(s).transpose().iter().copied().collect::<Vec<_>>()).collect();
        err.see("site_mat", &mine, &floats(&c["site_mat"]));
        err.see("com", ws.subtree_com(BodyId(0)).as_slice(), &floats(&c["com"]));
        err.see("root_com", ws.subtree_com(root).as_slice(), &floats(&c["root_com"]));
        for (name, s) in &jac_sites {
            model.site_jacobian(&ws, *s, &mut jp, &mut jr).unwrap();
            err.see("jacp", &row_major(&jp), &floats(&c[format!("jacp:{name}")]));
            err.see("jacr", &row_major(&jr), &floats(&c[format!("jacr:{name}")]));
        }
        model.com_jacobian(&ws, BodyId(0), &mut jc).unwrap();
        err.see("jac_com", &row_major(&jc), &floats(&c["jac_com"]));
        model.com_jacobian(&ws, root, &mut jc).unwrap();
        err.see("jac_root_com", &row_major(&jc), &floats(&c["jac_root_com"]));
        let mine: Vec<f64> = pairs.iter().map(|&(a, b)| shapes.distance(&model, &ws, a, b).unwrap()).collect();
        // MuJoCo's distance is signed (negative = penetration depth); parry's is 0 on contact.
        let theirs: Vec<f64> = floats(&c["dist"]).into_iter().map(|d| d.max(0.0)).collect();
        for (k, (a, b)) in g["geom_pairs"].as_array().unwrap().iter().map(|p| (p[0].as_str().unwrap(), p[1].as_str().unwrap())).enumerate()
        {
            err.see(&format!("dist {a}-{b}"), &mine[k..k + 1], &theirs[k..k + 1]);
        }
    }
    eprintln!("{name}: {} configs, max abs errors {:?}", configs.len(), err.0);
    for (what, e) in &err.0 {
        let tol = match what.strip_prefix("dist ") {
            None => TOL,
            Some(pair) if pair.split('-').all(|g| exact.contains(&g.to_string())) => TOL_DIST_EXACT,
            Some(_) => TOL_DIST_GJK,
        };
        assert!(*e < tol, "{name}: {what} differs from MuJoCo by {e:e} (tolerance {tol:e})");
    }
}

#[test]
fn planar3_matches_mujoco() {
    check_model("planar3");
}

#[test]
fn iiwa7_matches_mujoco() {
    check_model("iiwa7");
}

#[test]
fn hrp4_matches_mujoco() {
    check_model("hrp4");
}

#[test]
fn airhockey_scene_with_include_and_free_puck_matches_mujoco() {
    check_model("scene_airhockey");
}

#[test]
fn all_mjcf_forms_match_mujoco() {
    check_model("mjcf_forms");
}
