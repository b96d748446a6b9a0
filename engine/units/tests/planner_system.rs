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
        out.push((t, [s("planner.q[0]"), s("planner.q[1]")], [s("planner.window[8]"), s("planner.window[9]")]));
        if m.time() >= m.stop_time() {
            break;
        }
        m.step().unwrap();
    }
    m.terminate().unwrap();
    (rows, out)
}

fn goal_moves_mid_run(method: &str, tol: f64) {
    let (rows, out) = trace(&system(method, GOAL_EVENT), &method.replace([' ', '"', '='], ""));
    for (t, q, _) in &out {
        if *t < 1.0 - 1e-9 {
            let r = interp(&rows, *t);
            assert!((q[0] - r[0]).abs() < tol && (q[1] - r[1]).abs() < tol, "t = {t}: q = {q:?} left the reference {r:?}");
        }
    }
    let (t_end, q_end, w_end) = out.last().unwrap();
    assert!(*t_end >= 2.5 - 1e-9);
    assert!((q_end[0] - 2.5).abs() < tol && (q_end[1] - 0.5).abs() < tol, "end q = {q_end:?}");
    assert!((w_end[0] - 2.5).abs() < tol && (w_end[1] - 0.5).abs() < tol, "end window = {w_end:?}");
    // Just after the change the commanded sample is held (continuity: samples 50 and 51 around
    // t = 1.0 are pinned) while the look-ahead (sample 55) already heads for the new goal.
    let (_, q_after, w_after) = out.iter().find(|o| o.0 > 1.0 + 1e-9).unwrap();
    let r = interp(&rows, 1.01);
    assert!((q_after[0] - r[0]).abs() < tol && (q_after[1] - r[1]).abs() < tol, "q jumped at the goal event: {q_after:?} vs {r:?}");
    let r55 = interp(&rows, rows[55].0);
    assert!((w_after[0] - r55[0]).abs() > 1e-3, "the plan did not change at the goal event");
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

/// Largest second difference `|q_{i+1} - 2 q_i + q_{i-1}|` over the trace (a jump in position
/// or velocity of the commanded reference shows up here).
fn max_second_difference(out: &Trace) -> f64 {
    out.windows(3).map(|w| (0..2).map(|d| (w[2].1[d] - 2.0 * w[1].1[d] + w[0].1[d]).abs()).fold(0.0, f64::max)).fold(0.0, f64::max)
}

#[test]
fn continuity_keeps_position_and_velocity_at_a_goal_change() {
    for method in ["omega = 1e6", "method = \"eliminated\""] {
        let with = trace(&system(&format!("{method}, continuity = true"), GOAL_EVENT), "cont-on");
        let without = trace(&system(&format!("{method}, continuity = false"), GOAL_EVENT), "cont-off");
        let (rows, on, off) = (with.0, with.1, without.1);
        let jump = |out: &Trace| {
            let (_, q, _) = out.iter().find(|o| o.0 > 1.0 + 1e-9).unwrap();
            let r = interp(&rows, 1.01);
            (q[0] - r[0]).abs().max((q[1] - r[1]).abs())
        };
        let (j_on, j_off) = (jump(&on), jump(&off));
        let (a_on, a_off) = (max_second_difference(&on), max_second_difference(&off));
        // The reference itself: second differences of its samples at the 10 ms step.
        let a_ref = max_second_difference(&on.iter().map(|o| (o.0, interp(&rows, o.0), [0.0; 2])).collect());
        eprintln!(
            "{method}: jump of q at the change {j_on:.2e} (continuity) vs {j_off:.2e} (none); \
             max |second difference| {a_on:.2e} vs {a_off:.2e} (reference {a_ref:.2e})"
        );
        assert!(j_on < 1e-5, "{method}: q jumped by {j_on:.2e} with continuity");
        assert!(j_off > 1e-2, "{method}: without continuity the re-solve moves q ({j_off:.2e})");
        assert!(a_on < 0.25 * a_off, "{method}: continuity must smooth the change: {a_on:.2e} vs {a_off:.2e}");
        let (_, q_end, _) = on.last().unwrap();
        assert!((q_end[0] - 2.5).abs() < 1e-5 && (q_end[1] - 0.5).abs() < 1e-5, "goal reached");
    }
    // The operator parameter: an L2 (minimum acceleration) plan also meets the moved goal.
    let l2 = trace(&system("method = \"eliminated\", operator = \"l2\"", GOAL_EVENT), "cont-l2").1;
    let (_, q_end, _) = l2.last().unwrap();
    assert!((q_end[0] - 2.5).abs() < 1e-9 && (q_end[1] - 0.5).abs() < 1e-9);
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
    let (_, q, _) = out.iter().find(|o| (o.0 - rows[60].0).abs() < 1e-9).expect("a communication point at the via time");
    assert!((q[0] - 1.2).abs() < 1e-9 && (q[1] - 1.6).abs() < 1e-9, "q at via time = {q:?}");
    let (_, q_end, _) = out.last().unwrap();
    assert!((q_end[0] - rows[100].1).abs() < 1e-9 && (q_end[1] - rows[100].2).abs() < 1e-9, "goal unchanged");
}

#[test]
fn bad_parameters_are_reported() {
    let rows = reference(11, 1.0);
    let dir = dir_with_reference("bad", &rows);
    let load = |params: &str| {
        let text = system(params, "").replacen("reference = \"ref.csv\", ", "", 1);
        mimic_cosim::system::load_str(&text, &dir.join("system.toml"), &common::registry()).err().map(|e| e.to_string()).unwrap_or_default()
    };
    assert!(load("omega = 1e6").contains("reference"), "{}", load("omega = 1e6"));
    assert!(load("reference = \"missing.csv\", omega = 1e6").contains("cannot read"));
    assert!(load("reference = \"ref.csv\", omega = -1.0").contains("omega"));
    assert!(load("reference = \"ref.csv\", method = \"magic\"").contains("method"));
}
