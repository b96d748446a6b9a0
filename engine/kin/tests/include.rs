//! `<include>` file names resolve against the main model file's folder, also inside included
//! files, as in MuJoCo 4.0.1 (checked there: `main.xml` -> `sub/a.xml` -> `b.xml` loads the
//! `b.xml` next to `main.xml`, not `sub/b.xml`).

use mimic_kin::Model;

#[test]
fn nested_include_resolves_against_the_main_file_folder() {
    let dir = std::env::temp_dir().join(format!("mimic-kin-nested-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("main.xml"), r#"<mujoco><include file="sub/a.xml"/></mujoco>"#).unwrap();
    std::fs::write(dir.join("sub/a.xml"), r#"<mujoco><include file="b.xml"/></mujoco>"#).unwrap();
    let body = |name: &str| format!(r#"<mujoco><worldbody><body name="{name}"><geom size=".1"/></body></worldbody></mujoco>"#);
    std::fs::write(dir.join("sub/b.xml"), body("in_sub")).unwrap();
    std::fs::write(dir.join("b.xml"), body("in_main_dir")).unwrap();
    let model = Model::from_file(dir.join("main.xml")).unwrap();
    assert!(model.body_id("in_main_dir").is_ok());
    assert!(model.body_id("in_sub").is_err());
}

#[test]
fn included_sections_merge_into_one_model() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models");
    let scene = Model::from_file(root.join("scene_airhockey.xml")).unwrap();
    let arm = Model::from_file(root.join("planar3.xml")).unwrap();
    // the arm's bodies come first, then the scene's table and puck
    assert_eq!(scene.bodies.len(), arm.bodies.len() + 2);
    assert_eq!(scene.nq, arm.nq + 7);
    assert!(scene.site_id("p3_ee").is_ok() && scene.site_id("puck_center").is_ok());
}
