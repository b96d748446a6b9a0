//! After a unit reports Fatal (FMI `fmi3Fatal`: only freeing the instance is allowed), the
//! master makes no further call to it, not even `terminate` when the run finishes, while
//! the other units are still terminated. The same for a unit that did not answer in time
//! (`UnitError::Timeout`): a further call would only wait again.

mod common;

use mimic_cosim::{
    Capabilities, DescriptionBuilder, Duration, InitConfig, Master, ModelDescription, Registry, RunError, StepOutcome, Time, Unit,
    UnitError, UnitResult, ValueRef, VarSpec, VarType, steering::SteerError, system,
};
use std::path::Path;
use std::sync::{Arc, Mutex};

/// Every call a test double received, in order, by instance name.
type CallLog = Arc<Mutex<Vec<(String, &'static str)>>>;

/// How a [`CountingDouble`] fails.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Failure {
    /// Never.
    None,
    /// `Fatal` from this call (from time `fail_at` on, for calls made while stepping).
    Fatal(&'static str),
    /// `Timeout` from `do_step` (the way a remote unit that does not answer fails).
    Timeout,
    /// An ordinary `Failed` (FMI Error) from `do_step`.
    Error,
}

/// Test double: a clock (`y` grows by the step; input `u` is only kept) that logs every
/// call it receives, so that a test can count the calls made after it failed; fails the way
/// `failure` says once the system reaches `fail_at`. State slots hold one saved `y`.
struct CountingDouble {
    name: String,
    desc: ModelDescription,
    log: CallLog,
    failure: Failure,
    fail_at: Time,
    now: Time,
    /// The value references of `u` and `y`.
    vrs: (ValueRef, ValueRef),
    u: f64,
    y: f64,
    saved: f64,
}

impl CountingDouble {
    /// Logs `call` and fails it when it is the one to fail now.
    fn enter(&mut self, call: &'static str) -> UnitResult<()> {
        self.log.lock().unwrap().push((self.name.clone(), call));
        let due = self.now >= self.fail_at;
        match self.failure {
            Failure::Fatal(c) if c == call && due => Err(UnitError::Fatal(format!("{call} broke the unit"))),
            Failure::Timeout if call == "do_step" && due => Err(UnitError::Timeout { call: "do_step", timeout_ms: 1500 }),
            Failure::Error if call == "do_step" && due => Err(UnitError::Failed("an ordinary error".into())),
            _ => Ok(()),
        }
    }
}

impl Unit for CountingDouble {
    fn description(&self) -> &ModelDescription {
        &self.desc
    }
    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        self.now = config.start;
        self.enter("enter_initialization")
    }
    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.enter("exit_initialization")
    }
    fn get_f64(&mut self, vrs: &[ValueRef], values: &mut [f64]) -> UnitResult<()> {
        self.enter("get_f64")?;
        for (vr, v) in vrs.iter().zip(values) {
            *v = if *vr == self.vrs.0 { self.u } else { self.y };
        }
        Ok(())
    }
    fn set_f64(&mut self, vrs: &[ValueRef], values: &[f64]) -> UnitResult<()> {
        self.enter("set_f64")?;
        if vrs.first() == Some(&self.vrs.0) {
            self.u = values[0];
        }
        Ok(())
    }
    fn do_step(&mut self, t: Time, step: Duration) -> UnitResult<StepOutcome> {
        self.now = t;
        self.enter("do_step")?;
        self.y += step.as_secs_f64();
        self.now = t + step;
        Ok(StepOutcome::Complete)
    }
    fn save_state(&mut self, _slot: usize) -> UnitResult<()> {
        self.enter("save_state")?;
        self.saved = self.y;
        Ok(())
    }
    fn restore_state(&mut self, _slot: usize) -> UnitResult<()> {
        self.enter("restore_state")?;
        self.y = self.saved;
        Ok(())
    }
    fn terminate(&mut self) -> UnitResult<()> {
        self.enter("terminate")
    }
}

/// A registry with kind `counting_double` (parameters: `fatal_in`, a call name, `"timeout"`
/// or `"error"`; `fail_at`, seconds), logging into `log`.
fn registry(log: &CallLog) -> Registry {
    let mut r = Registry::with_reference_units();
    let log = log.clone();
    r.register("counting_double", "test double: logs its calls, fails on request", move |ctx, p| {
        let failure = match p.str_or("fatal_in", "")?.as_str() {
            "" => Failure::None,
            "timeout" => Failure::Timeout,
            "error" => Failure::Error,
            "enter_initialization" => Failure::Fatal("enter_initialization"),
            "exit_initialization" => Failure::Fatal("exit_initialization"),
            "get_f64" => Failure::Fatal("get_f64"),
            "set_f64" => Failure::Fatal("set_f64"),
            _ => Failure::Fatal("do_step"),
        };
        let fail_at = Time((p.f64_or("fail_at", 0.0)? * 1e9).round() as u64);
        let caps = Capabilities {
            can_get_and_set_state: true,
            can_serialize_state: false,
            can_handle_variable_step_size: true,
            can_return_early: false,
        };
        let mut b = DescriptionBuilder::new("counting_double", "test double").capabilities(caps);
        let u = b.var(VarSpec::input("u", VarType::F64).start_f64(0.0));
        let y = b.var(VarSpec::output("y", VarType::F64).start_f64(0.0));
        let desc = b.build();
        let log = log.clone();
        let double =
            CountingDouble { name: ctx.name.clone(), desc, log, failure, fail_at, now: Time(0), vrs: (u, y), u: 0.0, y: 0.0, saved: 0.0 };
        Ok(Box::new(double) as Box<dyn Unit>)
    });
    r
}

/// Two doubles in a ring, `a` failing as `fatal_in` says at 0.3 s, under `algorithm`.
fn system_text(algorithm: &str, fatal_in: &str) -> String {
    format!(
        r#"
[system]
name = "fatal"
stop = 1.0
step = 0.1
algorithm = "{algorithm}"

[[units]]
name = "a"
kind = "counting_double"
fatal_in = "{fatal_in}"
fail_at = 0.3

[[units]]
name = "b"
kind = "counting_double"

[[connections]]
from = "a.y"
to = "b.u"
[[connections]]
from = "b.y"
to = "a.u"

[[recorders]]
file = "ring.csv"
variables = ["a.y", "b.y"]
"#
    )
}

fn load(text: &str, log: &CallLog) -> Master {
    match system::load_str(text, Path::new("test/fatal.toml"), &registry(log)) {
        Ok(m) => m,
        Err(e) => panic!("system should load:\n{e}"),
    }
}

/// The calls unit `unit` received.
fn calls(log: &CallLog, unit: &str) -> Vec<&'static str> {
    log.lock().unwrap().iter().filter(|(u, _)| u == unit).map(|&(_, c)| c).collect()
}

/// Runs the system and returns the error the run ended with.
fn run_to_failure(m: &mut Master, tag: &str) -> RunError {
    let dir = common::temp_dir(tag);
    let err = m.run(&dir, false).expect_err("the run must fail");
    let _ = std::fs::remove_dir_all(&dir);
    err
}

/// Asserts that `a` got no call after the one that failed (its last call), and that `b`
/// was terminated.
fn assert_fatal_is_final(log: &CallLog, failed_call: &str) {
    let a = calls(log, "a");
    assert_eq!(a.last().copied(), Some(failed_call), "the failed call must be the last one unit 'a' received: {a:?}");
    let b = calls(log, "b");
    assert_eq!(b.last().copied(), Some("terminate"), "the healthy unit is still terminated: {b:?}");
}

#[test]
fn jacobi_makes_no_call_after_a_fatal_do_step_and_still_terminates_the_others() {
    let log = CallLog::default();
    let mut m = load(&system_text("jacobi", "do_step"), &log);
    let err = run_to_failure(&mut m, "fatal-jacobi");
    let text = err.to_string();
    assert!(text.contains("unit 'a' failed in do_step at t = 0.3") && text.contains("fatal: do_step broke the unit"), "{text}");
    assert_fatal_is_final(&log, "do_step");
    assert_eq!(calls(&log, "a").iter().filter(|&&c| c == "do_step").count(), 4, "steps at 0, 0.1, 0.2, then the fatal one");
}

#[test]
fn gauss_seidel_makes_no_call_after_a_fatal_do_step_and_still_terminates_the_others() {
    let log = CallLog::default();
    let mut m = load(&system_text("gauss-seidel", "do_step"), &log);
    let err = run_to_failure(&mut m, "fatal-gs");
    assert_eq!(err.unit(), Some("a"));
    assert!(matches!(err, RunError::Unit { error: UnitError::Fatal(_), call: "do_step", .. }), "{err}");
    assert_fatal_is_final(&log, "do_step");
}

#[test]
fn variable_step_makes_no_call_after_a_fatal_do_step() {
    let log = CallLog::default();
    let text = system_text("variable", "do_step")
        .replace("algorithm = \"variable\"\n", "algorithm = \"variable\"\n[system.variable]\nmax_step = 0.1\n");
    let mut m = load(&text, &log);
    let err = run_to_failure(&mut m, "fatal-variable");
    assert!(matches!(err, RunError::Unit { error: UnitError::Fatal(_), .. }), "{err}");
    assert_fatal_is_final(&log, "do_step");
}

#[test]
fn a_fatal_get_during_stepping_is_final_too() {
    let log = CallLog::default();
    let mut m = load(&system_text("jacobi", "get_f64"), &log);
    let err = run_to_failure(&mut m, "fatal-get");
    assert!(matches!(err, RunError::Unit { call: "get outputs", error: UnitError::Fatal(_), .. }), "{err}");
    assert_fatal_is_final(&log, "get_f64");
}

#[test]
fn a_fatal_exit_initialization_is_final_and_the_others_are_terminated() {
    let log = CallLog::default();
    let mut m = load(&system_text("jacobi", "exit_initialization").replace("fail_at = 0.3", "fail_at = 0.0"), &log);
    let err = run_to_failure(&mut m, "fatal-init");
    assert!(matches!(err, RunError::Unit { call: "exit_initialization", .. }), "{err}");
    assert_fatal_is_final(&log, "exit_initialization");
}

#[test]
fn after_a_fatal_error_explicit_calls_do_not_reach_the_unit_either() {
    let log = CallLog::default();
    let mut m = load(&system_text("jacobi", "do_step"), &log);
    run_to_failure(&mut m, "fatal-after");
    let before = calls(&log, "a").len();
    m.terminate().expect("terminating a unit that reported Fatal only drops it");
    let Err(err) = m.save_system_state() else { panic!("a unit that reported Fatal cannot save its state") };
    let SteerError::State { unit, error: UnitError::Fatal(why), .. } = &err else { panic!("{err:?}") };
    assert!(unit == "a" && why.contains("no further call reaches it"), "{why}");
    assert_eq!(calls(&log, "a").len(), before, "no call reached the unit after its fatal error: {:?}", calls(&log, "a"));
}

#[test]
fn a_unit_that_timed_out_is_not_called_again_not_even_terminate() {
    let log = CallLog::default();
    let mut m = load(&system_text("jacobi", "timeout"), &log);
    let err = run_to_failure(&mut m, "timeout");
    assert!(err.to_string().contains("no reply within 1500 ms to 'do_step'"), "{err}");
    assert_fatal_is_final(&log, "do_step");
}

#[test]
fn an_ordinary_error_still_ends_with_terminate() {
    // The control: the fuse is for Fatal and Timeout only; a unit that failed with Error is
    // terminated like the others (FMI allows fmi3Terminate after fmi3Error).
    let log = CallLog::default();
    let mut m = load(&system_text("jacobi", "error"), &log);
    let err = run_to_failure(&mut m, "fatal-control");
    assert!(matches!(err, RunError::Unit { error: UnitError::Failed(_), .. }), "{err}");
    let a = calls(&log, "a");
    assert_eq!(&a[a.len() - 2..], ["do_step", "terminate"]);
    assert_eq!(calls(&log, "b").last().copied(), Some("terminate"));
}
