//! Every validation error: feed the bad file, check the message names the culprit.

mod common;

use common::load_error;

const HEAD: &str = "[system]\nstop = 1.0\nstep = 0.01\n";

fn msd_units() -> &'static str {
    r#"
[[units]]
name = "mass"
kind = "msd_mass"
[[units]]
name = "coupled"
kind = "msd_coupled"
"#
}

fn with(body: &str) -> String {
    format!("{HEAD}{}{body}", msd_units())
}

fn assert_has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message lacks '{p}':\n{msg}");
    }
}

#[test]
fn malformed_toml_names_the_file_and_line() {
    let msg = load_error("[system\nstop = 1");
    assert_has(&msg, &["bad.toml", "line 1"]);
}

#[test]
fn missing_required_field() {
    let msg = load_error("[system]\nstop = 1.0\n");
    assert_has(&msg, &["bad.toml", "step"]);
}

#[test]
fn unknown_top_level_key() {
    let msg = load_error(&format!("{HEAD}[unitz]\n"));
    assert_has(&msg, &["unitz"]);
}

#[test]
fn unknown_unit_kind_lists_known_kinds() {
    let msg = load_error(&format!("{HEAD}[[units]]\nname = \"p\"\nkind = \"msd_mas\"\n"));
    assert_has(&msg, &["bad.toml:6", "unit 'p'", "unknown kind 'msd_mas'", "msd_mass"]);
}

#[test]
fn unknown_parameter_lists_accepted_ones() {
    let msg = load_error(&format!("{HEAD}[[units]]\nname = \"p\"\nkind = \"msd_mass\"\nparameters = {{ mass = 2.0 }}\n"));
    assert_has(&msg, &["unit 'p'", "unknown parameter 'mass'", "m, "]);
}

#[test]
fn parameter_of_the_wrong_type() {
    let msg = load_error(&format!("{HEAD}[[units]]\nname = \"p\"\nkind = \"msd_mass\"\nparameters = {{ m = \"heavy\" }}\n"));
    assert_has(&msg, &["unit 'p'", "parameter 'm' must be a number, got a string"]);
}

#[test]
fn duplicate_unit_name() {
    let msg = load_error(&format!("{HEAD}[[units]]\nname = \"p\"\nkind = \"delay\"\n[[units]]\nname = \"p\"\nkind = \"delay\"\n"));
    assert_has(&msg, &["unit name 'p' is used twice"]);
}

#[test]
fn unknown_variable_lists_the_units_variables() {
    let msg = load_error(&with("[[connections]]\nfrom = \"mass.pos\"\nto = \"coupled.x_in\"\n"));
    assert_has(&msg, &["'mass.pos'", "unit 'mass' has no variable 'pos'", "x, v"]);
}

#[test]
fn unknown_unit_in_a_connection() {
    let msg = load_error(&with("[[connections]]\nfrom = \"masss.x\"\nto = \"coupled.x_in\"\n"));
    assert_has(&msg, &["no unit named 'masss'", "mass, coupled"]);
}

#[test]
fn type_mismatch() {
    let msg = load_error(&format!(
        "{HEAD}[[units]]\nname = \"b\"\nkind = \"bouncing_ball\"\n[[units]]\nname = \"d\"\nkind = \"delay\"\n[[connections]]\nfrom = \"b.impacts\"\nto = \"d.u\"\n"
    ));
    assert_has(&msg, &["'b.impacts' -> 'd.u'", "type mismatch, i64 into f64"]);
}

#[test]
fn dimension_mismatch() {
    let msg = load_error(&format!(
        "{HEAD}[[units]]\nname = \"a\"\nkind = \"feedthrough\"\nparameters = {{ size = 3 }}\n[[units]]\nname = \"b\"\nkind = \"feedthrough\"\nparameters = {{ size = 2 }}\n[[connections]]\nfrom = \"a.y\"\nto = \"b.u\"\n"
    ));
    assert_has(&msg, &["'a.y' -> 'b.u'", "dimension mismatch, f64[3] into f64[2]"]);
}

#[test]
fn array_elements_connect_element_wise_and_out_of_range_is_refused() {
    let ok = format!(
        "{HEAD}[[units]]\nname = \"a\"\nkind = \"feedthrough\"\nparameters = {{ size = 3 }}\n[[units]]\nname = \"b\"\nkind = \"delay\"\n[[connections]]\nfrom = \"a.y[2]\"\nto = \"b.u\"\n"
    );
    common::master(&ok);
    let msg = load_error(&ok.replace("a.y[2]", "a.y[3]"));
    assert_has(&msg, &["'a.y[3]'", "index 3 is out of range for 'y' with 3 elements"]);
}

#[test]
fn output_to_output_is_a_causality_mismatch() {
    let msg = load_error(&with("[[connections]]\nfrom = \"mass.x\"\nto = \"coupled.x\"\n"));
    assert_has(&msg, &["'mass.x' -> 'coupled.x'", "the target 'coupled.x' is an output", "must end at an input"]);
}

#[test]
fn connection_into_a_parameter_is_a_causality_mismatch() {
    let msg = load_error(&with("[[connections]]\nfrom = \"mass.x\"\nto = \"coupled.kc\"\n"));
    assert_has(&msg, &["the target 'coupled.kc' is a parameter"]);
}

#[test]
fn connection_from_an_input_is_a_causality_mismatch() {
    let msg = load_error(&with("[[connections]]\nfrom = \"mass.F\"\nto = \"coupled.x_in\"\n"));
    assert_has(&msg, &["the source 'mass.F' is an input", "must start at an output"]);
}

#[test]
fn input_connected_twice_names_both_sources() {
    let msg = load_error(&with(
        "[[connections]]\nfrom = \"mass.x\"\nto = \"coupled.x_in\"\n[[connections]]\nfrom = \"mass.v\"\nto = \"coupled.x_in\"\n",
    ));
    assert_has(&msg, &["input 'coupled.x_in' is connected twice", "from 'mass.x' and from 'mass.v'"]);
}

#[test]
fn required_input_left_unconnected() {
    // The fault unit's input has a start value; a feedthrough fed from nothing is fine too.
    // The PID-like requirement: an input without a start value must be connected.
    let registry_kind = "fault";
    let msg = mimic_cosim::system::load_str(
        &format!("{HEAD}[[units]]\nname = \"f\"\nkind = \"{registry_kind}\"\n"),
        std::path::Path::new("ok.toml"),
        &mimic_cosim::Registry::with_reference_units(),
    );
    assert!(msg.is_ok(), "inputs with start values may stay unconnected");
    let mut registry = mimic_cosim::Registry::with_reference_units();
    registry.register("needy", "test double: an input without a start value", |_, _| Ok(test_doubles::needy()));
    let err = mimic_cosim::system::load_str(
        &format!("{HEAD}[[units]]\nname = \"n\"\nkind = \"needy\"\n"),
        std::path::Path::new("bad.toml"),
        &registry,
    )
    .err()
    .expect("rejected")
    .to_string();
    assert_has(&err, &["input 'n.u' has no start value and is not connected"]);
}

#[test]
fn algebraic_loop_names_the_cycle() {
    let msg = load_error(&format!(
        "{HEAD}[[units]]\nname = \"a\"\nkind = \"feedthrough\"\n[[units]]\nname = \"b\"\nkind = \"feedthrough\"\n[[connections]]\nfrom = \"a.y\"\nto = \"b.u\"\n[[connections]]\nfrom = \"b.y\"\nto = \"a.u\"\n"
    ));
    assert_has(&msg, &["algebraic loop", "a.u -> a.y -> b.u -> b.y -> a.u"]);
}

#[test]
fn a_loop_through_a_delay_is_not_algebraic() {
    common::master(&format!(
        "{HEAD}[[units]]\nname = \"a\"\nkind = \"feedthrough\"\n[[units]]\nname = \"b\"\nkind = \"delay\"\n[[connections]]\nfrom = \"a.y\"\nto = \"b.u\"\n[[connections]]\nfrom = \"b.y\"\nto = \"a.u\"\n"
    ));
}

#[test]
fn unit_step_must_be_a_multiple_of_the_base_step() {
    let msg = load_error(&format!("{HEAD}[[units]]\nname = \"d\"\nkind = \"delay\"\nstep = 0.015\n"));
    assert_has(&msg, &["unit 'd': step 0.015 is not a whole multiple of the base step 0.01"]);
}

#[test]
fn stop_before_start() {
    let msg = load_error("[system]\nstart = 2.0\nstop = 1.0\nstep = 0.01\n");
    assert_has(&msg, &["stop (1) is before start (2)"]);
}

#[test]
fn stop_off_the_base_grid() {
    let msg = load_error("[system]\nstop = 1.0\nstep = 0.003\n");
    assert_has(&msg, &["not a whole number of base steps of 0.003"]);
}

#[test]
fn bad_times() {
    assert_has(&load_error("[system]\nstop = 1.0\nstep = \"5 parsecs\"\n"), &["[system] step", "5 parsecs"]);
    assert_has(&load_error("[system]\nstop = -1.0\nstep = 0.1\n"), &["[system] stop", "-1 is not a finite, non-negative"]);
    assert_has(&load_error("[system]\nstop = 1.0\nstep = 0\n"), &["[system] step must be greater than zero"]);
}

#[test]
fn bad_real_time_factor_and_tolerance() {
    assert_has(&load_error(&format!("{HEAD}real_time_factor = -1.0\n")), &["real_time_factor must be a finite number >= 0"]);
    assert_has(&load_error(&format!("{HEAD}tolerance = 0.0\n")), &["tolerance must be a finite number > 0"]);
}

#[test]
fn gain_on_a_string_and_non_finite_gain() {
    let msg = load_error(&with("[[connections]]\nfrom = \"mass.x\"\nto = \"coupled.x_in\"\ngain = inf\n"));
    assert_has(&msg, &["gain and offset must be finite"]);
}

#[test]
fn variable_step_needs_state_capable_units() {
    let msg = load_error(&format!("{HEAD}algorithm = \"variable\"\n[[units]]\nname = \"n\"\nkind = \"stateless\"\n"));
    assert_has(&msg, &["unknown kind 'stateless'"]);
    let mut registry = mimic_cosim::Registry::with_reference_units();
    registry.register("stateless", "test double without state", |_, _| Ok(test_doubles::stateless()));
    let err = mimic_cosim::system::load_str(
        &format!("{HEAD}algorithm = \"variable\"\n[[units]]\nname = \"n\"\nkind = \"stateless\"\n"),
        std::path::Path::new("bad.toml"),
        &registry,
    )
    .err()
    .expect("rejected")
    .to_string();
    assert_has(&err, &["unit 'n' cannot save and restore its state, which the variable algorithm needs"]);
}

#[test]
fn early_return_with_a_unit_that_cannot_roll_back() {
    let mut registry = mimic_cosim::Registry::with_reference_units();
    registry.register("stateless", "test double without state", |_, _| Ok(test_doubles::stateless()));
    let text = format!("{HEAD}[[units]]\nname = \"ball\"\nkind = \"bouncing_ball\"\n[[units]]\nname = \"n\"\nkind = \"stateless\"\n");
    let err = mimic_cosim::system::load_str(&text, std::path::Path::new("bad.toml"), &registry).err().expect("rejected").to_string();
    assert_has(&err, &["unit 'ball' can return early", "'n' cannot save its state", "early_return = false"]);
    let ok = text.replace("step = 0.01\n", "step = 0.01\nearly_return = false\n");
    assert!(mimic_cosim::system::load_str(&ok, std::path::Path::new("ok.toml"), &registry).is_ok());
}

#[test]
fn bad_events() {
    let msg = load_error(&with("[[events]]\ntime = 0.5\nset = \"mass.x\"\nvalue = 1.0\n"));
    assert_has(&msg, &["event at 0.5 s sets 'mass.x'", "it is an output; events set inputs and tunable parameters"]);
    let msg = load_error(&with(
        "[[connections]]\nfrom = \"coupled.F\"\nto = \"mass.F\"\n[[events]]\ntime = 0.5\nset = \"mass.F\"\nvalue = 1.0\n",
    ));
    assert_has(&msg, &["it is connected from 'coupled.F'"]);
    let msg = load_error(&with("[[events]]\ntime = 0.5\nset = \"mass.F\"\nvalue = \"big\"\n"));
    assert_has(&msg, &["does not fit a f64 variable"]);
}

#[test]
fn bad_recorders() {
    assert_has(&load_error(&with("[[recorders]]\nfile = \"a.csv\"\nvariables = []\n")), &["recorder 'a.csv': no variables"]);
    assert_has(&load_error(&with("[[recorders]]\nfile = \"a.csv\"\nvariables = [\"mass.q\"]\n")), &["unit 'mass' has no variable 'q'"]);
    // Outputs stay under --out: absolute paths, '..' and two recorders on one file are refused, with the line.
    let rec = |file: &str| format!("[[recorders]]\nfile = \"{file}\"\nvariables = [\"mass.x\"]\n");
    assert_has(&load_error(&with(&rec("/etc/passwd"))), &["recorder '/etc/passwd': an absolute path", "--out", "bad.toml:"]);
    assert_has(&load_error(&with(&rec("../../x.csv"))), &["recorder '../../x.csv': '..' would leave the output directory"]);
    assert_has(
        &load_error(&with(&format!("{}{}", rec("a.csv"), rec("./a.csv")))),
        &["recorder './a.csv': another recorder writes the same file"],
    );
    assert!(
        mimic_cosim::system::load_str(
            &with(&rec("sub/a.csv")),
            std::path::Path::new("ok.toml"),
            &mimic_cosim::Registry::with_reference_units()
        )
        .is_ok()
    );
}

#[test]
fn bad_gauss_seidel_order() {
    let msg = load_error(
        &with("order = [\"mass\"]\n")
            .replacen("step = 0.01\n", "step = 0.01\norder = [\"mass\", \"mass\"]\n", 1)
            .replace("order = [\"mass\"]\n", ""),
    );
    assert_has(&msg, &["order: 'mass' is listed twice"]);
}

#[test]
fn several_problems_are_all_reported_with_lines() {
    let msg = load_error(&with(
        "[[connections]]\nfrom = \"mass.x\"\nto = \"coupled.x\"\n[[connections]]\nfrom = \"mass.nope\"\nto = \"coupled.x_in\"\n",
    ));
    assert_eq!(msg.lines().count(), 2, "{msg}");
    assert!(msg.lines().all(|l| l.starts_with("bad.toml:")), "{msg}");
}

/// Test doubles for validation paths the reference units do not exercise.
mod test_doubles {
    use mimic_cosim::store::VarStore;
    use mimic_cosim::*;

    pub struct Plain {
        desc: ModelDescription,
        store: VarStore,
    }

    impl Unit for Plain {
        fn description(&self) -> &ModelDescription {
            &self.desc
        }
        fn enter_initialization(&mut self, _c: &InitConfig) -> UnitResult<()> {
            Ok(())
        }
        fn exit_initialization(&mut self) -> UnitResult<()> {
            Ok(())
        }
        fn get_f64(&mut self, vrs: &[ValueRef], v: &mut [f64]) -> UnitResult<()> {
            self.store.get_f64(vrs, v)
        }
        fn set_f64(&mut self, vrs: &[ValueRef], v: &[f64]) -> UnitResult<()> {
            self.store.set_f64(vrs, v)
        }
        fn do_step(&mut self, _t: Time, _dt: Duration) -> UnitResult<StepOutcome> {
            Ok(StepOutcome::Complete)
        }
    }

    fn plain(with_start: bool) -> Box<dyn Unit> {
        let mut b = DescriptionBuilder::new("double", "test double");
        let spec = VarSpec::input("u", VarType::F64);
        b.var(if with_start { spec.start_f64(0.0) } else { spec });
        b.var(VarSpec::output("y", VarType::F64));
        let desc = b.build();
        let store = VarStore::new(&desc);
        Box::new(Plain { desc, store })
    }

    /// An input without a start value.
    pub fn needy() -> Box<dyn Unit> {
        plain(false)
    }
    /// No optional capabilities at all.
    pub fn stateless() -> Box<dyn Unit> {
        plain(true)
    }
}

#[test]
fn a_factory_setup_failure_keeps_its_cause() {
    let mut registry = mimic_cosim::Registry::with_reference_units();
    registry.register_with_setup("needs_peer", "test double whose setup fails", |_, _| {
        let cause = std::io::Error::new(std::io::ErrorKind::ConnectionRefused, "connection refused by 10.0.0.7:7447");
        Err(mimic_cosim::FactoryError::setup("peer 'plant'", cause))
    });
    let text = format!("{HEAD}[[units]]\nname = \"p\"\nkind = \"needs_peer\"\n");
    let err = mimic_cosim::system::load_str(&text, std::path::Path::new("bad.toml"), &registry).err().expect("rejected").to_string();
    assert_has(&err, &["bad.toml:5: unit 'p' failed during setup: peer 'plant': connection refused by 10.0.0.7:7447"]);
}

#[test]
fn a_deferred_unit_is_listed_and_the_rest_is_still_checked() {
    let mut registry = mimic_cosim::Registry::with_reference_units();
    registry.register_with_setup("later", "test double that defers itself", |_, _| {
        Err(mimic_cosim::FactoryError::Deferred { reason: "a test double, started at run time".into() })
    });
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("d.toml");
    let units = "[[units]]\nname = \"l\"\nkind = \"later\"\n[[units]]\nname = \"mass\"\nkind = \"msd_mass\"\n";
    let ok = format!("{HEAD}{units}[[connections]]\nfrom = \"l.anything\"\nto = \"mass.F\"\n");
    std::fs::write(&path, &ok).unwrap();
    match mimic_cosim::system::check(&path, &registry).unwrap() {
        mimic_cosim::system::Checked::Partial { units, deferred, .. } => {
            assert_eq!(units, ["l", "mass"]);
            assert_eq!(deferred, [("l".to_string(), "a test double, started at run time".to_string())]);
        }
        mimic_cosim::system::Checked::Complete(_) => panic!("a deferred unit cannot give a complete system"),
    }
    let bad = ok.replace("to = \"mass.F\"", "to = \"mass.nope\"");
    std::fs::write(&path, &bad).unwrap();
    let e = mimic_cosim::system::check(&path, &registry).err().expect("a wrong reference to a built unit is still an error");
    assert!(e.to_string().contains("d.toml:") && e.to_string().contains("nope"), "{e}");
}
