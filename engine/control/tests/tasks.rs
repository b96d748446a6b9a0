//! The COM-in-support-polygon inequality and the imitation (cost gradient) task on the
//! humanoid: their Jacobians against central differences, the balance result, the imitation
//! following a demonstration below the other tasks without disturbing them, bad input.
mod common;
use common::{feet, higher_levels_change, jdq, model};
use mimic_control::ControlError;
use mimic_control::ik::{Ik, IkParams, Task, TaskKind, integrate};
use mimic_control::support::{convex_hull_ccw, edge_distance};
use mimic_kin::{BodyId, JointId, Model, Site, SiteId, Workspace};
use nalgebra::Vector3;

const XY: [bool; 3] = [true, true, false];

/// The four corners of both soles (the sole boxes' half sizes 0.112 x 0.065 m) as sites.
fn foot_corners(m: &mut Model) -> Vec<SiteId> {
    let mut out = Vec::new();
    for foot in ["l_sole", "r_sole"] {
        let base = m.sites[m.site_id(foot).unwrap().0].clone();
        for (i, (x, y)) in [(0.112, 0.065), (0.112, -0.065), (-0.112, -0.065), (-0.112, 0.065)].into_iter().enumerate() {
            m.sites.push(Site {
                name: Some(format!("{foot}#corner{i}")),
                body: base.body,
                pos: base.pos + base.quat * Vector3::new(x, y, 0.0),
                quat: base.quat,
            });
            out.push(SiteId(m.sites.len() - 1));
        }
    }
    out
}

/// Smallest signed distance of the COM ground projection to the support polygon's edges
/// (> 0 inside), computed independently of the IK (hull by brute force: an edge is a hull
/// edge when every point lies on its left).
fn com_margin(m: &Model, ws: &Workspace, corners: &[SiteId]) -> f64 {
    let pts: Vec<[f64; 2]> = corners
        .iter()
        .map(|s| {
            let p = ws.site_position(*s);
            [p.x, p.y]
        })
        .collect();
    let c = ws.subtree_com(BodyId(0));
    let mut best = f64::INFINITY;
    for i in 0..pts.len() {
        for j in 0..pts.len() {
            if i == j {
                continue;
            }
            let Some((_, n, _)) = edge_distance(pts[i], pts[j], [0.0, 0.0]) else {
                continue;
            };
            let side = |p: [f64; 2]| n[0] * (p[0] - pts[i][0]) + n[1] * (p[1] - pts[i][1]);
            if pts.iter().all(|p| side(*p) >= -1e-12) {
                best = best.min(side([c.x, c.y]));
            }
        }
    }
    let _ = m;
    best
}

#[test]
fn convex_hull_is_convex_and_contains_every_point() {
    let (mut order, mut hull) = (Vec::with_capacity(40), Vec::with_capacity(81));
    for k in 0..50 {
        let n = 3 + k % 30;
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let a = ((k * 31 + i * 7) as f64 * 0.913).sin();
                let b = ((k * 17 + i * 13) as f64 * 0.577).cos();
                [a, b]
            })
            .collect();
        let nh = convex_hull_ccw(&pts, &mut order, &mut hull);
        assert!(nh >= 3);
        for e in 0..nh {
            let (a, b) = (pts[hull[e]], pts[hull[(e + 1) % nh]]);
            for p in &pts {
                let (s, _, _) = edge_distance(a, b, *p).unwrap();
                assert!(s >= -1e-12, "point outside hull edge: {s}");
            }
        }
    }
}

#[test]
fn support_and_imitation_rows_match_finite_differences() {
    let mut m = model("hrp4.xml");
    let corners = foot_corners(&mut m);
    // a configuration with tilted feet, so that the edges move with q
    let mut q = m.qpos0.clone();
    for (i, x) in q.iter_mut().enumerate().skip(7) {
        *x += 0.15 * ((i as f64) * 1.7).sin();
    }
    let arm: Vec<JointId> = ["r_shoulder_pitch", "r_elbow", "neck_yaw", "l_knee"].iter().map(|n| m.joint_id(n).unwrap()).collect();
    let reference = vec![0.3, -0.5, 0.2, 0.4];
    let levels = vec![
        // band 10 m: every edge row active
        vec![Task::com_support(corners.clone(), 0.02, 10.0)],
        vec![Task::imitation(&m, &arm, reference.clone()).unwrap()],
    ];
    let mut ik = Ik::new(&m, levels, IkParams::default()).unwrap();
    let mut dq = vec![0.0; m.nv];
    ik.step(&m, &q, &mut dq).unwrap();
    let nh = ik.active_rows(0);
    assert!(nh >= 4, "{nh} hull edges");
    // the same hull edges, evaluated independently
    let hull_at = |q: &[f64]| -> (Vec<[f64; 2]>, [f64; 2]) {
        let mut ws = m.workspace();
        m.forward(q, &mut ws).unwrap();
        let pts = corners.iter().map(|s| [ws.site_position(*s).x, ws.site_position(*s).y]).collect();
        let c = ws.subtree_com(BodyId(0));
        (pts, [c.x, c.y])
    };
    let (pts0, _) = hull_at(&q);
    let (mut order, mut hull) = (Vec::new(), Vec::new());
    let nh0 = convex_hull_ccw(&pts0, &mut order, &mut hull);
    assert_eq!(nh0, nh);
    let cost = |q: &[f64]| -> f64 { arm.iter().zip(&reference).map(|(j, r)| (q[m.joints[j.0].qpos_adr] - r).powi(2)).sum::<f64>() * 0.5 };
    let v: Vec<f64> = (0..m.nv).map(|i| ((i as f64) * 0.37 + 0.1).cos()).collect();
    let h = 1e-6;
    let (mut qp, mut qm) = (q.clone(), q.clone());
    integrate(&m, &mut qp, &v, h).unwrap();
    integrate(&m, &mut qm, &v, -h).unwrap();
    let (pp, cp) = hull_at(&qp);
    let (pm, cm) = hull_at(&qm);
    let (j0, _) = ik.level_system(0);
    let jv = jdq(j0, &v);
    let mut worst: f64 = 0.0;
    for e in 0..nh {
        let (a, b) = (hull[e], hull[(e + 1) % nh]);
        let sp = edge_distance(pp[a], pp[b], cp).unwrap().0;
        let sm = edge_distance(pm[a], pm[b], cm).unwrap().0;
        let fd = (sp - sm) / (2.0 * h);
        worst = worst.max((fd - jv[e]).abs());
    }
    let (j1, _) = ik.level_system(1);
    let fd_c = (cost(&qp) - cost(&qm)) / (2.0 * h);
    let dc = jdq(j1, &v)[0];
    println!("COM support rows ({nh} edges, moving feet) vs central differences: max diff {worst:.1e}; imitation row {dc:.9} vs {fd_c:.9}");
    assert!(worst < 1e-8, "{worst}");
    assert!((dc - fd_c).abs() < 1e-8);
}

/// hrp4, feet held, hands far forward (out of reach): returns the smallest COM margin over
/// the run, the final one, the final hand error and the feet drift.
fn lean_forward(com_task: bool) -> (f64, f64, f64, f64, usize) {
    let mut m = model("hrp4.xml");
    let corners = foot_corners(&mut m);
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let feet0 = (*ws.site_position(site("l_sole")), *ws.site_position(site("r_sole")));
    let hands = [Vector3::new(0.9, 0.25, 0.7), Vector3::new(0.9, -0.25, 0.7)];
    let mut levels = vec![feet(&m, &ws)];
    if com_task {
        levels.push(vec![Task::com_support(corners.clone(), 0.03, 0.02)]);
    }
    levels.push(vec![Task::position(site("l_hand"), hands[0]), Task::position(site("r_hand"), hands[1])]);
    let p = IkParams { damping: 1e-4, max_step: 0.02, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p).unwrap();
    let mut dq = vec![0.0; m.nv];
    let (mut worst, mut active_steps) = (f64::INFINITY, 0);
    for _ in 0..400 {
        ik.step(&m, &q, &mut dq).unwrap();
        if com_task && ik.active_rows(1) > 0 {
            active_steps += 1;
        }
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        m.forward(&q, &mut ws).unwrap();
        worst = worst.min(com_margin(&m, &ws, &corners));
    }
    let last = com_margin(&m, &ws, &corners);
    let hand = (ws.site_position(site("l_hand")) - hands[0]).norm();
    let foot = (ws.site_position(site("l_sole")) - feet0.0).norm().max((ws.site_position(site("r_sole")) - feet0.1).norm());
    (worst, last, hand, foot, active_steps)
}

#[test]
fn com_stays_in_the_support_polygon_while_the_hands_pull_forward() {
    let (w0, l0, h0, f0, _) = lean_forward(false);
    let (w1, l1, h1, f1, act) = lean_forward(true);
    println!("hands pulling forward, no balance task: COM margin min {w0:.4} m, final {l0:.4} m, hand off {h0:.3} m, feet {f0:.1e} m");
    println!(
        "with the COM-support inequality (margin 0.03, band 0.02): min {w1:.4} m, final {l1:.4} m, hand off {h1:.3} m, feet {f1:.1e} m, rows active in {act} of 400 steps"
    );
    assert!(w0 < 0.0, "without the task the COM leaves the polygon: {w0}");
    assert!(l1 >= 0.03 - 1e-6, "ends inside by the margin: {l1}");
    assert!(w1 >= 0.03 - 2e-3, "never far below the margin: {w1}");
    assert!(act > 0 && f1 < 1e-6);
    // the balance costs reach: the hands end farther from the (unreachable) targets
    assert!(h1 > h0);
}

#[test]
fn imitation_follows_the_demonstration_without_disturbing_higher_tasks() {
    let m = model("hrp4.xml");
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let names = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow", "neck_yaw", "neck_pitch"];
    let joints: Vec<JointId> = names.iter().map(|n| m.joint_id(n).unwrap()).collect();
    let adr: Vec<usize> = joints.iter().map(|j| m.joints[j.0].qpos_adr).collect();
    let q0: Vec<f64> = adr.iter().map(|&a| q[a]).collect();
    // the demonstration: slow sinusoids around the start posture (0.4 rad, 2 s at 100 Hz)
    let demo = |k: usize| -> Vec<f64> {
        let t = k as f64 * 0.01;
        q0.iter()
            .enumerate()
            .map(|(i, x)| x + 0.4 * (std::f64::consts::PI * t * (0.5 + 0.2 * i as f64)).sin() - [0.0, 0.3, 0.0, 0.0, 0.0][i])
            .collect()
    };
    let higher = vec![
        feet(&m, &ws),
        vec![Task::com(*ws.subtree_com(BodyId(0))).axes(XY)],
        vec![Task::position(site("l_hand"), Vector3::new(0.35, 0.25, 0.95))],
    ];
    let mut levels = higher.clone();
    levels.push(vec![Task::imitation(&m, &joints, demo(1)).unwrap().gain(2.0)]);
    // joint limits and step scaling act on the whole step, above every level: off here so
    // that the comparison isolates the prioritization
    let p = IkParams { damping: 1e-6, joint_limits: false, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p.clone()).unwrap();
    let mut solo = Ik::new(&m, higher.clone(), p.clone()).unwrap();
    let (mut dq, mut dq_solo) = (vec![0.0; m.nv], vec![0.0; m.nv]);
    let (mut worst_prio, mut err_late, mut err_none): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut q_none = q.clone();
    for k in 0..200 {
        let TaskKind::Imitation { reference, .. } = &mut ik.task_mut(3, 0).kind else { unreachable!() };
        // the reference of the step is the demonstration at the step's end
        reference.copy_from_slice(&demo(k + 1));
        ik.step(&m, &q, &mut dq).unwrap();
        solo.step(&m, &q, &mut dq_solo).unwrap();
        // every higher level's task velocity is the one without the imitation level
        worst_prio = worst_prio.max(higher_levels_change(&ik, 3, &dq, &dq_solo));
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        // the same higher tasks without imitation, for comparison
        let mut dqn = vec![0.0; m.nv];
        solo.step(&m, &q_none, &mut dqn).unwrap();
        integrate(&m, &mut q_none, &dqn, 1.0).unwrap();
        let r = demo(k + 1);
        let e = |q: &[f64]| -> f64 { adr.iter().zip(&r).map(|(&a, r)| (q[a] - r).abs()).fold(0.0, f64::max) };
        if k >= 50 {
            err_late = err_late.max(e(&q));
            err_none = err_none.max(e(&q_none));
        }
    }
    m.forward(&q, &mut ws).unwrap();
    let hand = (ws.site_position(site("l_hand")) - Vector3::new(0.35, 0.25, 0.95)).norm();
    println!(
        "imitation (level 4 of 4), 5 joints, 2 s demo: max joint error after 0.5 s {err_late:.2e} rad (without the task {err_none:.3} rad); higher levels' J dq vs without it: max diff {worst_prio:.1e}; left hand off {hand:.1e} m"
    );
    assert!(worst_prio < 1e-9, "{worst_prio}");
    assert!(err_late < 0.01 && err_none > 0.2, "{err_late} {err_none}");
    assert!(hand < 1e-6);
}

#[test]
fn bad_task_input_is_a_typed_error() {
    let mut m = model("hrp4.xml");
    let corners = foot_corners(&mut m);
    let two = vec![vec![Task::com_support(corners[..2].to_vec(), 0.02, 0.01)]];
    assert!(matches!(Ik::new(&m, two, IkParams::default()), Err(ControlError::Parameter(_))));
    let nan = vec![vec![Task::com_support(corners.clone(), f64::NAN, 0.01)]];
    assert!(Ik::new(&m, nan, IkParams::default()).is_err());
    // all points at one place: a degenerate polygon at step time
    let same = vec![vec![Task::com_support(vec![corners[0]; 4], 0.02, 0.01)]];
    let mut ik = Ik::new(&m, same, IkParams::default()).unwrap();
    let mut dq = vec![0.0; m.nv];
    assert!(matches!(ik.step(&m, &m.qpos0.clone(), &mut dq), Err(ControlError::Parameter(_))));
    let root = m.joint_id("root").unwrap();
    assert!(matches!(Task::imitation(&m, &[root], vec![0.0]), Err(ControlError::Parameter(_))));
    let knee = m.joint_id("l_knee").unwrap();
    assert!(matches!(Task::imitation(&m, &[knee], vec![0.0, 1.0]), Err(ControlError::Dimension { .. })));
    let t = Task::imitation(&m, &[knee], vec![f64::NAN]).unwrap();
    let mut ik = Ik::new(&m, vec![vec![t]], IkParams::default()).unwrap();
    assert!(matches!(ik.step(&m, &m.qpos0.clone(), &mut dq), Err(ControlError::NonFinite(_))));
}

/// The imitation-points cost `1/2 sum |p_i(q) - r_i|^2`, by an independent forward pass.
fn points_cost(m: &Model, sites: &[SiteId], reference: &[Vector3<f64>], q: &[f64]) -> f64 {
    let mut ws = m.workspace();
    m.forward(q, &mut ws).unwrap();
    sites.iter().zip(reference).map(|(s, r)| (ws.site_position(*s) - r).norm_squared()).sum::<f64>() * 0.5
}

#[test]
fn imitation_points_row_matches_finite_differences() {
    // c = 1/2 sum |p_i - r_i|^2 over both hands and the head; its row is dc/dq
    let m = model("hrp4.xml");
    let sites: Vec<SiteId> = ["l_hand", "r_hand", "head"].iter().map(|n| m.site_id(n).unwrap()).collect();
    let mut q = m.qpos0.clone();
    for (i, x) in q.iter_mut().enumerate().skip(7) {
        *x += 0.2 * ((i as f64) * 1.3).cos();
    }
    let reference = vec![Vector3::new(0.3, 0.3, 1.0), Vector3::new(0.2, -0.4, 0.8), Vector3::new(0.05, 0.0, 1.5)];
    let task = Task::imitation_points(sites.clone(), reference.clone()).unwrap();
    let mut ik = Ik::new(&m, vec![vec![task]], IkParams::default()).unwrap();
    let mut dq = vec![0.0; m.nv];
    ik.step(&m, &q, &mut dq).unwrap();
    let cost = |q: &[f64]| points_cost(&m, &sites, &reference, q);
    let v: Vec<f64> = (0..m.nv).map(|i| ((i as f64) * 0.53 + 0.2).sin()).collect();
    let h = 1e-6;
    let (mut qp, mut qm) = (q.clone(), q.clone());
    integrate(&m, &mut qp, &v, h).unwrap();
    integrate(&m, &mut qm, &v, -h).unwrap();
    let fd = (cost(&qp) - cost(&qm)) / (2.0 * h);
    let row = jdq(ik.level_system(0).0, &v)[0];
    println!("imitation-points row {row:.9} vs central difference {fd:.9}");
    assert!((row - fd).abs() < 1e-7 * fd.abs().max(1.0), "{row} vs {fd}");
    // the desired rate is -gain c
    assert!((ik.level_system(0).1[0] + cost(&q)).abs() < 1e-12);
}

#[test]
fn imitation_points_follow_demonstrated_hand_paths_without_disturbing_higher_tasks() {
    // The demonstration: the right hand and the head move along the paths a demonstrated
    // arm-and-neck posture gives them (forward kinematics of slow sinusoids, 2 s at 100 Hz).
    // Level 4 imitates those points (task space, not joints) under feet, COM and the left hand.
    let m = model("hrp4.xml");
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let names = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow", "neck_yaw", "neck_pitch"];
    let adr: Vec<usize> = names.iter().map(|n| m.joints[m.joint_id(n).unwrap().0].qpos_adr).collect();
    let points = vec![site("r_hand"), site("head")];
    let demo = |k: usize| -> Vec<Vector3<f64>> {
        let t = k as f64 * 0.01;
        let mut qd = m.qpos0.clone();
        for (i, &a) in adr.iter().enumerate() {
            qd[a] += 0.4 * (std::f64::consts::PI * t * (0.5 + 0.2 * i as f64)).sin() - [0.0, 0.3, 0.0, 0.0, 0.0][i];
        }
        let mut wd = m.workspace();
        m.forward(&qd, &mut wd).unwrap();
        points.iter().map(|s| *wd.site_position(*s)).collect()
    };
    let higher = vec![
        feet(&m, &ws),
        vec![Task::com(*ws.subtree_com(BodyId(0))).axes(XY)],
        vec![Task::position(site("l_hand"), Vector3::new(0.35, 0.25, 0.95))],
    ];
    let mut levels = higher.clone();
    levels.push(vec![Task::imitation_points(points.clone(), demo(1)).unwrap().gain(2.0)]);
    let p = IkParams { damping: 1e-6, joint_limits: false, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p.clone()).unwrap();
    let mut solo = Ik::new(&m, higher, p).unwrap();
    let (mut dq, mut dq_solo) = (vec![0.0; m.nv], vec![0.0; m.nv]);
    let mut q_none = q.clone();
    let (mut worst_prio, mut err_late, mut err_none): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 0..200 {
        let TaskKind::ImitationPoints { reference, .. } = &mut ik.task_mut(3, 0).kind else { unreachable!() };
        reference.copy_from_slice(&demo(k + 1));
        ik.step(&m, &q, &mut dq).unwrap();
        solo.step(&m, &q, &mut dq_solo).unwrap();
        worst_prio = worst_prio.max(higher_levels_change(&ik, 3, &dq, &dq_solo));
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        let mut dqn = vec![0.0; m.nv];
        solo.step(&m, &q_none, &mut dqn).unwrap();
        integrate(&m, &mut q_none, &dqn, 1.0).unwrap();
        let r = demo(k + 1);
        let off = |q: &[f64]| -> f64 {
            let mut w = m.workspace();
            m.forward(q, &mut w).unwrap();
            points.iter().zip(&r).map(|(s, r)| (w.site_position(*s) - r).norm()).fold(0.0, f64::max)
        };
        if k >= 50 {
            err_late = err_late.max(off(&q));
            err_none = err_none.max(off(&q_none));
        }
    }
    m.forward(&q, &mut ws).unwrap();
    let hand = (ws.site_position(site("l_hand")) - Vector3::new(0.35, 0.25, 0.95)).norm();
    println!(
        "imitation points (level 4 of 4), right hand + head, 2 s demo: max point error after 0.5 s {err_late:.2e} m (without the task {err_none:.3} m); higher levels' J dq vs without it: max diff {worst_prio:.1e}; left hand off {hand:.1e} m"
    );
    assert!(worst_prio < 1e-9, "{worst_prio}");
    // the COM level keeps the body from matching a demonstration recorded with a fixed
    // pelvis, so the points lag; still ~10x closer than without the task (measured 0.047 m
    // against 0.449 m)
    assert!(err_late < 0.2 * err_none, "{err_late} {err_none}");
    // second-order drift of the big null-space motion on the left hand's level
    assert!(hand < 1e-4, "{hand}");
}

#[test]
fn imitation_points_reach_a_reachable_demonstrated_pose() {
    // Only the feet above: the points of a demonstrated posture are reachable, and the cost
    // gradient task drives them there.
    let m = model("hrp4.xml");
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let points = vec![site("r_hand"), site("l_hand"), site("head")];
    let mut qd = m.qpos0.clone();
    for (n, d) in [("r_shoulder_pitch", -0.5), ("r_elbow", 0.6), ("l_shoulder_pitch", -0.3), ("neck_yaw", 0.3)] {
        qd[m.joints[m.joint_id(n).unwrap().0].qpos_adr] += d;
    }
    let mut wd = m.workspace();
    m.forward(&qd, &mut wd).unwrap();
    let reference: Vec<Vector3<f64>> = points.iter().map(|s| *wd.site_position(*s)).collect();
    let levels = vec![feet(&m, &ws), vec![Task::imitation_points(points.clone(), reference.clone()).unwrap().gain(1.0)]];
    let p = IkParams { damping: 1e-8, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p).unwrap();
    let mut dq = vec![0.0; m.nv];
    let cost = |q: &[f64]| points_cost(&m, &points, &reference, q);
    // The one-row task asks `dc = -gain c` (a Newton step towards c = 0 along the gradient),
    // so it removes most of c in a few steps, then converges slowly where `J J^T` is poorly
    // conditioned; it may overshoot there (c is not monotone: measured rises up to 6e-3).
    let c0 = cost(&q);
    let mut c_prev = c0;
    let mut worst_rise: f64 = 0.0;
    let mut c_at = Vec::new();
    for k in 0..400 {
        ik.step(&m, &q, &mut dq).unwrap();
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        let c = cost(&q);
        worst_rise = worst_rise.max(c - c_prev);
        c_prev = c;
        if [0, 1, 2, 3, 9, 49, 99, 399].contains(&k) {
            c_at.push(c);
        }
    }
    m.forward(&q, &mut ws).unwrap();
    let end: f64 = points.iter().zip(&reference).map(|(s, r)| (ws.site_position(*s) - r).norm()).fold(0.0, f64::max);
    println!(
        "imitation points, reachable pose: c {c0:.3e} -> after 1/2/3/4/10/50/100/400 steps {}, worst rise {worst_rise:.1e}; worst point {end:.2e} m",
        c_at.iter().map(|c| format!("{c:.2e}")).collect::<Vec<_>>().join(" ")
    );
    assert!(c_at[3] < 0.05 * c0, "after 4 steps: {c0} -> {}", c_at[3]);
    assert!(c_prev < 1e-3 * c0, "after 400 steps: {c0} -> {c_prev}");
    assert!(end < 5e-3, "{end}");
}

#[test]
fn bad_imitation_points_input_is_a_typed_error() {
    let m = model("hrp4.xml");
    let hand = m.site_id("r_hand").unwrap();
    assert!(matches!(Task::imitation_points(vec![hand], vec![]), Err(ControlError::Dimension { .. })));
    assert!(matches!(Task::imitation_points(vec![], vec![]), Err(ControlError::Parameter(_))));
    let far = Task::imitation_points(vec![SiteId(999)], vec![Vector3::zeros()]).unwrap();
    assert!(Ik::new(&m, vec![vec![far]], IkParams::default()).is_err());
    let nan = Task::imitation_points(vec![hand], vec![Vector3::new(f64::NAN, 0.0, 1.0)]).unwrap();
    let mut ik = Ik::new(&m, vec![vec![nan]], IkParams::default()).unwrap();
    let mut dq = vec![0.0; m.nv];
    assert!(matches!(ik.step(&m, &m.qpos0, &mut dq), Err(ControlError::NonFinite(_))));
}
