//! Driving the master step by step: `begin`/`advance`/`finish` equal `run`, a value set
//! between steps equals a timed event, a restored system state replays bit for bit, and
//! every refused call names the variable.

use mimic_cosim::steering::SteerError;
use mimic_cosim::{Master, Registry, Time, Value, system};
use std::path::Path;

const SPLIT: &str = r#"
[system]
name = "split"
stop = 10.0
step = "1ms"
algorithm = "gauss-seidel"
[[units]]
name = "mass"
kind = "msd_mass"
parameters = { m = 1.0, k = 10.0, c = 0.1, x0 = 1.0 }
[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = { m = 1.5, k = 20.0, c = 0.2, kc = 100.0, cc = 1.0 }
[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
[[recorders]]
file = "msd.csv"
variables = ["mass.x", "mass.v", "coupled.x", "coupled.F"]
every = 10
"#;

const KC_EVENT: &str = "[[events]]\ntime = 5.0\nset = \"coupled.kc\"\nvalue = 250.0\n";

fn master(text: &str) -> Master {
    system::load_str(text, Path::new("split.toml"), &Registry::with_reference_units()).expect("valid system")
}

fn csv(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("msd.csv")).expect("recorded")
}

fn run_until(m: &mut Master, t: Time) {
    while m.time() < t {
        m.advance().expect("step");
    }
}

#[test]
fn stepping_by_hand_equals_run() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let ran = master(SPLIT).run(a.path(), false).unwrap();
    let mut m = master(SPLIT);
    m.begin(b.path()).unwrap();
    while m.time() < m.stop_time() {
        m.advance().unwrap();
    }
    let stepped = m.finish().unwrap();
    assert_eq!(csv(a.path()), csv(b.path()));
    let rows = |s: &mimic_cosim::Summary| s.recorded_rows.iter().map(|r| r.1).collect::<Vec<_>>();
    assert_eq!((ran.steps, ran.end_time, rows(&ran)), (stepped.steps, stepped.end_time, rows(&stepped)));
    assert!(matches!(m.advance(), Err(mimic_cosim::RunError::AtStop { .. })));
}

#[test]
fn a_tunable_parameter_set_between_steps_equals_a_timed_event() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    master(&format!("{SPLIT}{KC_EVENT}")).run(a.path(), false).unwrap();
    let mut m = master(SPLIT);
    m.begin(b.path()).unwrap();
    run_until(&mut m, Time::from_nanos((5.0 * 1e9) as u64));
    let kc = m.lookup("coupled.kc").unwrap();
    m.set_value(&kc, &Value::F64(vec![250.0])).unwrap();
    assert_eq!(m.get_value(&kc).unwrap(), Value::F64(vec![250.0]));
    let stop = m.stop_time();
    run_until(&mut m, stop);
    m.finish().unwrap();
    let (with_event, steered) = (csv(a.path()), csv(b.path()));
    assert_eq!(with_event, steered);
    assert_ne!(with_event, {
        let c = tempfile::tempdir().unwrap();
        master(SPLIT).run(c.path(), false).unwrap();
        csv(c.path())
    });
}

#[test]
fn a_restored_system_state_replays_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let mut m = master(&format!("{SPLIT}{KC_EVENT}"));
    m.begin(dir.path()).unwrap();
    run_until(&mut m, Time::from_nanos((3.0 * 1e9) as u64));
    let saved = m.save_system_state().unwrap();
    let x = m.lookup("coupled.x").unwrap();
    run_until(&mut m, Time::from_nanos((6.0 * 1e9) as u64));
    m.flush_recorders().unwrap();
    let (first, x_first, steps_first) = (csv(dir.path()), m.get_value(&x).unwrap(), m.summary_so_far().steps);
    m.restore_system_state(&saved).unwrap();
    assert_eq!(m.time(), Time::from_nanos((3.0 * 1e9) as u64));
    run_until(&mut m, Time::from_nanos((6.0 * 1e9) as u64));
    m.flush_recorders().unwrap();
    assert_eq!(csv(dir.path()), first, "the recording is cut back at the restore and replayed identically");
    assert_eq!(m.get_value(&x).unwrap(), x_first);
    assert_eq!(m.summary_so_far().steps, steps_first);
    // A state from another master is refused.
    let other = tempfile::tempdir().unwrap();
    let mut n = master(SPLIT);
    n.begin(other.path()).unwrap();
    assert!(matches!(n.restore_system_state(&saved), Err(SteerError::ForeignState { .. })));
}

#[test]
fn refused_calls_name_the_variable() {
    let dir = tempfile::tempdir().unwrap();
    let mut m = master(SPLIT);
    m.begin(dir.path()).unwrap();
    let msg = |e: SteerError| {
        let mut text = e.to_string();
        let mut source = std::error::Error::source(&e);
        while let Some(s) = source {
            text += &format!(": {s}");
            source = s.source();
        }
        text
    };
    assert!(msg(m.lookup("mass.nope").unwrap_err()).contains("unit 'mass' has no variable 'nope'"));
    assert!(msg(m.lookup("nobody.x").unwrap_err()).contains("no unit named 'nobody'"));
    let one = Value::F64(vec![1.0]);
    let out = m.lookup("mass.x").unwrap();
    assert!(msg(m.set_value(&out, &one).unwrap_err()).contains("'mass.x' cannot be set: it is an output"));
    let fed = m.lookup("mass.F").unwrap();
    assert!(msg(m.set_value(&fed, &one).unwrap_err()).contains("it is connected from 'coupled.F'"));
    let fixed = m.lookup("mass.k").unwrap();
    assert!(msg(m.set_value(&fixed, &one).unwrap_err()).contains("it is a fixed parameter"));
    let kc = m.lookup("coupled.kc").unwrap();
    assert!(msg(m.set_value(&kc, &Value::Bool(vec![true])).unwrap_err()).contains("'coupled.kc' is a f64 scalar; got a bool value"));
    assert!(msg(m.set_value(&kc, &Value::F64(vec![f64::NAN])).unwrap_err()).contains("not a finite number"));
}
