//! Broken FMUs and broken uses of FMUs: each one is a clear message naming the culprit,
//! and a failure mid-run keeps every row recorded before it.

mod common;
use common::*;

fn one(fmu: &str, params: &str, algorithm: &str) -> String {
    format!(
        r#"[system]
name = "bad"
stop = 1.0
step = "10ms"
algorithm = "{algorithm}"

[[units]]
name = "plant"
kind = "fmu"
fmu = "{fmu}"
parameters = {{ {params} }}

[[recorders]]
file = "plant.csv"
variables = ["plant.*"]
"#
    )
}

fn load_error(text: &str) -> String {
    let (_dir, path) = system_file(text);
    match load(&path) {
        Ok(_) => panic!("the system loaded"),
        Err(e) => e,
    }
}

#[test]
fn corrupt_archive() {
    let e = load_error(&one(&fmu("corrupt"), "", "jacobi"));
    assert!(e.contains("corrupt.fmu") && e.contains("not a valid FMU/SSP archive"), "{e}");
    assert!(e.contains("plant"), "names the unit: {e}");
}

#[test]
fn missing_model_description() {
    let e = load_error(&one(&fmu("no_model_description"), "", "jacobi"));
    assert!(e.contains("no_model_description.fmu: the archive has no 'modelDescription.xml'"), "{e}");
}

#[test]
fn no_linux_binary() {
    let e = load_error(&one(&fmu("no_linux_binary"), "", "jacobi"));
    assert!(e.contains("no Linux x86_64 binary") && e.contains("binaries/x86_64-linux/Dahlquist3.so"), "{e}");
    assert!(e.contains("x86_64-windows"), "lists what the archive has: {e}");
}

#[test]
fn missing_function() {
    let e = load_error(&one(&fmu("missing_function"), "", "jacobi"));
    assert!(e.contains("does not export 'fmi3DoStep'"), "{e}");
}

#[test]
fn model_exchange_only() {
    let e = load_error(&one(&fmu("model_exchange_only"), "", "jacobi"));
    assert!(e.contains("no Co-Simulation interface") && e.contains("ModelExchange"), "{e}");
}

#[test]
fn unknown_variable_name_lists_the_settable_ones() {
    let e = load_error(&one(&fmu("Dahlquist3"), "kk = 2.0", "jacobi"));
    assert!(e.contains("unknown parameter 'kk'") && e.contains("k, x0"), "{e}");
}

#[test]
fn wrong_type_and_wrong_size_and_calculated_variable() {
    let e = load_error(&one(&fmu("Dahlquist3"), "k = \"fast\"", "jacobi"));
    assert!(e.contains("'k' must be a number, got a string"), "{e}");
    let e = load_error(&one(&fmu("Dahlquist3"), "k = [1.0, 2.0]", "jacobi"));
    assert!(e.contains("'k' has 1 element(s), the value gives 2"), "{e}");
    let e = load_error(&one(&fmu("Dahlquist3"), "x = 2.0", "jacobi"));
    assert!(e.contains("'x' is a continuous output variable") && e.contains("initial is exact or approx"), "{e}");
    let e = load_error(&one(&fmu("Feedthrough3"), "Int8_in = 200", "jacobi"));
    assert!(e.contains("200 is outside the range of Int8"), "{e}");
}

#[test]
fn missing_fmu_key_and_missing_file() {
    let text = one("x", "", "jacobi").replace("fmu = \"x\"\n", "");
    let e = load_error(&text);
    assert!(e.contains("'fmu' is required"), "{e}");
    let e = load_error(&one("/nonexistent/plant.fmu", "", "jacobi"));
    assert!(e.contains("/nonexistent/plant.fmu") && e.contains("No such file"), "{e}");
}

#[test]
fn an_fmu_that_cannot_save_state_is_refused_for_rollback_at_validation() {
    let e = load_error(&one(&fmu("Stateless3"), "", "variable"));
    assert!(e.contains("'plant'") && e.contains("save and restore its state"), "{e}");
    let e = load_error(&one(&fmu("Stateless2"), "", "variable"));
    assert!(e.contains("'plant'") && e.contains("save and restore its state"), "{e}");
}

#[test]
fn an_error_mid_run_keeps_the_rows_and_shows_the_fmus_message() {
    let (r, csv) = run(&one(&fmu("Failer3"), "t_fail = 0.5", "jacobi"), "plant.csv");
    let e = r.unwrap_err();
    assert!(e.contains("unit 'plant' failed in do_step"), "{e}");
    assert!(e.contains("fmi3DoStep returned Error") && e.contains("Failer3: simulated failure"), "the FMU's own words: {e}");
    let t = column(&csv, "time [s]");
    assert_eq!(t.len(), 50, "rows 0 .. 0.49 s are on disk");
    assert!((t[49] - 0.49).abs() < 1e-12);
}

#[test]
fn fatal_mid_run_ends_the_run_and_no_call_reaches_the_instance_again() {
    let (r, csv) = run(&one(&fmu("Failer3"), "t_fail = 0.2, fatal = true", "jacobi"), "plant.csv");
    let e = r.unwrap_err();
    assert!(e.contains("fatal: fmi3DoStep returned Fatal") && e.contains("Failer3: simulated failure"), "{e}");
    assert_eq!(column(&csv, "time [s]").len(), 20);
    // Terminate and free are not called after Fatal (the instance is left alone): the
    // test process survives the master's terminate and drop, which is what it can see.
}

/// A copy of `name`.fmu whose modelDescription.xml has `from` replaced by `to`.
fn patched(name: &str, from: &str, to: &str, dir: &std::path::Path) -> String {
    use std::io::{Read, Write};
    let src = std::fs::File::open(fmu(name)).unwrap();
    let mut zin = zip::ZipArchive::new(src).unwrap();
    let out_path = dir.join(format!("{name}_patched.fmu"));
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&out_path).unwrap());
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).unwrap();
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).unwrap();
        if e.name() == "modelDescription.xml" {
            let text = String::from_utf8(bytes).unwrap();
            assert!(text.contains(from), "{from} in {name}'s description");
            bytes = text.replace(from, to).into_bytes();
        }
        let opts = zip::write::SimpleFileOptions::default().unix_permissions(e.unix_mode().unwrap_or(0o644));
        zout.start_file(e.name(), opts).unwrap();
        zout.write_all(&bytes).unwrap();
    }
    zout.finish().unwrap();
    out_path.display().to_string()
}

#[test]
fn an_fmu_that_cannot_vary_its_step_is_refused_beside_one_that_returns_early() {
    let dir = tempfile::tempdir().unwrap();
    let fixed =
        patched("Gain3", "canHandleVariableCommunicationStepSize=\"true\"", "canHandleVariableCommunicationStepSize=\"false\"", dir.path());
    let text = format!(
        r#"[system]
name = "mixed"
stop = 1.0
step = "10ms"

[[units]]
name = "ball"
kind = "fmu"
fmu = "{}"

[[units]]
name = "gain"
kind = "fmu"
fmu = "{fixed}"

[[connections]]
from = "ball.h"
to = "gain.u"
"#,
        fmu("BouncingBall3")
    );
    let e = load_error(&text);
    assert!(e.contains("'gain' cannot vary its communication step size"), "{e}");
    // without early return the same system is fine
    let (_d, path) = system_file(&text.replace("step = \"10ms\"", "step = \"10ms\"\nearly_return = false"));
    load(&path).unwrap();
}
