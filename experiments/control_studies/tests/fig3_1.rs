//! Fig. 3.1: the planar arm follows a straight line; an obstacle pushes the wrist (priority 1),
//! the end effector leaves the line, LTE replans every step, and once the wrist is clear the
//! replanned trajectory is tracked exactly back to the line's end.
mod common;
use mimic_control_studies::replanning::{Config, Trace, distance_to_line, run};

fn report(name: &str, cfg: &Config, tr: &Trace) -> (f64, f64, f64, f64, usize) {
    let dev = tr.ee.iter().map(|p| distance_to_line(cfg, p[0], p[1])).fold(0.0, f64::max);
    let min_clear = tr.clearance.iter().cloned().fold(f64::INFINITY, f64::min);
    let last_active = tr.avoiding.iter().rposition(|a| *a).unwrap_or(0);
    // tracking error of the plan sample the arm was steered to, after the wrist is clear
    let track = tr.ee[last_active + 2..]
        .iter()
        .zip(&tr.plan[last_active + 2..])
        .map(|(e, p)| ((e[0] - p[0]).powi(2) + (e[1] - p[1]).powi(2) + (e[2] - p[2]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let end = tr.ee.last().unwrap();
    let goal_err = ((end[0] - cfg.goal[0]).powi(2) + (end[1] - cfg.goal[1]).powi(2)).sqrt();
    let active = tr.avoiding.iter().filter(|a| **a).count();
    println!(
        "{name:28}: max distance from the line {dev:.4} m, min wrist clearance {min_clear:.4} m, avoidance active {active} steps, tracking error after clear {track:.2e}, final distance to goal {goal_err:.2e} m"
    );
    (dev, min_clear, track, goal_err, active)
}

#[test]
fn arm_leaves_the_line_for_the_obstacle_and_returns_after_replanning() {
    let free_cfg = Config { obstacle: None, ..Config::default() };
    let free = run(&free_cfg, common::model("planar3.xml"), 0).unwrap();
    let (dev0, _, _, goal0, _) = report("no obstacle", &free_cfg, &free);
    assert!(dev0 < 1e-6, "without the obstacle the line is followed: {dev0}");
    assert!(goal0 < 1e-6);

    let cfg = Config::default();
    let tr = run(&cfg, common::model("planar3.xml"), 0).unwrap();
    let (dev, clear, track, goal, active) = report("obstacle + replanning", &cfg, &tr);
    assert!(active >= 3, "the obstacle is met");
    assert!(clear > -0.005, "the wrist is pushed out of the disc (penetration {clear:.4} m)");
    assert!(dev > 0.01, "the end effector has to leave the line: {dev}");
    assert!(track < 1e-5, "the replanned trajectory is tracked once clear: {track}");
    assert!(goal < 1e-5, "and ends at the line's end: {goal}");

    // without replanning the arm jumps back to the line (a large step right after the clear)
    let fixed_cfg = Config { replan: false, ..Config::default() };
    let fixed = run(&fixed_cfg, common::model("planar3.xml"), 0).unwrap();
    let last = fixed.avoiding.iter().rposition(|a| *a).unwrap();
    let jump = |t: &Trace, k: usize| {
        let (a, b) = (t.ee[k], t.ee[k + 1]);
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    };
    let j_fixed = jump(&fixed, last);
    let last_r = tr.avoiding.iter().rposition(|a| *a).unwrap();
    let peak_step_replan = (last_r..tr.ee.len() - 1).map(|k| jump(&tr, k)).fold(0.0, f64::max);
    println!("end-effector step after the clear: {j_fixed:.4} m without replanning, at most {peak_step_replan:.4} m with it");
    assert!(j_fixed > 2.0 * peak_step_replan, "replanning avoids the jump back");
}
