//! The typed parameters of `bin_litter_planner` through the system-file loader: an unknown
//! key, a wrong type, a bad choice, a range and a wrong-sized position give errors that name
//! the key, with the unit's line; every documented default is a value of its key; the table
//! in docs/scenarios/bin_the_litter.md is the struct's.

use mimic_bin_the_litter::BinLitterParams;
use mimic_cosim::params::typed::table;
use mimic_cosim::{ParamDocs, ParamValue, Params, Registry, system};
use std::path::{Path, PathBuf};

fn registry() -> Registry {
    let mut r = Registry::with_reference_units();
    mimic_bin_the_litter::register(&mut r);
    r
}

/// The load error of a system with one `bin_litter_planner` (its `name` on line 6).
fn load_error(params: &str) -> String {
    let text = format!(
        "[system]\nstop = 1.0\nstep = 0.01\n\n[[units]]\nname = \"u\"\nkind = \"bin_litter_planner\"\nparameters = {{ {params} }}\n"
    );
    match system::load_str(&text, Path::new("bad.toml"), &registry()) {
        Ok(_) => panic!("bin_litter_planner should refuse {params}"),
        Err(e) => e.to_string(),
    }
}

fn assert_has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message lacks '{p}':\n{msg}");
    }
}

#[test]
fn bad_parameters_name_the_key_with_the_line() {
    assert_has(&load_error("demo = \"d.csv\", gama = 3.0"), &["bad.toml:6", "unknown parameter 'gama'; this kind accepts:", "gamma"]);
    assert_has(&load_error("demo = \"d.csv\", gamma = \"big\""), &["bad.toml:6", "parameter 'gamma'"]);
    assert_has(&load_error("demo = \"d.csv\", mode = \"dance\""), &["bad.toml:6", "parameter 'mode'", "adaptation", "imitation"]);
    assert_has(&load_error("demo = \"d.csv\", time_scale = 0.0"), &["bad.toml:6", "parameter 'time_scale' = 0: must be > 0"]);
    assert_has(&load_error("demo = \"d.csv\", delay = -1.0"), &["bad.toml:6", "parameter 'delay' = -1: must be >= 0"]);
    assert_has(&load_error("demo = \"d.csv\", book_half = [0.1, 0.1]"), &["bad.toml:6", "parameter 'book_half'", "expected 3 numbers"]);
    assert_has(&load_error("mode = \"imitation\""), &["bad.toml:6", "parameter 'demo' is required"]);
}

#[test]
fn every_documented_default_is_a_value_of_its_key() {
    let p = Params::new([("demo".to_string(), ParamValue::Str("d.csv".into()))].into_iter().collect(), PathBuf::from("."));
    let cfg: BinLitterParams = p.typed().expect("the defaults deserialize");
    cfg.validate().expect("and pass validation");
    assert!(BinLitterParams::param_docs().iter().all(|d| !d.doc.is_empty()), "every key has a doc");
}

#[test]
fn the_docs_table_is_the_struct() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenarios/bin_the_litter.md");
    let text = std::fs::read_to_string(&path).expect("the scenario page");
    let marker = "<!-- parameters of bin_litter_planner:";
    let mut lines = text.lines().skip_while(|l| !l.starts_with(marker));
    assert!(lines.next().is_some(), "{} has no '{marker} ... -->' line", path.display());
    let got: String = lines.take_while(|l| l.starts_with('|')).map(|l| format!("{l}\n")).collect();
    let want = table(&BinLitterParams::param_docs());
    assert_eq!(got, want, "the parameter table of bin_litter_planner differs from its struct; it should read\n{want}");
}
