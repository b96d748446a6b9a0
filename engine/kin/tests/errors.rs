//! Bad input gives typed errors that name the element and its file:line, or the unknown name
//! with the valid alternatives.

use std::path::PathBuf;

use mimic_kin::{KinError, Model};

fn load(text: &str) -> Result<Model, KinError> {
    Model::from_str_at(text, "/virtual/test.xml")
}

fn models_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models")
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let err = Model::from_file("/nonexistent/robot.xml").unwrap_err();
    assert!(matches!(&err, KinError::Io { path, .. } if path.ends_with("robot.xml")), "{err}");
    assert!(err.to_string().contains("/nonexistent/robot.xml"));
}

#[test]
fn missing_include_names_the_included_file() {
    let dir = std::env::temp_dir().join(format!("mimic-kin-inc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let main = dir.join("main.xml");
    std::fs::write(&main, "<mujoco>\n  <include file=\"nothere.xml\"/>\n</mujoco>\n").unwrap();
    let err = Model::from_file(&main).unwrap_err();
    assert!(matches!(&err, KinError::Io { path, .. } if path.ends_with("nothere.xml")), "{err}");
}

#[test]
fn include_cycle_is_detected_at_the_include_line() {
    let dir = std::env::temp_dir().join(format!("mimic-kin-cycle-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a.xml"), "<mujoco>\n<include file=\"b.xml\"/>\n</mujoco>").unwrap();
    std::fs::write(dir.join("b.xml"), "<mujoco>\n\n<include file=\"a.xml\"/>\n</mujoco>").unwrap();
    let err = Model::from_file(dir.join("a.xml")).unwrap_err();
    match &err {
        KinError::IncludeCycle { at, .. } => {
            assert!(at.file.ends_with("b.xml"));
            assert_eq!(at.line, 3);
        }
        _ => panic!("expected IncludeCycle, got {err}"),
    }
}

#[test]
fn unsupported_frame_element_names_element_and_line() {
    let err = load("<mujoco>\n  <worldbody>\n    <body name=\"a\">\n      <frame pos=\"0 0 1\"/>\n    </body>\n  </worldbody>\n</mujoco>")
        .unwrap_err();
    match &err {
        KinError::UnsupportedElement { at, element, .. } => {
            assert_eq!(element, "frame");
            assert_eq!((at.line, at.col), (4, 7));
        }
        _ => panic!("expected UnsupportedElement, got {err}"),
    }
    assert!(err.to_string().contains("test.xml:4:7"), "{err}");
}

#[test]
fn mesh_geom_is_unsupported_value_with_line() {
    let err = load("<mujoco><worldbody>\n<body><geom type=\"mesh\" mesh=\"m\"/></body></worldbody></mujoco>").unwrap_err();
    match &err {
        KinError::UnsupportedValue { at, attribute, value, .. } => {
            assert_eq!(*attribute, "type");
            assert_eq!(value, "mesh");
            assert_eq!(at.line, 2);
        }
        _ => panic!("expected UnsupportedValue, got {err}"),
    }
}

#[test]
fn unknown_default_class_is_reported() {
    let err = load("<mujoco><worldbody><body><joint class=\"nope\"/></body></worldbody></mujoco>").unwrap_err();
    assert!(matches!(&err, KinError::UnknownClass { class, .. } if class == "nope"), "{err}");
}

#[test]
fn malformed_numbers_and_xml_are_reported() {
    let err = load("<mujoco><worldbody><body pos=\"0 x 1\"/></worldbody></mujoco>").unwrap_err();
    assert!(matches!(&err, KinError::BadAttribute { attribute: "pos", .. }), "{err}");
    let err = load("<mujoco><worldbody><body pos=\"0 0\"/></worldbody></mujoco>").unwrap_err();
    assert!(matches!(&err, KinError::BadAttribute { attribute: "pos", .. }), "{err}");
    let err = load("<mujoco><worldbody>").unwrap_err();
    assert!(matches!(&err, KinError::Xml { .. }), "{err}");
    let err = load("<robot/>").unwrap_err();
    assert!(matches!(&err, KinError::NotMjcf { found, .. } if found == "robot"), "{err}");
    let err = load("<mujoco><worldbody><body><joint type=\"spiral\"/></body></worldbody></mujoco>").unwrap_err();
    assert!(matches!(&err, KinError::UnsupportedValue { attribute: "type", .. }), "{err}");
}

#[test]
fn unknown_names_list_the_alternatives() {
    let model = Model::from_file(models_dir().join("planar3.xml")).unwrap();
    let err = model.joint_id("elbow").unwrap_err();
    assert!(matches!(&err, KinError::UnknownJoint { name, .. } if name == "elbow"));
    assert!(err.to_string().contains("p3_j1, p3_j2, p3_j3"), "{err}");
    let err = model.site_id("tool").unwrap_err();
    assert!(matches!(&err, KinError::UnknownSite { .. }));
    assert!(err.to_string().contains("p3_ee"), "{err}");
    assert!(matches!(model.body_id("x"), Err(KinError::UnknownBody { .. })));
    assert!(matches!(model.geom_id("x"), Err(KinError::UnknownGeom { .. })));
}

#[test]
fn wrong_sizes_are_reported() {
    let model = Model::from_file(models_dir().join("planar3.xml")).unwrap();
    let mut ws = model.workspace();
    let err = model.forward(&[0.0; 2], &mut ws).unwrap_err();
    assert!(matches!(err, KinError::WrongSize { what: "q", expected: 3, found: 2 }), "{err}");
    model.forward(&model.qpos0, &mut ws).unwrap();
    let mut small = nalgebra::Matrix3xX::zeros(2);
    let mut ok = model.jacobian_buffer();
    let site = model.site_id("p3_ee").unwrap();
    let err = model.site_jacobian(&ws, site, &mut small, &mut ok).unwrap_err();
    assert!(matches!(err, KinError::WrongSize { expected: 3, found: 2, .. }), "{err}");
}

#[test]
fn plane_has_no_distance_shape() {
    let model = Model::from_file(models_dir().join("hrp4.xml")).unwrap();
    let floor = model.geom_id("floor").unwrap();
    let err = mimic_kin::collision_shape(&model, floor).unwrap_err();
    assert!(matches!(err, KinError::NoDistanceShape { shape: "plane", .. }), "{err}");
}

#[test]
fn free_joint_below_the_top_level_is_rejected_like_mujoco() {
    let err =
        load("<mujoco><worldbody><body><geom size=\".1\"/>\n<body><freejoint/><geom size=\".1\"/></body></body></worldbody></mujoco>")
            .unwrap_err();
    assert!(matches!(&err, KinError::UnsupportedElement { at, element, .. } if element == "body" && at.line == 2), "{err}");
    let err = load("<mujoco><worldbody><body><freejoint/><joint/><geom size=\".1\"/></body></worldbody></mujoco>").unwrap_err();
    assert!(err.to_string().contains("only joint"), "{err}");
}

#[test]
fn two_orientation_forms_on_one_element_are_rejected() {
    let err =
        load("<mujoco><worldbody>\n<body quat=\"1 0 0 0\" euler=\"0 0 1\"><geom size=\".1\"/></body></worldbody></mujoco>").unwrap_err();
    match &err {
        KinError::BadAttribute { at, value, .. } => {
            assert_eq!(at.line, 2);
            assert_eq!(value, "quat + euler");
        }
        _ => panic!("expected BadAttribute, got {err}"),
    }
}

#[test]
fn unknown_childclass_is_reported_at_the_body() {
    let err = load("<mujoco><worldbody>\n\n<body childclass=\"ghost\"><geom size=\".1\"/></body></worldbody></mujoco>").unwrap_err();
    assert!(matches!(&err, KinError::UnknownClass { at, class, .. } if class == "ghost" && at.line == 3), "{err}");
}

#[test]
fn unknown_body_in_contact_exclude_is_reported() {
    let err = load(
        "<mujoco><worldbody><body name=\"a\"><geom size=\".1\"/></body></worldbody>\
         <contact><exclude body1=\"a\" body2=\"b\"/></contact></mujoco>",
    )
    .unwrap_err();
    assert!(matches!(&err, KinError::UnknownBody { name, .. } if name == "b"), "{err}");
}
