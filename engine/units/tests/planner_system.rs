//! The `lte_planner` unit in a master: events move the goal and a via point mid-run.

mod common;

use common::{dir_with_reference, interp, master, reference};

fn system(method: &str, events: &str) -> String {
    format!(
        r#"
[system]
name = "planner_test"
stop = 2.5
step = "10ms"

[[units]]
name = "planner"
kind = "lte_planner"
parameters = {{ reference = "ref.csv", {method}, window = 5 }}

[[recorders]]
file = "planner.csv"
variables = ["planner.q[0]", "planner.q[1]", "planner.window[8]", "planner.window[9]"]
{events}
"#
    )
}

const GOAL_EVENT: &str = r#"
[[events]]
time = 1.0
set = "planner.goal"
value = [2.5, 0.5]
"#;

/// Per communication point: `(t, q, last window row)`.
type Trace = Vec<(f64, [f64; 2], [f64; 2])>;

/// Steps through the run and collects its [`Trace`].
fn trace(text: &str, tag: &str) -> (common::Rows, Trace) {
    let rows = reference(101, 2.0);
    let dir = dir_with_reference(tag, &rows);
    let mut m = master(&dir, text);
    let mut out = Vec::new();
    m.initialize().unwrap();
    loop {
        let t = m.time().as_secs_f64();
        let s = |l: &str| m.signal_f64(l).unwrap_or_else(|| panic!("signal {l}"));
        out.push((
            t,
            [s("planner.q[0]"), s("planner.q[1]")],
            [s("planner.window[8]"), s("planner.window[9]")],
        ));
        if m.time() >= m.stop_time() {
            break;
        }
        m.step().unwrap();
    }
    m.terminate().unwrap();
    (rows, out)
}

fn goal_moves_mid_run(method: &str, tol: f64) {
    let (rows, out) = trace(
        &system(method, GOAL_EVENT),
        &method.replace([' ', '"', '='], ""),
    );
    for (t, q, _) in &out {
        if *t < 1.0 - 1e-9 {
            let r = interp(&rows, *t);
            assert!(
                (q[0] - r[0]).abs() < tol && (q[1] - r[1]).abs() < tol,
                "t = {t}: q = {q:?} left the reference {r:?}"
            );
        }
    }
    let (t_end, q_end, w_end) = out.last().unwrap();
    assert!(*t_end >= 2.5 - 1e-9);
    assert!(
        (q_end[0] - 2.5).abs() < tol && (q_end[1] - 0.5).abs() < tol,
        "end q = {q_end:?}"
    );
    assert!(
        (w_end[0] - 2.5).abs() < tol && (w_end[1] - 0.5).abs() < tol,
        "end window = {w_end:?}"
    );
    // Just after the change the plan already heads for the new goal: its look-ahead differs.
    let (_, q_after, _) = out.iter().find(|o| o.0 > 1.0 + 1e-9).unwrap();
    let r = interp(&rows, 1.01);
    assert!(
        (q_after[0] - r[0]).abs() > 1e-3,
        "the plan did not change at the goal event"
    );
    // The start of the run is the reference start whatever the goal.
    assert!((out[0].1[0] - rows[0].1).abs() < tol && (out[0].1[1] - rows[0].2).abs() < tol);
}

#[test]
fn weighted_planner_follows_reference_then_reaches_new_goal() {
    goal_moves_mid_run("omega = 1e6", 1e-5);
}

#[test]
fn eliminated_planner_follows_reference_then_reaches_new_goal() {
    goal_moves_mid_run("method = \"eliminated\"", 1e-9);
}

#[test]
fn omega_zero_is_the_eliminated_form() {
    goal_moves_mid_run("omega = 0.0", 1e-9);
}

#[test]
fn via_point_is_met_at_its_time() {
    let events = r#"
[[events]]
time = 0.3
set = "planner.via"
value = [1.2, 1.6]

[[events]]
time = 0.3
set = "planner.via_index"
value = 60
"#;
    let (rows, out) = trace(&system("method = \"eliminated\"", events), "via");
    let (_, q, _) = out
        .iter()
        .find(|o| (o.0 - rows[60].0).abs() < 1e-9)
        .expect("a communication point at the via time");
    assert!(
        (q[0] - 1.2).abs() < 1e-9 && (q[1] - 1.6).abs() < 1e-9,
        "q at via time = {q:?}"
    );
    let (_, q_end, _) = out.last().unwrap();
    assert!(
        (q_end[0] - rows[100].1).abs() < 1e-9 && (q_end[1] - rows[100].2).abs() < 1e-9,
        "goal unchanged"
    );
}

#[test]
fn bad_parameters_are_reported() {
    let rows = reference(11, 1.0);
    let dir = dir_with_reference("bad", &rows);
    let load = |params: &str| {
        let text = system(params, "").replacen("reference = \"ref.csv\", ", "", 1);
        mimic_cosim::system::load_str(&text, &dir.join("system.toml"), &common::registry())
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert!(
        load("omega = 1e6").contains("reference"),
        "{}",
        load("omega = 1e6")
    );
    assert!(load("reference = \"missing.csv\", omega = 1e6").contains("cannot read"));
    assert!(load("reference = \"ref.csv\", omega = -1.0").contains("omega"));
    assert!(load("reference = \"ref.csv\", method = \"magic\"").contains("method"));
}
