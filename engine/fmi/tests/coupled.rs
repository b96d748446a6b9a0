//! FMUs coupled under every algorithm of the master give what the same system of built-in
//! units gives, byte for byte: `tests/fmus` has C FMUs of mimic's `msd_mass` and
//! `msd_coupled` that compute bit for bit what the built-in kinds compute. The variable-step
//! run rejects and retries steps through the FMUs' get/set state.

mod common;
use common::*;

/// A shipped scenario with its two msd units swapped for the FMUs of `version` (3 or 2).
fn with_fmus(scenario: &str, version: u8) -> String {
    let text = std::fs::read_to_string(repo().join("scenarios").join(scenario)).unwrap();
    text.replace("kind = \"msd_mass\"", &format!("kind = \"fmu\"\nfmu = \"{}\"", fmu(&format!("MsdMass{version}"))))
        .replace("kind = \"msd_coupled\"", &format!("kind = \"fmu\"\nfmu = \"{}\"", fmu(&format!("MsdCoupled{version}"))))
        .replace("[report]", "[unused_report]")
}

fn builtin(scenario: &str) -> String {
    std::fs::read_to_string(repo().join("scenarios").join(scenario)).unwrap().replace("[report]", "[unused_report]")
}

fn strip_report(text: &str) -> String {
    // the scenarios' report sections are not wanted here
    let mut out = String::new();
    let mut skip = false;
    for line in text.lines() {
        if line.starts_with('[') {
            skip = line.starts_with("[unused_report]");
        }
        if !skip {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

fn same_as_builtin(scenario: &str, algorithm: Option<&str>, csv: &str, version: u8) -> mimic_cosim::Summary {
    let set = |t: String| match algorithm {
        Some(a) => t.replace("algorithm = \"gauss-seidel\"", &format!("algorithm = \"{a}\"")),
        None => t,
    };
    let (fr, fcsv) = run(&strip_report(&set(with_fmus(scenario, version))), csv);
    let (br, bcsv) = run(&strip_report(&set(builtin(scenario))), csv);
    let fs = fr.unwrap_or_else(|e| panic!("FMU run: {e}"));
    let bs = br.unwrap_or_else(|e| panic!("built-in run: {e}"));
    assert!(fcsv.lines().count() > 10, "{csv} has rows");
    assert_eq!(fcsv, bcsv, "{scenario} ({algorithm:?}, FMI {version}): FMU and built-in CSVs differ");
    assert_eq!((fs.steps, fs.rejected_steps), (bs.steps, bs.rejected_steps));
    fs
}

#[test]
fn msd_split_gauss_seidel_fmi3_and_fmi2() {
    same_as_builtin("msd_split.toml", None, "msd.csv", 3);
    same_as_builtin("msd_split.toml", None, "msd.csv", 2);
}

#[test]
fn msd_split_jacobi() {
    same_as_builtin("msd_split.toml", Some("jacobi"), "msd.csv", 3);
}

#[test]
fn stiff_coupling_under_the_variable_step_algorithm_rolls_back_through_fmu_state() {
    for version in [3, 2] {
        let s = same_as_builtin("stiff_variable.toml", None, "stiff.csv", version);
        assert!(s.rejected_steps > 10, "steps were rejected and retried: {s}");
        assert!(s.steps > 1000, "{s}");
    }
}

#[test]
fn state_save_restore_and_serialize_round_trips_are_bit_identical() {
    use mimic_cosim::{Duration, InitConfig, Time, Unit, ValueRef};
    for version in [3, 2] {
        let fmu = mimic_fmi::Fmu::open(std::path::Path::new(&fmu(&format!("VanDerPol{version}")))).unwrap();
        let mut u: Box<dyn Unit> = fmu.instantiate("vdp", Vec::new(), false);
        u.enter_initialization(&InitConfig::at(Time(0))).unwrap();
        u.exit_initialization().unwrap();
        let x = [ValueRef(0), ValueRef(1)];
        let read = |u: &mut Box<dyn Unit>| {
            let mut v = [0.0; 2];
            u.get_f64(&x, &mut v).unwrap();
            v
        };
        let h = Duration(10_000_000);
        for i in 0..10 {
            u.do_step(Time(i * h.0), h).unwrap();
        }
        u.save_state(3).unwrap();
        let bytes = u.serialize_state(3).unwrap();
        let at = Time(10 * h.0);
        let mut first = Vec::new();
        for i in 0..20 {
            u.do_step(Time(at.0 + i * h.0), h).unwrap();
            first.push(read(&mut u));
        }
        for (slot, how) in [(3usize, "restore"), (7, "deserialize")] {
            if how == "deserialize" {
                u.deserialize_state(slot, &bytes).unwrap();
            }
            u.restore_state(slot).unwrap();
            for (i, want) in first.iter().enumerate() {
                u.do_step(Time(at.0 + i as u64 * h.0), h).unwrap();
                assert_eq!(read(&mut u).map(f64::to_bits), want.map(f64::to_bits), "FMI {version}, {how}, step {i}");
            }
        }
        let e = u.restore_state(9).unwrap_err().to_string();
        assert!(e.contains("no state saved in slot 9"), "{e}");
        let last = read(&mut u);
        u.terminate().unwrap();
        // FMI allows the getters after terminate: the final values, unchanged
        assert_eq!(read(&mut u).map(f64::to_bits), last.map(f64::to_bits), "FMI {version}: get after terminate");
        let e = u.do_step(Time(0), h).unwrap_err().to_string();
        assert!(e.contains("terminated"), "FMI {version}: {e}");
    }
}

#[test]
fn an_early_return_in_a_system_rolls_every_unit_back_to_the_impact() {
    let text = format!(
        r#"[system]
name = "ball"
stop = 2.0
step = "10ms"
algorithm = "gauss-seidel"

[[units]]
name = "ball"
kind = "fmu"
fmu = "{}"

[[units]]
name = "follow"
kind = "fmu"
fmu = "{}"

[[connections]]
from = "ball.h"
to = "follow.u"

[[recorders]]
file = "ball.csv"
variables = ["ball.h", "follow.y"]
"#,
        fmu("BouncingBall3"),
        fmu("Gain3")
    );
    let (r, csv) = run(&text, "ball.csv");
    let s = r.unwrap();
    assert!(s.early_returns >= 3 && s.rejected_steps >= 3, "{s}");
    let t = column(&csv, "time [s]");
    let h = column(&csv, "ball.h");
    let y = column(&csv, "follow.y");
    let impacts: Vec<usize> = (0..t.len()).filter(|&i| ((t[i] * 100.0) - (t[i] * 100.0).round()).abs() > 1e-6).collect();
    assert!(impacts.len() >= 3, "rows at the impact times");
    for &i in &impacts {
        // every unit is rolled back and stepped again to the impact time, which mimic
        // holds to the nanosecond: the ball is within |v| * 0.5 ns of the ground
        assert!(h[i].abs() < 1e-8, "the ball is on the ground at an early return: h = {}", h[i]);
    }
    for i in 0..t.len() {
        assert_eq!(y[i], 2.0 * h[i] + 0.5, "Gauss-Seidel: the follower sees the ball at the same time (row {i})");
    }
}

#[test]
fn multi_rate_fmus_equal_the_built_in_units() {
    // the coupled mass steps every 5 ms, the base step is 1 ms (Jacobi, multi-rate)
    let multi = |t: String| {
        t.replace("algorithm = \"gauss-seidel\"", "algorithm = \"jacobi\"").replacen(
            "name = \"coupled\"",
            "name = \"coupled\"\nstep = \"5ms\"",
            1,
        )
    };
    let text = strip_report(&multi(with_fmus("msd_split.toml", 3)));
    assert!(text.contains("step = \"5ms\""), "the coupled unit has its own step");
    let (fr, fcsv) = run(&text, "msd.csv");
    let (br, bcsv) = run(&strip_report(&multi(builtin("msd_split.toml"))), "msd.csv");
    fr.unwrap();
    br.unwrap();
    assert!(fcsv.lines().count() > 100);
    assert_eq!(fcsv, bcsv, "multi-rate: FMU and built-in CSVs differ");
}

#[test]
fn events_on_fmu_inputs_equal_events_on_built_in_inputs() {
    let system = |kind: &str| {
        format!(
            r#"[system]
name = "kick"
stop = 2.0
step = "1ms"

[[units]]
name = "mass"
{kind}
parameters = {{ m = 1.5, k = 8.0, c = 0.2, x0 = 0.0 }}

[[events]]
time = 0.3
set = "mass.F"
value = 2.0

[[events]]
time = 1.1
set = "mass.F"
value = -0.5

[[recorders]]
file = "kick.csv"
variables = ["mass.*"]
"#
        )
    };
    let (fr, fcsv) = run(&system(&format!("kind = \"fmu\"\nfmu = \"{}\"", fmu("MsdMass3"))), "kick.csv");
    let (br, bcsv) = run(&system("kind = \"msd_mass\""), "kick.csv");
    fr.unwrap();
    br.unwrap();
    let x = column(&fcsv, "mass.x [m]");
    assert!(x[299] == 0.0 && x[600] > 0.01, "the kick at 0.3 s moves the mass: {} {}", x[299], x[600]);
    assert_eq!(fcsv, bcsv, "events: FMU and built-in CSVs differ");
}
