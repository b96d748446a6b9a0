//! The avoider deforms its path around a sphere, a box, a capsule and a convex mesh that move
//! onto it, keeps its clearance (checked independently with parry3d on the whole path) and
//! the ends, and rejects bad obstacle inputs and parameters naming them.

use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time, Unit};
use mimic_plan::collide::ParryScene;

use super::{build, build_avoider};

fn floats(v: &[f64]) -> ParamValue {
    ParamValue::Array(v.iter().map(|&x| ParamValue::Float(x)).collect())
}

fn reference_csv() -> std::path::PathBuf {
    reference_csv_dim(2)
}

/// A straight 101-sample reference from x = -1 to 1 over 2 s (y = z = 0) in `m` dimensions.
fn reference_csv_dim(m: usize) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mimic-reactive-avoider-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // one file per call: the tests run in parallel threads of one process, and a shared file
    // could be read while another test truncates it
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = dir.join(format!("line-{k}.csv"));
    let mut s = String::from(if m == 3 { "t,x,y,z\n" } else { "t,x,y\n" });
    for i in 0..101 {
        let t = i as f64 / 100.0;
        let zeros = if m == 3 { "0,0" } else { "0" };
        s.push_str(&format!("{},{},{zeros}\n", 2.0 * t, -1.0 + 2.0 * t));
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
    let cfg = InitConfig::at(Time(0));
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
        t += step;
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
    let e = build(&Params::from_pairs(&[("reference", reference.clone()), ("spheres", floats(&[0.0, 0.6]))])).err().unwrap();
    assert!(e.to_string().contains("spheres"), "{e}");
    let e = build(&Params::from_pairs(&[("reference", reference.clone()), ("spheres", floats(&[-1.0, 0.0, 0.1]))])).err().unwrap();
    assert!(e.to_string().contains("start"), "{e}");
    let e = build(&Params::from_pairs(&[("reference", reference), ("max_step", ParamValue::Float(-1.0))])).err().unwrap();
    assert!(e.to_string().contains("max_step"), "{e}");
}

/// Runs 3000 steps of 1 ms while `record(y)` (the obstacle's input with its height `y`) comes
/// down from `y = 0.6` to `y_end` during the first second; returns the unit's clearance output,
/// the parry3d clearance of the whole deformed path and the path's end point.
fn bend_around(m: usize, params: &[(&str, ParamValue)], input: &str, record: impl Fn(f64) -> Vec<f64>, y_end: f64) -> (f64, f64, Vec<f64>) {
    let mut pairs = vec![("reference", ParamValue::Str(reference_csv_dim(m).display().to_string()))];
    pairs.extend(params.iter().cloned());
    let mut unit = build_avoider(&Params::from_pairs(&pairs)).unwrap();
    let cfg = InitConfig::at(Time(0));
    unit.enter_initialization(&cfg).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let (obstacle, clearance) = (vr(input), vr("clearance"));
    let step = Duration(1_000_000);
    let mut t = Time(0);
    for k in 0..3000 {
        let y = 0.6 + (y_end - 0.6) * (k as f64 / 1000.0).min(1.0);
        unit.set_f64(&[obstacle], &record(y)).unwrap();
        unit.do_step(t, step).unwrap();
        t += step;
    }
    let mut c = [0.0];
    unit.get_f64(&[clearance], &mut c).unwrap();
    let parry = ParryScene::new(unit.obstacles(), m).unwrap().clearance(unit.path());
    let end = unit.path()[100 * m..].to_vec();
    (c[0], parry, end)
}

fn check_clear(name: &str, (c, parry, end): (f64, f64, Vec<f64>)) {
    println!("reactive_avoider {name}: clearance after 3000 steps {c:.4} (parry3d {parry:.4}), end {end:?}");
    // margin 0.05; the field's equilibrium sits at margin + influence = 0.15
    assert!(c >= 0.04, "{name}: clearance {c}");
    assert!(parry >= 0.04, "{name}: parry3d clearance {parry}");
    assert!((parry - c.max(0.0)).abs() < 1e-3, "{name}: unit {c} vs parry {parry}");
    assert!((end[0] - 1.0).abs() < 1e-9 && end[1..].iter().all(|v| v.abs() < 1e-9), "{name}: end {end:?}");
}

#[test]
fn path_keeps_clear_of_a_moving_box() {
    let r = bend_around(2, &[("boxes", floats(&[0.0, 0.6, 0.12, 0.08]))], "boxes", |y| vec![0.1, y, 0.12, 0.08], 0.0);
    check_clear("box", r);
}

#[test]
fn path_keeps_clear_of_a_moving_capsule() {
    let r =
        bend_around(2, &[("capsules", floats(&[-0.15, 0.6, 0.15, 0.6, 0.06]))], "capsules", |y| vec![-0.15, y, 0.15, y - 0.05, 0.06], 0.02);
    check_clear("capsule", r);
}

#[test]
fn path_keeps_clear_of_a_moving_convex_mesh() {
    // an octahedron with half-diagonals 0.12 (x), 0.1 (y), 0.1 (z) around the origin, moved by
    // the `mesh_offsets` input from z = 0.6 down to z = -0.01 (the path is the x axis)
    let verts = [0.12, 0.0, 0.0, -0.12, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, -0.1];
    let r = bend_around(
        3,
        &[("mesh_vertices", floats(&verts)), ("mesh_counts", floats(&[6.0]))],
        "mesh_offsets",
        |z| vec![0.05, 0.01, z],
        -0.01,
    );
    check_clear("convex mesh", r);
}

#[test]
fn mixed_obstacles_and_bad_records_name_the_obstacle() {
    let p = Params::from_pairs(&[
        ("reference", ParamValue::Str(reference_csv().display().to_string())),
        ("spheres", floats(&[-0.5, 0.5, 0.1])),
        ("boxes", floats(&[0.5, 0.5, 0.1, 0.1])),
        ("capsules", floats(&[0.0, 0.4, 0.0, 0.6, 0.05])),
    ]);
    let mut unit: Box<dyn Unit> = build(&p).unwrap();
    let cfg = InitConfig::at(Time(0));
    unit.enter_initialization(&cfg).unwrap();
    unit.exit_initialization().unwrap();
    let desc = unit.description().clone();
    let vr = |name: &str| desc.by_name(name).unwrap().vr;
    let step = Duration(1_000_000);
    unit.do_step(Time(0), step).unwrap();
    unit.set_f64(&[vr("boxes")], &[0.5, 0.5, 0.1, 0.0]).unwrap();
    let e = unit.do_step(Time(1_000_000), step).unwrap_err();
    assert!(e.to_string().contains("boxes input: box 0"), "{e}");
    unit.set_f64(&[vr("boxes")], &[0.5, 0.5, 0.1, 0.1]).unwrap();
    unit.set_f64(&[vr("capsules")], &[0.0, 0.4, 0.0, 0.6, -0.05]).unwrap();
    let e = unit.do_step(Time(1_000_000), step).unwrap_err();
    assert!(e.to_string().contains("capsules input: capsule 0"), "{e}");
    // parameters: record sizes, meshes in 2D, counts that do not add up, a flat mesh
    let reference = ParamValue::Str(reference_csv().display().to_string());
    let bad = |pairs: &[(&str, ParamValue)]| {
        let mut all = vec![("reference", reference.clone())];
        all.extend(pairs.iter().cloned());
        build(&Params::from_pairs(&all)).err().unwrap().to_string()
    };
    assert!(bad(&[("boxes", floats(&[0.0, 0.5, 0.1]))]).contains("boxes"));
    assert!(bad(&[("capsules", floats(&[0.0, 0.5, 0.1, 0.5, 0.0]))]).contains("capsules"));
    assert!(bad(&[("mesh_vertices", floats(&[0.0; 12]))]).contains("3D"));
    let e3 = |pairs: &[(&str, ParamValue)]| {
        let mut all = vec![("reference", ParamValue::Str(reference_csv_dim(3).display().to_string()))];
        all.extend(pairs.iter().cloned());
        build(&Params::from_pairs(&all)).err().unwrap().to_string()
    };
    let tet = [0.0, 0.5, 0.0, 0.1, 0.5, 0.0, 0.0, 0.6, 0.0, 0.0, 0.5, 0.1];
    assert!(e3(&[("mesh_vertices", floats(&tet)), ("mesh_counts", floats(&[5.0]))]).contains("mesh_counts"));
    let flat = [0.0, 0.5, 0.0, 0.1, 0.5, 0.0, 0.0, 0.6, 0.0, 0.1, 0.6, 0.0];
    assert!(e3(&[("mesh_vertices", floats(&flat))]).contains("mesh 0"));
}
