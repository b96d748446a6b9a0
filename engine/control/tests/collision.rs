//! Collision avoidance as an IK level: closest points, the row against finite differences of
//! the distance, and the humanoid's forearms kept apart while the hands cross over.
mod common;
use common::model;
use mimic_control::ControlError;
use mimic_control::collision::{CollisionAvoidance, closest_points};
use mimic_control::ik::{Ik, IkParams, Task, integrate};
use nalgebra::Vector3;

#[test]
fn closest_points_match_dense_sampling() {
    let mut worst: f64 = 0.0;
    for k in 0..200 {
        let f = |i: usize| ((k * 7 + i) as f64 * 0.731).sin();
        let (p1, q1) = (Vector3::new(f(0), f(1), f(2)), Vector3::new(f(3), f(4), f(5)));
        let (p2, q2) = (Vector3::new(f(6), f(7), f(8)), Vector3::new(f(9), f(10), f(11)));
        let (a, b) = closest_points(&p1, &q1, &p2, &q2);
        let d = (a - b).norm();
        let mut best = f64::INFINITY;
        for i in 0..=200 {
            for j in 0..=200 {
                let x = p1 + (q1 - p1) * (i as f64 / 200.0);
                let y = p2 + (q2 - p2) * (j as f64 / 200.0);
                best = best.min((x - y).norm());
            }
        }
        assert!(d <= best + 1e-12, "closest points not closest: {d} > {best}");
        worst = worst.max(best - d);
    }
    println!("closest points vs 201 x 201 sampling of 200 segment pairs: sampling at most {worst:.1e} above");
    assert!(worst < 0.02);
}

fn setup() -> (mimic_kin::Model, CollisionAvoidance) {
    let m = model("hrp4.xml");
    let g = |n: &str| m.geom_id(n).unwrap();
    let ca = CollisionAvoidance {
        pairs: vec![
            (g("l_forearm_geom"), g("r_forearm_geom")),
            (g("l_upper_arm_geom"), g("r_forearm_geom")),
            (g("r_upper_arm_geom"), g("l_forearm_geom")),
        ],
        d_act: 0.05,
        gain: 0.5,
    };
    (m, ca)
}

fn forearm_gap(m: &mimic_kin::Model, ca: &CollisionAvoidance, q: &[f64]) -> f64 {
    let mut ws = m.workspace();
    m.forward(q, &mut ws).unwrap();
    (0..ca.pairs.len()).map(|i| ca.distance(m, &ws, i).unwrap()).fold(f64::INFINITY, f64::min)
}

/// Hands cross over: the left hand to the right of the right one (forearms would collide).
fn run(collision: bool) -> (f64, f64, f64) {
    let (m, ca) = setup();
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let lp = *ws.site_position(site("l_sole"));
    let rp = *ws.site_position(site("r_sole"));
    let (lr, rr) = (ws.site_rotation(site("l_sole")), ws.site_rotation(site("r_sole")));
    let levels = vec![
        vec![
            Task::position(site("l_sole"), lp),
            Task::orientation(site("l_sole"), lr),
            Task::position(site("r_sole"), rp),
            Task::orientation(site("r_sole"), rr),
        ],
        vec![Task::position(site("l_hand"), Vector3::new(0.30, -0.12, 1.0)), Task::position(site("r_hand"), Vector3::new(0.30, 0.12, 1.0))],
    ];
    let p = IkParams { damping: 1e-4, max_step: 0.05, ..IkParams::default() };
    let mut ik = if collision { Ik::with_collision(&m, levels, p, 1, ca.clone()).unwrap() } else { Ik::new(&m, levels, p).unwrap() };
    let mut dq = vec![0.0; m.nv];
    let mut min_gap = f64::INFINITY;
    for _ in 0..150 {
        ik.step(&m, &q, &mut dq).unwrap();
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        min_gap = min_gap.min(forearm_gap(&m, &ca, &q));
    }
    m.forward(&q, &mut ws).unwrap();
    let foot = (ws.site_position(site("l_sole")) - lp).norm().max((ws.site_position(site("r_sole")) - rp).norm());
    let hand = (ws.site_position(site("l_hand")) - Vector3::new(0.30, -0.12, 1.0)).norm();
    (min_gap, foot, hand)
}

#[test]
fn collision_level_keeps_the_forearms_apart() {
    let (gap0, foot0, hand0) = run(false);
    let (gap1, foot1, hand1) = run(true);
    println!("hands crossing, no collision level: min arm gap {gap0:.4} m, feet moved {foot0:.1e} m, left hand off {hand0:.4} m");
    println!("hands crossing, collision level 2 of 3: min arm gap {gap1:.4} m, feet moved {foot1:.1e} m, left hand off {hand1:.4} m");
    assert!(gap0 < 0.0, "without avoidance the arms interpenetrate: {gap0}");
    assert!(gap1 > -0.005, "the collision level keeps them (nearly) apart: {gap1}");
    assert!(foot1 < 1e-6, "the feet (level 1) stay: {foot1}");
    // here the arms find a way around each other: the hands still reach their targets
    assert!(hand1 < 0.05, "{hand1}");
}

#[test]
fn collision_row_matches_finite_differences_of_the_distance() {
    let (m, ca) = setup();
    // a configuration with the forearms close: from the crossing run without avoidance
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ik = Ik::new(
        &m,
        vec![vec![
            Task::position(site("l_hand"), Vector3::new(0.30, -0.02, 1.0)),
            Task::position(site("r_hand"), Vector3::new(0.30, 0.02, 1.0)),
        ]],
        IkParams { damping: 1e-4, max_step: 0.05, ..IkParams::default() },
    )
    .unwrap();
    let mut dq = vec![0.0; m.nv];
    let mut ws = m.workspace();
    let mut found = false;
    for _ in 0..200 {
        ik.step(&m, &q, &mut dq).unwrap();
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        m.forward(&q, &mut ws).unwrap();
        let d = ca.distance(&m, &ws, 0).unwrap();
        if d > 0.005 && d < 0.04 {
            found = true;
            break;
        }
    }
    assert!(found, "the forearms come within the activation distance");
    let mut col = Ik::with_collision(&m, vec![vec![Task::com(Vector3::zeros())]], IkParams::default(), 0, ca.clone()).unwrap();
    col.step(&m, &q, &mut dq).unwrap();
    let (j, _) = col.level_system(0);
    let v: Vec<f64> = (0..m.nv).map(|i| ((i * 13) as f64).sin() * 0.3).collect();
    let h = 1e-6;
    let (mut qp, mut qm) = (q.clone(), q.clone());
    integrate(&m, &mut qp, &v, h).unwrap();
    integrate(&m, &mut qm, &v, -h).unwrap();
    let dd = |qq: &[f64]| {
        let mut w = m.workspace();
        m.forward(qq, &mut w).unwrap();
        ca.distance(&m, &w, 0).unwrap()
    };
    let fd = (dd(&qp) - dd(&qm)) / (2.0 * h);
    let an: f64 = (0..m.nv).map(|c| j[(0, c)] * v[c]).sum();
    println!("collision row vs central difference of the distance: {an:.9} vs {fd:.9}");
    assert!((an - fd).abs() < 1e-6 * fd.abs().max(1.0));
}

#[test]
fn non_capsule_geoms_are_refused() {
    let m = model("hrp4.xml");
    let boxy = (0..m.geoms.len()).find(|&g| matches!(m.geoms[g].shape, mimic_kin::Shape::Box { .. })).map(mimic_kin::GeomId);
    if let Some(b) = boxy {
        let ca = CollisionAvoidance { pairs: vec![(b, b)], d_act: 0.05, gain: 0.5 };
        assert!(matches!(ca.validate(&m), Err(ControlError::Parameter(_))));
    }
    let (m, mut ca) = setup();
    ca.d_act = 0.0;
    assert!(matches!(ca.validate(&m), Err(ControlError::Parameter(_))));
    ca.d_act = 0.05;
    ca.pairs.clear();
    assert!(matches!(ca.validate(&m), Err(ControlError::Parameter(_))));
}
