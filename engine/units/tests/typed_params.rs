//! The typed parameters of `ik_controller`, `pl_field_controller`, `rrt_planner` and
//! `lte_planner` through the system-file loader: an unknown key, a wrong type and a missing
//! key give errors that name the key, with the unit's line; the parameter lists the registry
//! carries (for `mimic describe KIND --parameters`) are those of the docs' tables; every
//! documented default is a value of its key.

use mimic_cosim::params::typed::table;
use mimic_cosim::{ParamDefault, ParamDoc, ParamValue, Params, Registry, system};
use std::path::{Path, PathBuf};

const KINDS: [&str; 4] = ["ik_controller", "pl_field_controller", "rrt_planner", "lte_planner"];

fn registry() -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_units::register(&mut r);
    r
}

fn docs(kind: &str) -> Vec<ParamDoc> {
    (registry()
        .get(kind)
        .unwrap_or_else(|| panic!("{kind} registered"))
        .params
        .unwrap_or_else(|| panic!("{kind} documents its parameters")))()
}

/// The load error of a system with one unit of `kind` (its `name` on line 6) given `params`.
fn load_error(kind: &str, params: &str) -> String {
    let text = format!("[system]\nstop = 1.0\nstep = 0.01\n\n[[units]]\nname = \"u\"\nkind = \"{kind}\"\nparameters = {{ {params} }}\n");
    match system::load_str(&text, Path::new("bad.toml"), &registry()) {
        Ok(_) => panic!("{kind} should refuse {params}"),
        Err(e) => e.to_string(),
    }
}

fn assert_has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message lacks '{p}':\n{msg}");
    }
}

/// The accepted keys of `kind`, as the unknown-key error lists them.
fn accepted(kind: &str) -> String {
    let mut keys: Vec<&str> = docs(kind).iter().map(|d| d.key).collect();
    keys.sort_unstable();
    keys.join(", ")
}

#[test]
fn ik_controller_unknown_key_and_wrong_type() {
    let base = "model = \"hrp4.xml\", tasks = \"position:l_hand\"";
    let e = load_error("ik_controller", &format!("{base}, gian = 0.5"));
    assert_has(&e, &["bad.toml:6: unit 'u': unknown parameter 'gian'; this kind accepts: ", &accepted("ik_controller")]);
    assert_has(&e, &["collision_distance, collision_gain, collision_level, damping, feedback, foot_points, gain, "]);
    let e = load_error("ik_controller", &format!("{base}, gain = \"half\""));
    assert_has(&e, &["bad.toml:6: unit 'u': parameter 'gain' must be a number, got a string"]);
    let e = load_error("ik_controller", &format!("{base}, feedback = \"predicted\""));
    assert_has(&e, &["bad.toml:6", "parameter 'feedback' = \"predicted\": expected one of reference, measured"]);
    let e = load_error("ik_controller", "model = \"hrp4.xml\"");
    assert_has(&e, &["bad.toml:6", "parameter 'tasks' is required (priority levels separated by `|`"]);
}

#[test]
fn pl_field_controller_unknown_key_and_wrong_type() {
    let base = "demonstrations = \"d.csv\", obstacle_demo = [0.0], obstacle_half_extent = [0.1], goal_demo = [1.0]";
    let e = load_error("pl_field_controller", &format!("{base}, kappa = 3.0"));
    assert_has(&e, &["bad.toml:6: unit 'u': unknown parameter 'kappa'; this kind accepts: ", &accepted("pl_field_controller")]);
    let e = load_error("pl_field_controller", &format!("{base}, samples = 40.5"));
    assert_has(&e, &["bad.toml:6: unit 'u': parameter 'samples' must be an integer, got a float"]);
    let e = load_error("pl_field_controller", "demonstrations = \"d.csv\", obstacle_demo = [0.0, \"x\"]");
    assert_has(&e, &["bad.toml:6", "parameter 'obstacle_demo' must be an array of numbers, got a string"]);
    let e = load_error("pl_field_controller", "demonstrations = 3");
    assert_has(&e, &["bad.toml:6", "parameter 'demonstrations' must be a file path string, got an integer"]);
}

#[test]
fn rrt_planner_unknown_key_and_wrong_type() {
    let base = "reference = \"r.csv\", lo = [0.0, 0.0], hi = [1.0, 1.0]";
    let e = load_error("rrt_planner", &format!("{base}, sphere = [0.5, 0.0, 0.1]"));
    assert_has(&e, &["bad.toml:6: unit 'u': unknown parameter 'sphere'; this kind accepts: ", &accepted("rrt_planner")]);
    let e = load_error("rrt_planner", &format!("{base}, seed = -1"));
    assert_has(&e, &["bad.toml:6: unit 'u': parameter 'seed' = -1: must be >= 0"]);
    let e = load_error("rrt_planner", &format!("{base}, method = \"rrt\""));
    assert_has(&e, &["bad.toml:6", "parameter 'method' = \"rrt\": expected one of laplacian_rrt, potential_field"]);
    let e = load_error("rrt_planner", &format!("{base}, ik_tol = 0.02"));
    assert_has(&e, &["bad.toml:6", "parameter 'ik_tol' configures the IK veto, which needs 'ik_model'"]);
    let e = load_error("rrt_planner", "reference = \"r.csv\", hi = [1.0, 1.0]");
    assert_has(&e, &["bad.toml:6", "parameter 'lo' is required (lower corner of the sampling box"]);
}

#[test]
fn lte_planner_unknown_key_and_wrong_type() {
    let e = load_error("lte_planner", "reference = \"r.csv\", omeg = 1.0");
    assert_has(
        &e,
        &["bad.toml:6: unit 'u': unknown parameter 'omeg'; this kind accepts: continuity, method, omega, operator, reference, window"],
    );
    let e = load_error("lte_planner", "reference = \"r.csv\", continuity = \"yes\"");
    assert_has(&e, &["bad.toml:6: unit 'u': parameter 'continuity' must be a boolean, got a string"]);
    let e = load_error("lte_planner", "reference = \"r.csv\", omega = -1.0");
    assert_has(&e, &["bad.toml:6", "parameter 'omega' = -1: must be > 0, or 0 for the exact (eliminated) form"]);
    let e = load_error("lte_planner", "window = 3");
    assert_has(&e, &["bad.toml:6", "parameter 'reference' is required (reference trajectory: CSV"]);
}

/// A value of the documented type, for the required keys.
fn placeholder(d: &ParamDoc) -> ParamValue {
    match d.ty.as_str() {
        "file path" | "string" => ParamValue::Str("x".into()),
        "array of numbers" => ParamValue::Array(vec![ParamValue::Float(1.0)]),
        other => panic!("no placeholder for {other}"),
    }
}

#[test]
fn every_documented_default_is_a_value_of_its_key() {
    for kind in KINDS {
        let docs = docs(kind);
        let required: Vec<(String, ParamValue)> =
            docs.iter().filter(|d| d.default == ParamDefault::Required).map(|d| (d.key.to_string(), placeholder(d))).collect();
        let p = Params::new(required.into_iter().collect(), PathBuf::from("."));
        let keys: Vec<&str> = docs.iter().map(|d| d.key).collect();
        // the defaults deserialize (a bad one would fail every build that leaves its key out)
        let ok = match kind {
            "ik_controller" => p.typed::<mimic_units::ik_controller::IkControllerParams>().map(|_| ()),
            "pl_field_controller" => p.typed::<mimic_units::pl_field_controller::PlFieldParams>().map(|_| ()),
            "rrt_planner" => p.typed::<mimic_units::rrt_planner::RrtParams>().map(|_| ()),
            _ => p.typed::<mimic_units::lte_planner::LteParams>().map(|_| ()),
        };
        assert!(ok.is_ok(), "{kind}: {ok:?} ({keys:?})");
        assert!(docs.iter().all(|d| !d.doc.is_empty()), "{kind}: every key has a doc");
    }
}

/// The table after the `<!-- parameters of KIND: ... -->` marker of `page`.
fn docs_table(page: &str, kind: &str) -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs").join(page);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let marker = format!("<!-- parameters of {kind}:");
    let mut lines = text.lines().skip_while(|l| !l.starts_with(&marker));
    assert!(lines.next().is_some(), "docs/{page} has no '{marker} ... -->' line");
    lines.take_while(|l| l.starts_with('|')).map(|l| format!("{l}\n")).collect()
}

#[test]
fn docs_parameter_tables_are_the_structs() {
    for (page, kind) in
        [("control.md", "ik_controller"), ("control.md", "pl_field_controller"), ("planning.md", "rrt_planner"), ("lte.md", "lte_planner")]
    {
        let want = table(&docs(kind));
        assert_eq!(
            docs_table(page, kind),
            want,
            "docs/{page}: the parameter table of {kind} differs from its parameter struct; it should read\n{want}"
        );
    }
}
