//! The avoider deforms its path around a sphere that moves onto it, keeps the ends, and
//! rejects a bad sphere input naming it.

use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time};

use super::build;

fn floats(v: &[f64]) -> ParamValue {
    ParamValue::Array(v.iter().map(|&x| ParamValue::Float(x)).collect())
}

fn reference_csv() -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mimic-reactive-avoider-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // one file per call: the tests run in parallel threads of one process, and a shared file
    // could be read while another test truncates it
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("line-{k}.csv"));
    let mut s = String::from("t,x,y\n");
    for i in 0..101 {
        let t = i as f64 / 100.0;
        s.push_str(&format!("{},{},0\n", 2.0 * t, -1.0 + 2.0 * t));
    }
    std::fs::write(&path, s).unwrap();
    path
}

#[test]
fn path_bends_around_a_sphere_that_moves_onto_it() {
    let p = Params::from_pairs(&[
        ("reference", ParamValue::Str(reference_csv().display().to_string())),
        ("spheres", floats(&[0.0, 0.6, 0.15])),
    ]);
    let mut unit = build(&p).unwrap();
    let cfg = InitConfig { start: Time(0), stop: None, tolerance: None, early_return_allowed: false };
    unit.enter_initialization(&cfg).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let (spheres, clearance, q) = (vr("spheres"), vr("clearance"), vr("q"));
    let step = Duration(1_000_000);
    let mut t = Time(0);
    let mut c = [0.0];
    let mut out = [0.0; 2];
    for k in 0..3000 {
        // The sphere comes down from y = 0.6 to y = -0.02 during the first second, then stays.
        let y = 0.6 - 0.62 * (k as f64 / 1000.0).min(1.0);
        unit.set_f64(&[spheres], &[0.0, y, 0.15]).unwrap();
        unit.do_step(t, step).unwrap();
        t = t + step;
    }
    unit.get_f64(&[clearance], &mut c).unwrap();
    unit.get_f64(&[q], &mut out).unwrap();
    println!("reactive_avoider: clearance after 3000 steps {:.4}, q at t = 3 s {out:?}", c[0]);
    assert!(c[0] >= 0.04, "clearance {}", c[0]);
    assert!((out[0] - 1.0).abs() < 1e-6 && out[1].abs() < 1e-6, "end kept: {out:?}");
    // Bad inputs: the store rejects NaN naming the variable; a radius <= 0 fails the step
    // naming the sphere.
    let e = unit.set_f64(&[spheres], &[0.0, f64::NAN, 0.15]).unwrap_err();
    assert!(format!("{e:?}").contains("spheres"), "{e:?}");
    unit.set_f64(&[spheres], &[0.0, 0.5, -0.1]).unwrap();
    let e = unit.do_step(t, step).unwrap_err();
    assert!(e.to_string().contains("sphere 0"), "{e}");
}

#[test]
fn bad_parameters_name_the_culprit() {
    let reference = ParamValue::Str(reference_csv().display().to_string());
    let e = build(&Params::from_pairs(&[("reference", reference.clone()), ("spheres", floats(&[0.0, 0.6]))]))
        .err()
        .unwrap();
    assert!(e.to_string().contains("spheres"), "{e}");
    let e = build(&Params::from_pairs(&[("reference", reference.clone()), ("spheres", floats(&[-1.0, 0.0, 0.1]))]))
        .err()
        .unwrap();
    assert!(e.to_string().contains("start"), "{e}");
    let e = build(&Params::from_pairs(&[("reference", reference), ("max_step", ParamValue::Float(-1.0))]))
        .err()
        .unwrap();
    assert!(e.to_string().contains("max_step"), "{e}");
}
