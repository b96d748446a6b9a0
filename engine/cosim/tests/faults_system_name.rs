//! `[system] name` names the default output directory (`out/<name>`), so it must stay a
//! plain file name: empty names, `.` and `..`, absolute paths and names with a separator
//! are refused when the system is loaded, with the line, like recorder files.

mod common;

use common::load_error;

/// A valid system with `[system] name = <name>` (as TOML text, quoted by the caller).
fn system_named(name: &str) -> String {
    format!(
        "[system]\nstop = 1.0\nstep = 0.1\nname = {name}\n\n[[units]]\nname = \"mass\"\nkind = \"msd_mass\"\n\n[[units]]\nname = \"coupled\"\nkind = \"msd_coupled\"\n\n\
         [[connections]]\nfrom = \"mass.x\"\nto = \"coupled.x_in\"\n[[connections]]\nfrom = \"mass.v\"\nto = \"coupled.v_in\"\n\
         [[connections]]\nfrom = \"coupled.F\"\nto = \"mass.F\"\n"
    )
}

/// Asserts that `name` is refused on line 4 (where `system_named` writes it) with `reason`.
fn assert_refused(name: &str, reason: &str) {
    let err = load_error(&system_named(name));
    let shown = name.trim_matches('"').replace("\\\\", "\\");
    let want = format!("bad.toml:4: [system] name '{shown}': {reason}");
    assert!(err.contains(&want), "expected {want:?} in:\n{err}");
    assert!(err.contains("default output directory out/<name>"), "{err}");
}

#[test]
fn names_that_are_paths_are_refused_with_the_line() {
    assert_refused("\"\"", "the name is empty");
    assert_refused("\"/etc\"", "an absolute path");
    assert_refused("\"/tmp/run\"", "an absolute path");
    assert_refused("\"..\"", "'.' and '..' are not names");
    assert_refused("\".\"", "'.' and '..' are not names");
    assert_refused("\"../elsewhere\"", "a path, not a plain name");
    assert_refused("\"runs/today\"", "a path, not a plain name");
    assert_refused("\"a\\\\b\"", "a path, not a plain name");
}

#[test]
fn plain_names_load() {
    for name in ["\"msd\"", "\"msd-split_2.v1\"", "\"..hidden\"", "\"a..b\""] {
        let m = common::master(&system_named(name));
        assert_eq!(format!("\"{}\"", m.name()), name);
    }
}

#[test]
fn the_default_name_is_fine() {
    let text = system_named("\"x\"").replace("name = \"x\"\n", "");
    assert_eq!(common::master(&text).name(), "system");
}
