//! `puck_tracker` and `hit_planner` through the unit interface: a throw seen by the tracker
//! at 250 Hz becomes one plan and a series of timed refinements, a smash becomes a counted
//! "no hit", the 1 kHz step allocates nothing (planning included), bad inputs are typed errors.

mod common;

use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time, Unit, UnitContext, UnitError};
use mimic_volleyball::impact::Parabola;
use std::collections::BTreeMap;
use std::path::PathBuf;

use mimic_alloc_count::allocations;

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

const G: f64 = 2.539;

fn unit(kind: &str, text: &str) -> Result<Box<dyn Unit>, mimic_cosim::FactoryError> {
    let map: BTreeMap<String, ParamValue> = toml::from_str(text).expect("parameters");
    let params = Params::new(map, PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios"));
    let ctx = UnitContext { system: "t".into(), name: kind.into(), system_file: None };
    let r = common::registry();
    (r.get(kind).expect("registered").factory)(&ctx, &params)
}

fn vr(u: &dyn Unit, name: &str) -> mimic_cosim::ValueRef {
    u.description().by_name(name).unwrap().vr
}

fn start(u: &mut dyn Unit) {
    let cfg = InitConfig { stop: Some(Time(3_000_000_000)), ..InitConfig::at(Time(0)) };
    u.enter_initialization(&cfg).unwrap();
    u.exit_initialization().unwrap();
}

fn i64_of(u: &mut dyn Unit, name: &str) -> i64 {
    let mut x = [0i64];
    u.get_i64(&[vr(u, name)], &mut x).unwrap();
    x[0]
}

/// Runs tracker (every 4th ms) and planner (every ms) on flights launched at t = 0
/// (`throws[k]` has id k + 1 and starts at `k * period`); returns the planner and the largest
/// allocation count of one planner step.
fn run(throws: &[Parabola], period: f64, steps: usize) -> (Box<dyn Unit>, usize, Vec<f64>) {
    let mut tr = unit("puck_tracker", "window = 20\nsigma = 0.0005\nseed = 3\n").unwrap();
    let mut pl = unit("hit_planner", "reference = \"data/volleyball_reference.csv\"\n").unwrap();
    start(tr.as_mut());
    start(pl.as_mut());
    let (puck, tid, est_out) = (vr(tr.as_ref(), "puck"), vr(tr.as_ref(), "throw_id"), vr(tr.as_ref(), "estimate"));
    let (est_in, ctrl, replan_us) = (vr(pl.as_ref(), "estimate"), vr(pl.as_ref(), "ctrl"), vr(pl.as_ref(), "replan_us"));
    let mut est = [0.0; 7];
    let mut c = [0.0; 3];
    let mut worst = 0;
    let mut times = Vec::new();
    let mut us = [0.0];
    let ms = Duration(1_000_000);
    for k in 0..steps {
        let t = k as f64 * 1e-3;
        let idx = ((t / period).floor() as usize).min(throws.len() - 1);
        let f = throws[idx];
        let local = Parabola { t0: f.t0 + idx as f64 * period, ..f };
        if k % 4 == 0 {
            tr.set_f64(&[puck], &local.position(t)).unwrap();
            tr.set_f64(&[tid], &[(idx + 1) as f64]).unwrap();
            tr.do_step(Time(k as u64 * 1_000_000), Duration(4_000_000)).unwrap();
            tr.get_f64(&[est_out], &mut est).unwrap();
        }
        pl.set_f64(&[est_in], &est).unwrap();
        let before = allocations();
        pl.do_step(Time(k as u64 * 1_000_000), ms).unwrap();
        worst = worst.max(allocations() - before);
        pl.get_f64(&[ctrl], &mut c).unwrap();
        assert!(c.iter().all(|x| x.is_finite()));
        let before_us = us[0];
        pl.get_f64(&[replan_us], &mut us).unwrap();
        if us[0] != before_us {
            times.push(us[0]);
        }
    }
    (pl, worst, times)
}

fn flight(angle: f64, t: f64) -> Parabola {
    let (x0, y0) = (-0.85, 0.15);
    let (xt, yt) = (0.5 * angle.to_radians().cos(), 0.5 * angle.to_radians().sin());
    Parabola { t0: 0.0, p0: [x0, y0], v0: [(xt - x0) / t, (yt - y0 + 0.5 * G * t * t) / t], g: G }
}

#[test]
fn a_throw_is_planned_refined_and_hit_without_allocation() {
    let (mut pl, worst, times) = run(&[flight(95.0, 0.7)], 10.0, 1500);
    let pl = pl.as_mut();
    assert_eq!(i64_of(pl, "plans"), 1);
    assert_eq!(i64_of(pl, "no_hits"), 0);
    let replans = i64_of(pl, "replans");
    // first estimate after 20 frames (80 ms), then one per frame until 40 ms before the hit
    assert!(replans > 50, "replans {replans}");
    assert_eq!(i64_of(pl, "ik_failures"), 0);
    assert_eq!(worst, 0, "a planner step allocated {worst} times");
    assert!(times.iter().all(|&u| u > 0.0 && u.is_finite()), "timed inside the unit");
    let mut hit = [0.0; 9];
    pl.get_f64(&[vr(pl, "hit")], &mut hit).unwrap();
    assert!((hit[1] - 0.7).abs() < 0.02, "hit near the aimed time: {hit:?}");
    assert!((hit[7] - 95.0).abs() < 3.0, "hit near the aimed point: {hit:?}");
    assert_eq!(i64_of(pl, "phase"), 0, "back at rest after the motion");
}

#[test]
fn a_smash_is_a_counted_no_hit_and_the_next_throw_is_planned() {
    let (mut pl, _, _) = run(&[flight(95.0, 0.22), flight(90.0, 0.7)], 1.5, 3000);
    let pl = pl.as_mut();
    assert_eq!(i64_of(pl, "no_hits"), 1);
    assert_eq!(i64_of(pl, "no_hit_reason"), 2, "too late");
    assert_eq!(i64_of(pl, "plans"), 1);
}

#[test]
fn bad_inputs_and_parameters_are_typed_errors() {
    let mut pl = unit("hit_planner", "reference = \"data/volleyball_reference.csv\"\n").unwrap();
    start(pl.as_mut());
    let e = vr(pl.as_ref(), "estimate");
    let r = pl.set_f64(&[e], &[1.0, 1.0, 0.0, f64::NAN, 0.0, 0.0, 0.0]);
    assert!(matches!(r, Err(UnitError::NotFinite { .. })), "{r:?}");
    let r = pl.set_f64(&[e], &[1.0; 3]);
    assert!(matches!(r, Err(UnitError::WrongLength { .. })), "{r:?}");
    for (text, key) in [
        ("", "reference"),
        ("reference = \"data/missing.csv\"\n", "reference"),
        ("reference = \"data/volleyball_reference.csv\"\nrestitution = 1.5\n", "restitution"),
        ("reference = \"data/volleyball_reference.csv\"\nwaypoints = [1.0, 2.0]\n", "waypoints"),
        ("reference = \"data/volleyball_reference.csv\"\narc = [150.0, 40.0]\n", "arc"),
        ("reference = \"data/volleyball_reference.csv\"\nhit_time = 5.0\n", "reference"),
    ] {
        let err = unit("hit_planner", text).err().unwrap_or_else(|| panic!("accepted: {text}"));
        assert!(err.to_string().contains(key), "{text}: {err}");
    }
    assert!(unit("puck_tracker", "window = 2\n").err().unwrap().to_string().contains("window"));
    assert!(unit("puck_tracker", "sigma = -1.0\n").err().unwrap().to_string().contains("sigma"));
}
