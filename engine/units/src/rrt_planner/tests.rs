//! The planner unit plans around its obstacles, plays the path to the goal, and rejects bad
//! parameters with the culprit named.

use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time};

use super::build;

fn floats(v: &[f64]) -> ParamValue {
    ParamValue::Array(v.iter().map(|&x| ParamValue::Float(x)).collect())
}

/// A straight 2D reference `(0, 0) -> (1, 0)`, 50 samples over 1 s, in a temp CSV.
fn reference_csv() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mimic-rrt-planner-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // one file per call: parallel tests of one process must not share (and truncate) a file
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("straight-{k}.csv"));
    let mut s = String::from("t,x,y\n");
    for i in 0..50 {
        let t = i as f64 / 49.0;
        s.push_str(&format!("{t},{t},0\n"));
    }
    std::fs::write(&path, s).unwrap();
    path
}

fn params(extra: &[(&str, ParamValue)]) -> Params {
    let mut pairs = vec![
        ("reference", ParamValue::Str(reference_csv().display().to_string())),
        ("lo", floats(&[-0.1, -0.5])),
        ("hi", floats(&[1.1, 0.5])),
        ("spheres", floats(&[0.5, -0.03, 0.12])),
        ("iterations", ParamValue::Int(3000)),
        ("near_radius", ParamValue::Float(0.05)),
        ("phi_r", ParamValue::Float(2e-4)),
        ("kappa_r", ParamValue::Float(0.5)),
        ("sigma_r", ParamValue::Int(3)),
    ];
    pairs.extend_from_slice(extra);
    Params::from_pairs(&pairs)
}

#[test]
fn plans_around_the_sphere_and_plays_to_the_goal() {
    let mut unit = build(&params(&[])).unwrap();
    let cfg = InitConfig::at(Time(0));
    unit.enter_initialization(&cfg).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let (q, d) = (vr("q"), vr("d_sum"));
    let mut out = [0.0; 2];
    let mut dsum = [0.0];
    let mut min_clear = f64::INFINITY;
    let step = Duration(1_000_000); // 1 ms
    let mut t = Time(0);
    for _ in 0..1100 {
        unit.do_step(t, step).unwrap();
        t += step;
        unit.get_f64(&[q], &mut out).unwrap();
        let c = ((out[0] - 0.5).powi(2) + (out[1] + 0.03).powi(2)).sqrt() - 0.12;
        min_clear = min_clear.min(c);
    }
    unit.get_f64(&[d], &mut dsum).unwrap();
    println!("rrt_planner unit: min clearance {min_clear:.4}, d_sum {:.3e}, end {out:?}", dsum[0]);
    assert!(min_clear >= 0.01 - 1e-9, "{min_clear}");
    assert_eq!(out, [1.0, 0.0]);
    assert!(dsum[0].is_finite() && dsum[0] > 0.0);
}

#[test]
fn bad_parameters_name_the_culprit() {
    let e = build(&params(&[("spheres", floats(&[0.5, 0.0]))])).err().unwrap();
    assert!(e.to_string().contains("spheres"), "{e}");
    let e = build(&params(&[("spheres", floats(&[0.0, 0.0, 0.1]))])).err().unwrap();
    assert!(e.to_string().contains("start"), "{e}");
    let e = build(&params(&[("boxes", floats(&[0.5, 0.0, 0.02, 1.0]))])).err().unwrap();
    assert!(e.to_string().contains("no solution"), "{e}");
    let e = build(&params(&[("hi", floats(&[1.1]))])).err().unwrap();
    assert!(e.to_string().contains("lo/hi"), "{e}");
}

/// Plays the unit to `t = 1.1 s` (1 ms steps) and returns the end point, the smallest
/// clearance to the sphere and the `d_sum` / `end_error` outputs.
fn play(extra: &[(&str, ParamValue)]) -> ([f64; 2], f64, f64, f64) {
    let mut unit = build(&params(extra)).unwrap();
    let cfg = InitConfig::at(Time(0));
    unit.enter_initialization(&cfg).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let (q, d, e) = (vr("q"), vr("d_sum"), vr("end_error"));
    let (mut out, mut fig) = ([0.0; 2], [0.0; 2]);
    let mut min_clear = f64::INFINITY;
    let step = Duration(1_000_000);
    let mut t = Time(0);
    for _ in 0..1100 {
        unit.do_step(t, step).unwrap();
        t += step;
        unit.get_f64(&[q], &mut out).unwrap();
        min_clear = min_clear.min(((out[0] - 0.5).powi(2) + (out[1] + 0.03).powi(2)).sqrt() - 0.12);
    }
    unit.get_f64(&[d, e], &mut fig).unwrap();
    (out, min_clear, fig[0], fig[1])
}

#[test]
fn potential_field_baseline_clears_the_sphere_but_costs_more_d_sum() {
    let (_, clear_lap, d_lap, e_lap) = play(&[]);
    let pf = [("method", ParamValue::Str("potential_field".into())), ("d0", ParamValue::Float(0.05))];
    let (end, clear_pf, d_pf, e_pf) = play(&pf);
    println!(
        "rrt_planner unit: d_sum Laplacian {d_lap:.3e} (clear {clear_lap:.4}), potential field {d_pf:.3e} (clear {clear_pf:.4}, end {end:?}, off by {e_pf:.4})"
    );
    assert_eq!(e_lap, 0.0);
    assert!(clear_pf > 0.0, "{clear_pf}");
    assert!(d_pf > d_lap, "{d_pf} vs {d_lap}");
    let e = build(&params(&[("method", ParamValue::Str("magic".into()))])).err().unwrap();
    assert!(e.to_string().contains("method"), "{e}");
}

#[test]
fn reach_veto_keeps_the_path_inside_the_sphere_or_names_itself() {
    // A reach sphere holding the whole detour changes nothing ...
    let (end, clear, _, _) = play(&[("reach", floats(&[0.5, 0.0, 0.8]))]);
    assert_eq!(end, [1.0, 0.0]);
    assert!(clear >= 0.01 - 1e-9, "{clear}");
    // ... one that leaves the goal out of reach vetoes every segment ending there.
    let e = build(&params(&[("reach", floats(&[0.0, 0.0, 0.9]))])).err().unwrap();
    assert!(e.to_string().contains("no solution"), "{e}");
    let e = build(&params(&[("reach", floats(&[0.5, 0.1]))])).err().unwrap();
    assert!(e.to_string().contains("reach"), "{e}");
    let e = build(&params(&[("delay", ParamValue::Float(f64::NAN))])).err().unwrap();
    assert!(e.to_string().contains("delay"), "{e}");
}

/// `track_gain`: with the measured end point held 1 cm below the plan's start (a sagging
/// servo), the correction integrates `track_gain` of the error per step, `target = q + c`, and
/// stops at `track_limit`; out-of-range values name their key.
#[test]
fn tracking_correction_integrates_the_sag_up_to_its_limit() {
    let mut unit = build(&params(&[
        ("track_gain", ParamValue::Float(0.1)),
        ("track_limit", ParamValue::Float(0.05)),
        ("delay", ParamValue::Float(10.0)),
    ]))
    .unwrap();
    unit.enter_initialization(&InitConfig::at(Time(0))).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let (q, measured, target, correction) = (vr("q"), vr("measured"), vr("target"), vr("correction"));
    let mut start = [0.0; 2];
    unit.get_f64(&[q], &mut start).unwrap();
    let (mut t, mut c) = ([0.0; 2], [0.0; 2]);
    unit.get_f64(&[target], &mut t).unwrap();
    assert_eq!(t, start, "no correction before the first step");
    let step = Duration(10_000_000);
    for k in 0..3u64 {
        unit.set_f64(&[measured], &[start[0], start[1] - 0.01]).unwrap();
        unit.do_step(Time(k * step.0), step).unwrap();
    }
    unit.get_f64(&[correction], &mut c).unwrap();
    unit.get_f64(&[target], &mut t).unwrap();
    assert!((c[1] - 3.0 * 0.1 * 0.01).abs() < 1e-12 && c[0].abs() < 1e-12, "{c:?}");
    assert!((t[1] - (start[1] + c[1])).abs() < 1e-12, "{t:?}");
    for k in 3..200u64 {
        unit.set_f64(&[measured], &[start[0], start[1] - 0.1]).unwrap();
        unit.do_step(Time(k * step.0), step).unwrap();
    }
    unit.get_f64(&[correction], &mut c).unwrap();
    assert!((c[1] - 0.05).abs() < 1e-12, "clipped to track_limit: {c:?}");
    for (key, v) in [("track_gain", 1.5), ("track_gain", -0.1), ("track_limit", 0.0)] {
        let e = build(&params(&[(key, ParamValue::Float(v))])).err().unwrap();
        assert!(e.to_string().contains(key), "{e}");
    }
}
