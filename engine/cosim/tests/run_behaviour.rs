//! Run-time behaviour: failures keep recorded rows, NaN outputs and discards are named,
//! multi-rate steps, timed events, variable step with rollback.

mod common;

use mimic_cosim::RunError;

const FAULT_SYSTEM: &str = r#"
[system]
name = "faulty"
stop = 1.0
step = 0.01
[[units]]
name = "src"
kind = "signal"
parameters = { shape = "ramp" }
[[units]]
name = "flaky"
kind = "fault"
parameters = { fail_at = 0.5, mode = "MODE" }
[[connections]]
from = "src.y"
to = "flaky.u"
[[recorders]]
file = "rows.csv"
variables = ["src.y", "flaky.y"]
"#;

fn run_fault(mode: &str) -> (RunError, Vec<Vec<f64>>) {
    let mut m = common::master(&FAULT_SYSTEM.replace("MODE", mode));
    let dir = common::temp_dir(&format!("fault-{mode}"));
    let err = m.run(&dir, false).expect_err("the fault unit fails");
    let (header, rows) = common::read_csv(&dir.join("rows.csv"));
    assert_eq!(header, vec!["time [s]", "src.y", "flaky.y"]);
    (err, rows)
}

#[test]
fn a_unit_failing_at_half_time_keeps_every_row_before_it() {
    let (err, rows) = run_fault("error");
    let msg = err.to_string();
    assert!(msg.contains("unit 'flaky' failed in do_step at t = 0.5 s"), "{msg}");
    assert!(msg.contains("last completed communication point: 0.5 s"), "{msg}");
    assert!(msg.contains("injected failure"), "{msg}");
    // Rows at t = 0, 0.01, ..., 0.5: 51 rows, none lost, in order, exact times.
    assert_eq!(rows.len(), 51);
    for (k, r) in rows.iter().enumerate() {
        assert!((r[0] - k as f64 * 0.01).abs() < 1e-12);
    }
    assert_eq!(rows.last().unwrap()[0], 0.5);
}

#[test]
fn fatal_errors_are_reported_as_fatal() {
    let (err, rows) = run_fault("fatal");
    assert!(err.to_string().contains("fatal: injected failure"), "{err}");
    assert_eq!(rows.len(), 51);
}

#[test]
fn a_nan_output_names_the_unit_and_variable() {
    let (err, rows) = run_fault("nan");
    let msg = err.to_string();
    assert!(msg.contains("unit 'flaky': output 'y' is NaN after the step to 0.51 s"), "{msg}");
    assert_eq!(rows.len(), 51);
}

#[test]
fn a_discard_under_a_fixed_step_algorithm_is_an_error() {
    let (err, _) = run_fault("discard");
    assert!(err.to_string().contains("unit 'flaky' discarded the step from 0.5 s"), "{err}");
}

#[test]
fn multi_rate_units_step_at_their_own_rate_and_hold_their_outputs() {
    let text = r#"
[system]
stop = 0.1
step = 0.01
[[units]]
name = "slow"
kind = "signal"
step = 0.03
parameters = { shape = "ramp" }
[[units]]
name = "fast"
kind = "signal"
parameters = { shape = "ramp" }
[[recorders]]
file = "mr.csv"
variables = ["slow.y", "fast.y"]
"#
    .replace("stop = 0.1", "stop = 0.09");
    let mut m = common::master(&text);
    let dir = common::temp_dir("multirate");
    m.run(&dir, false).unwrap();
    let (_, rows) = common::read_csv(&dir.join("mr.csv"));
    assert_eq!(rows.len(), 10);
    for r in &rows {
        let (t, slow, fast) = (r[0], r[1], r[2]);
        assert!((fast - t).abs() < 1e-12, "fast follows every base step");
        let held = (t / 0.03 + 1e-9).floor() * 0.03;
        assert!((slow - held).abs() < 1e-12, "slow is refreshed every 0.03 s: t={t} slow={slow}");
    }
}

#[test]
fn timed_events_set_inputs_at_their_time() {
    let text = r#"
[system]
stop = 1.0
step = 0.1
[[units]]
name = "d"
kind = "delay"
[[events]]
time = 0.3
set = "d.u"
value = 5.0
[[events]]
time = 0.6
set = "d.u"
value = -1.0
[[recorders]]
file = "ev.csv"
variables = ["d.y"]
"#;
    let mut m = common::master(text);
    let dir = common::temp_dir("events");
    m.run(&dir, false).unwrap();
    let (_, rows) = common::read_csv(&dir.join("ev.csv"));
    for r in &rows {
        let t = r[0];
        // y(t) = u(t - 0.1): 0 up to 0.3, 5 from 0.4 to 0.6, -1 from 0.7.
        let expect = if t < 0.35 {
            0.0
        } else if t < 0.65 {
            5.0
        } else {
            -1.0
        };
        assert_eq!(r[1], expect, "t = {t}");
    }
}

#[test]
fn gains_and_offsets_apply_element_wise() {
    let text = r#"
[system]
stop = 0.2
step = 0.1
[[units]]
name = "s"
kind = "signal"
parameters = { shape = "constant", amplitude = 2.0 }
[[units]]
name = "f"
kind = "feedthrough"
[[connections]]
from = "s.y"
to = "f.u"
gain = 3.0
offset = 1.0
[[recorders]]
file = "g.csv"
variables = ["f.y"]
"#;
    let mut m = common::master(text);
    let dir = common::temp_dir("gain");
    m.run(&dir, false).unwrap();
    let (_, rows) = common::read_csv(&dir.join("g.csv"));
    assert!(rows.iter().all(|r| r[1] == 7.0), "{rows:?}");
}

fn stiff_system(algorithm: &str, rtol: f64) -> String {
    format!(
        r#"
[system]
stop = 1.0
step = 0.01
algorithm = "{algorithm}"
[system.variable]
rtol = {rtol}
atol = 1e-6
[[units]]
name = "mass"
kind = "msd_mass"
parameters = {{ m = 1.0, k = 10.0, c = 0.1, x0 = 1.0, substeps = 4 }}
[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = {{ m = 1.0, k = 10.0, c = 0.1, kc = 2000.0, cc = 5.0, substeps = 4 }}
[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
"#
    )
}

/// Reference: the monolithic system's exact solution at t = 1 s.
fn reference_x1() -> f64 {
    let msd = common::Msd { m1: 1.0, k1: 10.0, c1: 0.1, m2: 1.0, k2: 10.0, c2: 0.1, kc: 2000.0, cc: 5.0 };
    msd.exact(1.0, nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0))[0]
}

#[test]
fn variable_step_rejects_steps_on_a_stiff_coupling_and_ends_within_tolerance() {
    let reference = reference_x1();
    // The fixed base step is unstable for this coupling.
    let mut fixed = common::master(&stiff_system("jacobi", 1e-4));
    let blown = {
        let mut err = None;
        fixed.initialize().unwrap();
        while fixed.time() < fixed.stop_time() {
            if let Err(e) = fixed.step() {
                err = Some(e);
                break;
            }
        }
        err.is_some() || (fixed.signal_f64("mass.x").unwrap() - reference).abs() > 1.0
    };
    assert!(blown, "fixed-step Jacobi at 10 ms should fail on this stiff coupling");

    for rtol in [1e-2, 3e-3] {
        let mut m = common::master(&stiff_system("variable", rtol));
        let dir = common::temp_dir("variable");
        let summary = m.run(&dir, false).unwrap();
        let x1 = m.signal_f64("mass.x").unwrap();
        let err = (x1 - reference).abs();
        eprintln!("rtol {rtol}: {} steps, {} rejected, |x1 - ref| = {err:e}", summary.steps, summary.rejected_steps);
        assert!(summary.rejected_steps > 0, "a stiff coupling must reject steps");
        // The tolerance is relative to each signal's scale; mass.v swings to ~20 m/s while x1
        // stays within 1 m, so x1 may carry somewhat more than rtol * 1 m.
        assert!(err < 2.0 * rtol, "end error {err} is beyond 2 rtol = {}", 2.0 * rtol);
    }
}
