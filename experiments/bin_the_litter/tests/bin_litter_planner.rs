//! The `bin_litter_planner` on the committed demonstration: the multiresolution fit meets the
//! scene's grips, the force field clears the book, the cooperative scheme keeps the hands'
//! offset while the bag is held, and the adapted plan stays smooth.

use mimic_bin_the_litter::demo;
use mimic_bin_the_litter::plan::{Adaptation, LteSettings, Scene, bin_clearance, plan};
use mimic_lte::multires::{Reconstruction, RotationInterp};
use mimic_plan::field::FieldParams;
use std::path::PathBuf;

fn scene() -> Scene {
    Scene {
        l_start: [0.087, 0.226, 0.692],
        r_start: [0.087, -0.226, 0.692],
        handle_stand: [0.24, 0.40, 0.80],
        handle_table: [0.42, 0.0, 1.00],
        bag_l: [0.37, -0.09, 0.80],
        bag_r: [0.37, -0.29, 0.80],
        dump_l: [0.45, 0.10, 1.06],
        dump_r: [0.45, -0.10, 1.06],
        bin_offset: [0.0065, 0.0, -0.217],
        bin_half: [0.113, 0.09, 0.107],
        book_center: [0.40, 0.23, 0.735],
        book_half: [0.07, 0.07, 0.015],
    }
}

fn settings() -> LteSettings {
    LteSettings {
        support_points: 50,
        reconstruction: Reconstruction::Laplacian(RotationInterp::Slerp),
        omega: 1e6,
        omega_c: 1e4,
        smoothing: 0.025,
        field: FieldParams {
            alpha: 0.001,
            beta: 0.001,
            gamma: 3.0,
            phi: 0.001,
            epsilon: None,
            zeta: 0.0,
            omega: 1e6,
            margin: 0.03,
            influence: 0.10,
            max_step: 0.15,
            iterations: 3000,
            tolerance: 1e-7,
            segment_distance: false,
        },
    }
}

fn at(p: &[f64], i: usize) -> [f64; 3] {
    [p[3 * i], p[3 * i + 1], p[3 * i + 2]]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[test]
fn plans_meet_the_scene_clear_the_book_and_keep_the_hand_offset() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/data/bin_litter_demo.csv");
    let d = demo::read(&path).expect("demonstration");
    let s = scene();
    let ad = Adaptation { bag_raise: 0.40, book: true };
    let p = plan(&d, &s, &ad, &settings()).expect("plans");
    let k = d.keys;
    // the demonstration is in the demonstrator's frame: the fit moves the grasps by cm
    let raw = dist(at(&d.hands[0], k.grasp_bin), s.handle_stand);
    let fit = dist(at(&p.imitation[0], k.grasp_bin), s.handle_stand);
    println!("bin grasp: demonstration {raw:.3} m off, fitted {fit:.1e} m");
    assert!(raw > 0.05 && fit < 1e-4);
    let raised = [s.bag_l[0], s.bag_l[1], s.bag_l[2] + 0.40];
    assert!(dist(at(&p.adapted[0], k.grasp_bag), raised) < 1e-4);
    // force field: the imitation's bin would touch the book, the adapted one clears it
    let (ci, ca) = p.planned_clearance;
    println!("bin-book clearance: imitation {ci:.3} m, adapted {ca:.3} m, {} field iterations", p.field_iterations);
    assert!(ci < 0.005 && ca > 0.005, "{ci} {ca}");
    assert_eq!(ca, bin_clearance(&s, &p.adapted[0], k.grasp_bin, k.release_bin));
    // cooperative scheme: the offset between the hands while the bag is held
    let mut dev: f64 = 0.0;
    for i in k.grasp_bag..=k.release_bag {
        let (a, b) = (at(&p.adapted[0], i), at(&p.adapted[1], i));
        let (c, e) = (at(&p.imitation[0], i), at(&p.imitation[1], i));
        for j in 0..3 {
            dev = dev.max(((a[j] - b[j]) - (c[j] - e[j])).abs());
        }
    }
    println!("hand offset deviation while holding the bag: {dev:.1e} m");
    assert!(dev < 1e-3, "{dev}");
    // continuous acceleration: the smoothing pass removes the spikes at the splices and pins
    let [l0, r0, l1, r1] = p.peak_acceleration;
    println!("peak planned acceleration (demonstration time): left {l0:.2} -> {l1:.2}, right {r0:.2} -> {r1:.2} m/s^2");
    assert!(l1 < 0.5 * l0 && r1 <= r0, "{:?}", p.peak_acceleration);
    // smoothness: the largest change between samples stays small (no jumps at the splices)
    let dt = d.times[1] - d.times[0];
    for h in 0..2 {
        let n = d.times.len();
        let vmax = (1..n).map(|i| dist(at(&p.adapted[h], i), at(&p.adapted[h], i - 1)) / dt).fold(0.0, f64::max);
        println!("hand {h}: peak planned speed {vmax:.2} m/s");
        assert!(vmax < 2.0);
    }
}

#[test]
fn bad_demonstrations_are_refused_with_the_reason() {
    assert!(demo::parse("t,x\n0,1\n").unwrap_err().contains("header"));
    let mut text = String::from("t,lx,ly,lz,rx,ry,rz,phase\n");
    for i in 0..20 {
        text.push_str(&format!("{},0,0,0,0,0,0,0\n", i as f64 * 0.005));
    }
    assert!(demo::parse(&text).unwrap_err().contains("no phase 1"));
    let nan = text.replace("0.005,0,0,0", "0.005,NaN,0,0");
    assert!(demo::parse(&nan).unwrap_err().contains("not finite"));
}
