//! The distance-mesh task (Sec. 3.6) in the prioritized IK on the humanoid: it follows the
//! mesh of a demonstrated motion below the feet, COM and a hand task without disturbing
//! them (strict priority), with and without the manipulability weighting, and refuses bad
//! input with what is wrong.
mod common;
use common::{feet, higher_levels_change, model};
use mimic_control::ik::{Ik, IkParams, Task, TaskKind, integrate};
use mimic_kin::{BodyId, Model};
use mimic_mesh::mesh::{DistanceMesh, Manipulability, MeshPoint};

const XY: [bool; 3] = [true, true, false];
const GAIN: f64 = 1.0;
/// Elements shorter than this in the demonstration carry weight 0 (module doc).
const MIN_D: f64 = 0.05;

/// The first 32 bodies after the world: n = 32 points, 496 elements, as the thesis' mesh.
fn mesh_points(m: &Model) -> Vec<MeshPoint> {
    (1..m.bodies.len()).take(32).map(|b| MeshPoint::Body(BodyId(b))).collect()
}

fn mesh_of(m: &Model, mesh: &mut DistanceMesh, q: &[f64]) -> Vec<f64> {
    let mut ws = m.workspace();
    m.forward(q, &mut ws).unwrap();
    mesh.update(m, &ws, &[]).unwrap();
    let mut d = vec![0.0; mesh.len()];
    mesh.distances(&mut d).unwrap();
    d
}

fn follow(manipulability: Option<Manipulability>) -> (f64, f64, f64, f64) {
    let m = model("hrp4.xml");
    let site = |n: &str| m.site_id(n).unwrap();
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let names = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow", "neck_yaw", "neck_pitch"];
    let adr: Vec<usize> = names.iter().map(|n| m.joints[m.joint_id(n).unwrap().0].qpos_adr).collect();
    let demo_q = |k: usize| -> Vec<f64> {
        let t = k as f64 * 0.01;
        let mut qd = m.qpos0.clone();
        for (i, &a) in adr.iter().enumerate() {
            qd[a] += 0.4 * (std::f64::consts::PI * t * (0.5 + 0.2 * i as f64)).sin();
        }
        qd
    };
    let mut probe = DistanceMesh::new(&m, mesh_points(&m)).unwrap();
    assert_eq!(probe.len(), 496);
    let demo = |k: usize, probe: &mut DistanceMesh| mesh_of(&m, probe, &demo_q(k));
    // the left hand holds where it is: the higher levels keep the body still, the mesh
    // task moves it within their null space
    let hand_target = *ws.site_position(site("l_hand"));
    let cost = |d: &[f64], r: &[f64]| d.iter().zip(r).filter(|(_, r)| **r > MIN_D).map(|(x, r)| ((x - r) / r).powi(2)).sum::<f64>();
    let higher =
        vec![feet(&m, &ws), vec![Task::com(*ws.subtree_com(BodyId(0))).axes(XY)], vec![Task::position(site("l_hand"), hand_target)]];
    let mut levels = higher.clone();
    let mesh = DistanceMesh::new(&m, mesh_points(&m)).unwrap();
    let first = demo(1, &mut probe);
    // body origins that coincide (a hip's three joints) give no relative deviation: weight 0
    let weights: Vec<f64> = first.iter().map(|d| if *d > MIN_D { 1.0 } else { 0.0 }).collect();
    levels.push(vec![Task::distance_mesh(mesh, first, weights, Vec::new(), manipulability).unwrap().gain(GAIN)]);
    let p = IkParams { damping: 1e-6, joint_limits: false, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p.clone()).unwrap();
    let mut solo = Ik::new(&m, higher, p).unwrap();
    let (mut dq, mut dq_solo) = (vec![0.0; m.nv], vec![0.0; m.nv]);
    let mut q_none = q.clone();
    let (mut worst_prio, mut cost_late, mut cost_none): (f64, f64, f64) = (0.0, 0.0, 0.0);
    for k in 0..200 {
        let r = demo(k + 1, &mut probe);
        let TaskKind::DistanceMesh { reference, .. } = &mut ik.task_mut(3, 0).kind else { unreachable!() };
        reference.copy_from_slice(&r);
        ik.step(&m, &q, &mut dq).unwrap();
        solo.step(&m, &q, &mut dq_solo).unwrap();
        worst_prio = worst_prio.max(higher_levels_change(&ik, 3, &dq, &dq_solo));
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        let mut dqn = vec![0.0; m.nv];
        solo.step(&m, &q_none, &mut dqn).unwrap();
        integrate(&m, &mut q_none, &dqn, 1.0).unwrap();
        if k >= 50 {
            cost_late += cost(&mesh_of(&m, &mut probe, &q), &r) / 150.0;
            cost_none += cost(&mesh_of(&m, &mut probe, &q_none), &r) / 150.0;
        }
    }
    m.forward(&q, &mut ws).unwrap();
    let hand = (ws.site_position(site("l_hand")) - hand_target).norm();
    (worst_prio, cost_late, cost_none, hand)
}

#[test]
fn the_mesh_task_follows_a_demonstration_without_disturbing_higher_tasks() {
    for reading in [None, Some(Manipulability::Transmission)] {
        let (worst_prio, cost_late, cost_none, hand) = follow(reading);
        println!(
            "distance mesh (level 4 of 4, 496 elements, D_man {reading:?}): mean c_cf after 0.5 s {cost_late:.2e} (without the task {cost_none:.2e}); higher levels' J dq vs without it: max diff {worst_prio:.1e}; left hand off {hand:.1e} m"
        );
        assert!(worst_prio < 1e-9, "{reading:?}: {worst_prio}");
        // measured: 0.154 (0.177 with D_man) against 3.81 without the task; gain 1 (the
        // one-row gradient task overshoots at gain 2 on a 496-element cost: 4.26 measured)
        assert!(cost_late < 0.2 * cost_none, "{reading:?}: {cost_late} vs {cost_none}");
        assert!(hand < 1e-4, "{reading:?}: {hand}");
    }
}

#[test]
fn a_mesh_task_with_wrong_sizes_is_refused() {
    let m = model("hrp4.xml");
    let mesh = DistanceMesh::new(&m, mesh_points(&m)).unwrap();
    let e = Task::distance_mesh(mesh.clone(), vec![1.0; 3], vec![1.0; 496], Vec::new(), None).unwrap_err();
    assert!(e.to_string().contains("distance-mesh reference has size 3, expected 496"), "{e}");
    let e = Task::distance_mesh(mesh, vec![1.0; 496], vec![1.0; 495], Vec::new(), None).unwrap_err();
    assert!(e.to_string().contains("distance-mesh weights"), "{e}");
    // a zero reference element is refused at the step, naming the element's role
    let mesh = DistanceMesh::new(&m, mesh_points(&m)).unwrap();
    let task = Task::distance_mesh(mesh, vec![0.0; 496], vec![1.0; 496], Vec::new(), None).unwrap();
    let mut ik = Ik::new(&m, vec![vec![task]], IkParams::default()).unwrap();
    let mut dq = vec![0.0; m.nv];
    let e = ik.step(&m, &m.qpos0, &mut dq).unwrap_err();
    let chain = format!("{e}: {}", std::error::Error::source(&e).map(|s| s.to_string()).unwrap_or_default());
    assert!(chain.contains("distance-mesh task") && chain.contains("reference mesh element = 0"), "{chain}");
}
