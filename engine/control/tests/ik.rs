mod common;
use common::{jdq, model, norm};
use mimic_control::ControlError;
use mimic_control::ik::{Ik, IkParams, Prioritization, Task, orientation_error};
use mimic_kin::{BodyId, Model};
use nalgebra::{Matrix3, Vector3};

const XY: [bool; 3] = [true, true, false];

fn fk_site(m: &Model, q: &[f64], site: &str) -> (Vector3<f64>, Matrix3<f64>) {
    let mut ws = m.workspace();
    m.forward(q, &mut ws).unwrap();
    let s = m.site_id(site).unwrap();
    (*ws.site_position(s), ws.site_rotation(s))
}

#[test]
fn planar_converges_to_reachable_target() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let (target, _) = fk_site(&m, &[0.7, -1.1, 0.6], "p3_ee");
    let mut ik = Ik::new(&m, vec![vec![Task::position(ee, target).axes(XY)]], IkParams::default()).unwrap();
    let mut q = vec![0.2, 0.5, 0.3];
    let mut dq = vec![0.0; 3];
    let it = ik.solve(&m, &mut q, &mut dq, 100, 1e-10).unwrap();
    println!("planar: {it} iterations, error {:.2e}", ik.report(0).error);
    assert!(it < 100 && ik.report(0).error < 1e-10);
}

#[test]
fn iiwa_converges_to_reachable_pose() {
    let m = model("iiwa7.xml");
    let tcp = m.site_id("iiwa_tcp").unwrap();
    let (p, r) = fk_site(&m, &[0.5, 0.7, -0.4, -1.2, 0.3, 0.8, 0.2], "iiwa_tcp");
    let levels = vec![vec![Task::position(tcp, p), Task::orientation(tcp, r)]];
    let mut ik = Ik::new(&m, levels, IkParams::default()).unwrap();
    let mut q = vec![0.1, 0.4, 0.0, -0.8, 0.0, 0.5, 0.0];
    let mut dq = vec![0.0; 7];
    let it = ik.solve(&m, &mut q, &mut dq, 200, 1e-10).unwrap();
    let (p2, r2) = fk_site(&m, &q, "iiwa_tcp");
    println!("iiwa: {it} iterations, pos {:.2e}, rot {:.2e}", (p2 - p).norm(), orientation_error(&r, &r2).norm());
    assert!(it < 200 && (p2 - p).norm() < 1e-9 && orientation_error(&r, &r2).norm() < 1e-9);
}

/// Level-1 velocity `J1 dq` with and without lower levels.
fn priority_check(m: &Model, q: &[f64], levels: Vec<Vec<Task>>, params: IkParams) -> (f64, f64, f64) {
    let nv = m.nv;
    let mut full = Ik::new(m, levels.clone(), params.clone()).unwrap();
    let mut solo = Ik::new(m, vec![levels[0].clone()], params).unwrap();
    let (mut dq_full, mut dq_solo) = (vec![0.0; nv], vec![0.0; nv]);
    full.step(m, q, &mut dq_full).unwrap();
    solo.step(m, q, &mut dq_solo).unwrap();
    let j1 = full.level_system(0).0;
    let (a, b) = (jdq(j1, &dq_full), jdq(j1, &dq_solo));
    let diff = a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    let dd: Vec<f64> = dq_full.iter().zip(&dq_solo).map(|(x, y)| x - y).collect();
    (diff, (full.report(0).residual - solo.report(0).residual).abs(), norm(&dd))
}

#[test]
fn planar_lower_priority_does_not_disturb_higher() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let levels = vec![
        vec![Task::position(ee, Vector3::new(0.4, 0.35, 0.0)).axes(XY)],
        vec![Task::com(Vector3::new(-0.3, 0.2, 0.0)).axes(XY).gain(5.0)],
    ];
    for params in [
        IkParams { joint_limits: false, ..IkParams::default() },
        IkParams { damping: 0.05, joint_limits: false, ..IkParams::default() },
        IkParams { joint_limits: false, prioritization: Prioritization::Projected, ..IkParams::default() },
    ] {
        let (diff, res, moved) = priority_check(&m, &[0.3, 0.9, -0.4], levels.clone(), params);
        println!("planar priority: |J1 dq - J1 dq_solo| = {diff:.1e}, residual diff {res:.1e}, dq change {moved:.3}");
        assert!(diff < 1e-9 && res < 1e-9);
        assert!(moved > 1e-3, "the lower task must act in the null space");
    }
}

#[test]
fn iiwa_three_levels_strict_priority() {
    let m = model("iiwa7.xml");
    let tcp = m.site_id("iiwa_tcp").unwrap();
    let fl = m.site_id("iiwa_flange").unwrap();
    let q = [0.3, 0.6, -0.2, -1.0, 0.4, 0.7, 0.1];
    let rot = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    let levels = vec![
        vec![Task::position(tcp, Vector3::new(0.5, 0.2, 0.6))],
        vec![Task::orientation(tcp, rot)],
        vec![Task::com(Vector3::new(0.3, 0.3, 0.3)), Task::position(fl, Vector3::new(0.0, 0.0, 1.5))],
    ];
    let p = IkParams { joint_limits: false, ..IkParams::default() };
    let (diff, res, moved) = priority_check(&m, &q, levels.clone(), p.clone());
    println!("iiwa priority level 1: {diff:.1e} {res:.1e} dq change {moved:.3}");
    assert!(diff < 1e-9 && res < 1e-9 && moved > 1e-3);
    let pp = IkParams { prioritization: Prioritization::Projected, ..p.clone() };
    let (diff, res, moved) = priority_check(&m, &q, levels.clone(), pp);
    println!("iiwa priority level 1, projected variant: {diff:.1e} {res:.1e} dq change {moved:.3}");
    assert!(diff < 1e-9 && res < 1e-9 && moved > 1e-3);
    // Level 2 is unaffected by level 3: compare the first two levels against all three.
    let (mut a, mut b) = (vec![0.0; 7], vec![0.0; 7]);
    let mut two = Ik::new(&m, levels[..2].to_vec(), p.clone()).unwrap();
    let mut three = Ik::new(&m, levels, p).unwrap();
    two.step(&m, &q, &mut a).unwrap();
    three.step(&m, &q, &mut b).unwrap();
    let j2 = three.level_system(1).0;
    let d = jdq(j2, &a).iter().zip(jdq(j2, &b)).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    println!("iiwa priority level 2 vs level 3: {d:.1e}");
    assert!(d < 1e-9);
}

#[test]
fn damping_bounds_joint_speed_at_singularity() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let target = Vector3::new(1.2, 0.05, 0.0); // out of reach, arm stretched
    let q = [0.0, 1e-4, 0.0];
    let mut peak = Vec::new();
    for lambda in [1e-10, 1e-4, 1e-2, 1e-1] {
        let p = IkParams { damping: lambda, joint_limits: false, ..IkParams::default() };
        let mut ik = Ik::new(&m, vec![vec![Task::position(ee, target).axes(XY)]], p).unwrap();
        let mut dq = vec![0.0; 3];
        ik.step(&m, &q, &mut dq).unwrap();
        let xdot = norm(ik.level_system(0).1);
        let bound = xdot / (2.0 * lambda.sqrt());
        println!("DLS lambda {lambda:.0e}: |dq| = {:.3e}, bound |xdot|/(2 sqrt(lambda)) = {bound:.3e}", norm(&dq));
        assert!(norm(&dq) <= bound * (1.0 + 1e-9));
        peak.push(norm(&dq));
    }
    assert!(peak[0] > 100.0 * peak[3]);
}

#[test]
fn adaptive_damping_zero_error_far_bounded_near() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let p = IkParams { damping: 0.0, w0: 0.05, w1: 0.1, joint_limits: false, ..IkParams::default() };
    let levels = vec![vec![Task::position(ee, Vector3::new(1.2, 0.05, 0.0)).axes(XY)]];
    let mut ik = Ik::new(&m, levels, p).unwrap();
    let mut dq = vec![0.0; 3];
    // far from singularity: (3.6) gives Wq = 0, zero velocity residual
    ik.step(&m, &[0.3, 1.2, 0.5], &mut dq).unwrap();
    let (w_far, r_far) = (ik.report(0).manipulability, ik.report(0).residual);
    ik.step(&m, &[0.0, 1e-4, 0.0], &mut dq).unwrap();
    let (w_near, n_near) = (ik.report(0).manipulability, norm(&dq));
    println!("WDLS (3.6): far w = {w_far:.3} residual {r_far:.1e}; near w = {w_near:.1e} |dq| = {n_near:.3}");
    assert!(w_far > 0.05 && r_far < 1e-9);
    assert!(w_near < 1e-3 && n_near < 5.0);
}

#[test]
fn joint_limits_are_respected() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let limits: Vec<_> = m.joint_limits().collect();
    assert_eq!(limits.len(), 3);
    let levels = vec![vec![Task::position(ee, Vector3::new(0.05, 0.02, 0.0)).axes(XY).gain(0.5)]];
    let mut ik = Ik::new(&m, levels.clone(), IkParams::default()).unwrap();
    let mut free = Ik::new(&m, levels, IkParams { joint_limits: false, ..IkParams::default() }).unwrap();
    let (mut q, mut qf) = (vec![0.3, 2.0, 1.5], vec![0.3, 2.0, 1.5]);
    let mut dq = vec![0.0; 3];
    let mut violated_free = false;
    for _ in 0..200 {
        ik.step(&m, &q, &mut dq).unwrap();
        for (a, d) in q.iter_mut().zip(&dq) {
            *a += d;
        }
        for (j, lo, hi) in &limits {
            let a = m.joints[j.0].qpos_adr;
            assert!(q[a] >= lo - 1e-12 && q[a] <= hi + 1e-12, "joint {a} at {}", q[a]);
        }
        free.step(&m, &qf, &mut dq).unwrap();
        for (a, d) in qf.iter_mut().zip(&dq) {
            *a += d;
        }
        violated_free |= limits.iter().any(|(j, lo, hi)| {
            let a = m.joints[j.0].qpos_adr;
            qf[a] < *lo || qf[a] > *hi
        });
    }
    println!("limits: final error {:.2e} with limits, q = {q:?}; free solver left the range: {violated_free}", ik.report(0).error);
    assert!(violated_free, "the target must need a joint beyond its range");
}

#[test]
fn task_jacobians_match_finite_differences() {
    let m = model("iiwa7.xml");
    let tcp = m.site_id("iiwa_tcp").unwrap();
    let q0 = [0.3, 0.6, -0.2, -1.0, 0.4, 0.7, 0.1];
    let (_, r0) = fk_site(&m, &q0, "iiwa_tcp");
    let levels = vec![
        vec![Task::position(tcp, Vector3::new(0.5, 0.2, 0.6))],
        vec![Task::orientation(tcp, r0)],
        vec![Task::com(Vector3::new(0.1, 0.0, 0.3))],
    ];
    let mut ik = Ik::new(&m, levels, IkParams::default()).unwrap();
    let mut dq = vec![0.0; 7];
    ik.step(&m, &q0, &mut dq).unwrap();
    let j: Vec<_> = (0..3).map(|l| ik.level_system(l).0.clone()).collect();
    let err = |q: &[f64]| -> Vec<f64> {
        let mut ws = m.workspace();
        m.forward(q, &mut ws).unwrap();
        let mut e: Vec<f64> = (Vector3::new(0.5, 0.2, 0.6) - ws.site_position(tcp)).iter().copied().collect();
        e.extend(orientation_error(&r0, &ws.site_rotation(tcp)).iter());
        e.extend((Vector3::new(0.1, 0.0, 0.3) - ws.subtree_com(BodyId(0))).iter());
        e
    };
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for c in 0..7 {
        let (mut qp, mut qm) = (q0, q0);
        qp[c] += h;
        qm[c] -= h;
        let (ep, em) = (err(&qp), err(&qm));
        for r in 0..9 {
            let fd = -(ep[r] - em[r]) / (2.0 * h); // d e / d q = -J
            let d = (fd - j[r / 3][(r % 3, c)]).abs();
            worst = worst.max(d);
        }
    }
    println!("task Jacobians vs central differences: max diff {worst:.1e}");
    assert!(worst < 1e-8);
}

#[test]
fn bad_input_is_an_error() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let t = || vec![vec![Task::position(ee, Vector3::new(0.3, 0.3, 0.0)).axes(XY)]];
    let mut ik = Ik::new(&m, t(), IkParams::default()).unwrap();
    let mut dq = vec![0.0; 3];
    assert!(matches!(ik.step(&m, &[0.0; 3], &mut [0.0; 2]), Err(ControlError::Dimension { .. })));
    assert!(matches!(ik.step(&m, &[f64::NAN, 0.0, 0.0], &mut dq), Err(ControlError::NonFinite(_))));
    assert!(ik.step(&m, &[0.0; 2], &mut dq).is_err());
    let bad = IkParams { joint_weights: vec![1.0; 2], ..IkParams::default() };
    assert!(matches!(Ik::new(&m, t(), bad), Err(ControlError::Dimension { .. })));
    assert!(Ik::new(&m, vec![vec![]], IkParams::default()).is_err());
    ik.task_mut(0, 0).kind = mimic_control::ik::TaskKind::Position { site: ee, target: Vector3::new(f64::NAN, 0.0, 0.0) };
    assert!(matches!(ik.step(&m, &[0.0; 3], &mut dq), Err(ControlError::NonFinite(_))));
}

#[test]
fn humanoid_feet_com_hands_strict_priority() {
    let m = model("hrp4.xml");
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    for (i, x) in q.iter_mut().enumerate().skip(7) {
        *x += 0.1 * ((i as f64) * 1.3).sin();
    }
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let (lp, lr) = (*ws.site_position(site("l_sole")), ws.site_rotation(site("l_sole")));
    let (rp, rr) = (*ws.site_position(site("r_sole")), ws.site_rotation(site("r_sole")));
    let levels = vec![
        vec![
            Task::position(site("l_sole"), lp),
            Task::orientation(site("l_sole"), lr),
            Task::position(site("r_sole"), rp),
            Task::orientation(site("r_sole"), rr),
        ],
        vec![Task::com(Vector3::new(0.03, 0.0, 0.0)).axes(XY)],
        vec![Task::position(site("l_hand"), Vector3::new(0.4, 0.3, 1.0)), Task::position(site("r_hand"), Vector3::new(0.4, -0.3, 1.0))],
    ];
    let p = IkParams { joint_limits: false, damping: 1e-4, ..IkParams::default() };
    let (diff, res, moved) = priority_check(&m, &q, levels.clone(), p.clone());
    println!("hrp4 feet vs COM + hands: {diff:.1e} {res:.1e} dq change {moved:.3}");
    assert!(diff < 1e-9 && res < 1e-9 && moved > 1e-3);
    let (mut a, mut b) = (vec![0.0; m.nv], vec![0.0; m.nv]);
    let mut two = Ik::new(&m, levels[..2].to_vec(), p.clone()).unwrap();
    let mut three = Ik::new(&m, levels, p).unwrap();
    two.step(&m, &q, &mut a).unwrap();
    three.step(&m, &q, &mut b).unwrap();
    let j2 = three.level_system(1).0;
    let d = jdq(j2, &a).iter().zip(jdq(j2, &b)).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    println!("hrp4 COM vs hands: {d:.1e}");
    assert!(d < 1e-9);
}

#[test]
fn integrate_matches_the_jacobians_on_the_free_floating_humanoid() {
    let m = model("hrp4.xml");
    let hand = m.site_id("l_hand").unwrap();
    let q0 = m.qpos0.clone();
    let dq: Vec<f64> = (0..m.nv).map(|i| ((i * 7 + 3) as f64).sin()).collect();
    let mut ws = m.workspace();
    let (mut jp, mut jr) = (m.jacobian_buffer(), m.jacobian_buffer());
    m.forward(&q0, &mut ws).unwrap();
    m.site_jacobian(&ws, hand, &mut jp, &mut jr).unwrap();
    let v = &jp * nalgebra::DVector::from_vec(dq.clone());
    let w = &jr * nalgebra::DVector::from_vec(dq.clone());
    let h = 1e-6;
    let (mut qp, mut qm) = (q0.clone(), q0.clone());
    mimic_control::ik::integrate(&m, &mut qp, &dq, h).unwrap();
    mimic_control::ik::integrate(&m, &mut qm, &dq, -h).unwrap();
    m.forward(&qp, &mut ws).unwrap();
    let (pp, rp) = (*ws.site_position(hand), ws.site_rotation(hand));
    m.forward(&qm, &mut ws).unwrap();
    let (pm, rm) = (*ws.site_position(hand), ws.site_rotation(hand));
    let dv = ((pp - pm) / (2.0 * h) - v).amax();
    let dw = (orientation_error(&rp, &rm) / (2.0 * h) - w).amax();
    println!("integrate vs J on hrp4 (free base): linear {dv:.1e}, angular {dw:.1e}, |v| {:.2}", v.norm());
    assert!(dv < 1e-7 && dw < 1e-7);
}

#[test]
fn humanoid_reaches_with_feet_fixed() {
    let m = model("hrp4.xml");
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let (lp, lr) = fk_site(&m, &q, "l_sole");
    let (rp, rr) = fk_site(&m, &q, "r_sole");
    let (hand0, _) = fk_site(&m, &q, "l_hand");
    let target = hand0 + Vector3::new(0.15, 0.05, 0.2);
    let levels = vec![
        vec![
            Task::position(site("l_sole"), lp),
            Task::orientation(site("l_sole"), lr),
            Task::position(site("r_sole"), rp),
            Task::orientation(site("r_sole"), rr),
        ],
        vec![Task::position(site("l_hand"), target)],
    ];
    let mut ik = Ik::new(&m, levels, IkParams { damping: 1e-6, ..IkParams::default() }).unwrap();
    let mut dq = vec![0.0; m.nv];
    let it = ik.solve(&m, &mut q, &mut dq, 200, 1e-9).unwrap();
    let (lp2, _) = fk_site(&m, &q, "l_sole");
    let (h2, _) = fk_site(&m, &q, "l_hand");
    println!("hrp4 reach: {it} iterations, hand {:.1e} m, left foot moved {:.1e} m", (h2 - target).norm(), (lp2 - lp).norm());
    assert!(it < 200 && (h2 - target).norm() < 1e-8 && (lp2 - lp).norm() < 1e-8);
}

#[test]
fn unreachable_target_saturates_without_error() {
    let m = model("planar3.xml");
    let ee = m.site_id("p3_ee").unwrap();
    let levels = vec![vec![Task::position(ee, Vector3::new(3.0, 1.0, 0.0)).axes(XY)]];
    let p = IkParams { damping: 0.1, max_step: 0.1, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p).unwrap();
    let (mut q, mut dq) = (vec![0.3, 0.4, 0.2], vec![0.0; 3]);
    let it = ik.solve(&m, &mut q, &mut dq, 300, 1e-9).unwrap();
    let (p_end, _) = fk_site(&m, &q, "p3_ee");
    let reach = p_end.xy().norm();
    println!("unreachable: {it} iterations, distance left {:.4} m, reach {reach:.4} m, q = {q:?}", ik.report(0).error);
    assert_eq!(it, 300);
    assert!(q.iter().all(|x| x.is_finite()) && reach > 0.75, "stretched towards the target");
    assert!((q[0] - 1.0f64.atan2(3.0)).abs() < 0.05, "pointing at the target");
}
