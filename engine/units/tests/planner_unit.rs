//! The `lte_planner` unit through the unit interface: replans only on input changes, counts
//! them, allocates nothing in `do_step` when targets move without a hold (`continuity =
//! false`), when nothing changes, or at continuity holds once the storage has grown, and
//! saves/restores its state (plan included).

mod common;

use common::{dir_with_reference, reference};
use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time, Unit, UnitContext};
use std::collections::BTreeMap;

use mimic_alloc_count::allocations;

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

fn planner(tag: &str, method: &str) -> (Box<dyn Unit>, common::Rows) {
    let rows = reference(201, 2.0);
    let dir = dir_with_reference(tag, &rows);
    let text = format!("reference = \"ref.csv\"\n{method}\nwindow = 4\n");
    let map: BTreeMap<String, ParamValue> = toml::from_str(&text).expect("parameters");
    let params = Params::new(map, dir);
    let ctx = UnitContext { system: "t".into(), name: "planner".into(), system_file: None };
    let kind = common::registry();
    let unit = (kind.get("lte_planner").unwrap().factory)(&ctx, &params).expect("builds");
    (unit, rows)
}

fn vr(u: &dyn Unit, name: &str) -> mimic_cosim::ValueRef {
    u.description().by_name(name).unwrap().vr
}

fn start(u: &mut dyn Unit) {
    let cfg = InitConfig { stop: Some(Time(2_000_000_000)), ..InitConfig::at(Time(0)) };
    u.enter_initialization(&cfg).unwrap();
    u.exit_initialization().unwrap();
}

#[test]
fn replans_only_on_change_and_without_allocation() {
    for method in ["omega = 1e6\ncontinuity = false", "method = \"eliminated\"\ncontinuity = false"] {
        let (mut u, rows) = planner("noalloc", method);
        let u = u.as_mut();
        start(u);
        let (goal, q, window, replans) = (vr(u, "goal"), vr(u, "q"), vr(u, "window"), vr(u, "replans"));
        let dt = Duration(10_000_000);
        let mut t = Time(0);
        let mut qv = [0.0; 2];
        let mut count = [0i64];
        let mut w = [0.0; 8];
        for k in 0..100 {
            if k == 50 || k == 70 {
                let g = [2.0 + k as f64 * 0.01, -0.5];
                let n = {
                    let before = allocations();
                    u.set_f64(&[goal], &g).unwrap();
                    u.do_step(t, dt).unwrap();
                    allocations() - before
                };
                assert_eq!(n, 0, "{method}: do_step allocated {n} times while replanning");
            } else {
                u.do_step(t, dt).unwrap();
            }
            t += dt;
        }
        u.get_i64(&[replans], &mut count).unwrap();
        assert_eq!(count[0], 2, "{method}");
        u.get_f64(&[q], &mut qv).unwrap();
        // t = 1.0 s: half way, between the reference and the goal's pull, the start untouched.
        assert!(qv[0].is_finite() && (qv[0] - rows[100].1).abs() > 1e-3);
        u.get_f64(&[window], &mut w).unwrap();
        assert_eq!(w.len(), 4 * 2);
        assert!(w[0] > qv[0] && w[6] > w[0], "window looks ahead: {w:?} after {qv:?}");
    }
}

#[test]
fn continuity_replans_allocate_only_while_the_storage_grows() {
    // A hold is a new constraint set: the problem is re-pinned in place and the solver
    // (weighted or eliminated) refactorized in place. The first hold grows the storage (one
    // more pin than the initial set); the holds after it allocate nothing, nor do the steps
    // in between.
    for method in ["omega = 1e6", "method = \"eliminated\""] {
        let (mut u, _) = planner("cont-alloc", method);
        let u = u.as_mut();
        start(u);
        let goal = vr(u, "goal");
        let replans = vr(u, "replans");
        let dt = Duration(10_000_000);
        let mut t = Time(0);
        let mut quiet = 0;
        let mut at_changes = Vec::new();
        for k in 0..150u32 {
            let before = allocations();
            let change = k >= 40 && k.is_multiple_of(10);
            if change {
                u.set_f64(&[goal], &[2.0 + 0.05 * k as f64, -0.5]).unwrap();
            }
            u.do_step(t, dt).unwrap();
            let n = allocations() - before;
            if change {
                at_changes.push(n);
            } else {
                quiet += n;
            }
            t += dt;
        }
        let mut count = [0i64];
        u.get_i64(&[replans], &mut count).unwrap();
        eprintln!("continuity, {method}: allocations at the {} changes {at_changes:?}, {quiet} in the other steps", count[0]);
        assert_eq!(count[0], at_changes.len() as i64);
        assert_eq!(quiet, 0, "steps without an input change must not allocate");
        assert!(at_changes[1..].iter().all(|&n| n == 0), "{method}: holds after the first: {at_changes:?}");
    }
}

#[test]
fn state_restore_replays_the_same_plan() {
    // With continuity the plan depends on when the goal moved, so the plan itself (a local
    // variable) must come back with a restored state. The look-ahead `window` shows it: the
    // held samples keep `q` itself on the old plan right after the change.
    let (mut u, _) = planner("state", "omega = 1e6");
    let u = u.as_mut();
    start(u);
    let (goal, window, plan) = (vr(u, "goal"), vr(u, "window"), vr(u, "plan"));
    let dt = Duration(10_000_000);
    let mut reference_plan = vec![0.0; 201 * 2];
    u.get_f64(&[plan], &mut reference_plan).unwrap();
    u.do_step(Time(0), dt).unwrap();
    u.save_state(0).unwrap();
    u.set_f64(&[goal], &[3.0, 1.0]).unwrap();
    u.do_step(Time(0) + dt, dt).unwrap();
    let mut a = [0.0; 8];
    u.get_f64(&[window], &mut a).unwrap();
    u.restore_state(0).unwrap();
    let mut restored = vec![0.0; 201 * 2];
    u.get_f64(&[plan], &mut restored).unwrap();
    assert_eq!(restored, reference_plan, "the saved plan comes back");
    let mut b = [0.0; 8];
    u.do_step(Time(0) + dt, dt).unwrap(); // goal restored to the reference end: plan back on it
    u.get_f64(&[window], &mut b).unwrap();
    assert!((a[6] - b[6]).abs() > 1e-6, "the restored goal must give the reference plan");
    u.set_f64(&[goal], &[3.0, 1.0]).unwrap();
    u.restore_state(0).unwrap();
    u.set_f64(&[goal], &[3.0, 1.0]).unwrap();
    u.do_step(Time(0) + dt, dt).unwrap();
    u.get_f64(&[window], &mut b).unwrap();
    assert_eq!(a, b, "same inputs after restore, same output");
}
