//! The solve loops allocate nothing once the buffers are sized.
mod common;
use common::model;
use mimic_alloc_count::allocations;
use mimic_control::ik::{Ik, IkParams, Task};
use mimic_control::lqr_ik::{LqrIk, LqrIkParams};
use nalgebra::{DMatrix, Matrix3, Vector3};

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

#[test]
fn ik_step_and_lqr_ik_do_not_allocate() {
    let m = model("iiwa7.xml");
    let tcp = m.site_id("iiwa_tcp").unwrap();
    let levels = vec![
        vec![Task::position(tcp, Vector3::new(0.5, 0.2, 0.6))],
        vec![Task::orientation(tcp, Matrix3::identity())],
        vec![Task::com(Vector3::new(0.1, 0.0, 0.3))],
    ];
    let p = IkParams { w0: 0.01, w1: 0.1, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p).unwrap();
    let mut q = vec![0.3, 0.6, -0.2, -1.0, 0.4, 0.7, 0.1];
    let mut dq = vec![0.0; 7];
    let mut lqr = LqrIk::new(3, 7, LqrIkParams::default()).unwrap();
    let j = DMatrix::from_fn(3, 7, |r, c| ((r * 7 + c) as f64).sin());
    let mut dq2 = [0.0; 7];
    ik.step(&m, &q, &mut dq).unwrap(); // warm-up
    let before = allocations();
    for _ in 0..50 {
        ik.step(&m, &q, &mut dq).unwrap();
        for (a, d) in q.iter_mut().zip(&dq) {
            *a += 0.1 * d;
        }
        lqr.control(&j, &[0.01, 0.02, -0.01], &[0.0; 7], &mut dq2).unwrap();
    }
    let n = allocations() - before;
    assert_eq!(n, 0, "{n} allocations in 50 steps");
}

/// The reference joint trajectory of Fig. 3.2 at step `k` (the singularity study of
/// `mimic-control-studies`).
fn q_ref(dt: f64, k: usize) -> [f64; 3] {
    let t = k as f64 * dt;
    [0.3 - 0.3 * t, 1.0 - t, -0.6 + 0.4 * t]
}

#[test]
fn ilqr_cost_augmentation_tracker_and_rls_do_not_allocate() {
    use mimic_control::ilqr::{Ilqr, IlqrParams};
    use mimic_control::lqr_lte::tracker::lte_rls;
    use mimic_control::lqr_lte::{Tracker, TrackerParams};
    use mimic_control::task_map::{PlanarPose, TaskMap};
    let mut task = PlanarPose::new(model("planar3.xml"), "p3_ee").unwrap();
    let h = 10;
    let (mut p, mut j) = ([0.0; 3], DMatrix::zeros(3, 3));
    let mut p_ref = vec![0.0; 3 * (h + 1)];
    for i in 0..=h {
        task.eval(&q_ref(0.01, 50 + i), &mut p, &mut j).unwrap();
        p_ref[3 * i..3 * i + 3].copy_from_slice(&[p[0] + 0.04, p[1] + 0.03, p[2]]);
    }
    let dq_ref = vec![-0.003; 3 * h];
    let mut ilqr = Ilqr::new(3, 3, IlqrParams::default()).unwrap();
    let mut q = q_ref(0.01, 50);
    let mut dq = [0.0; 3];
    let xr: Vec<f64> = (0..301).map(|i| (i as f64 * 0.01).sin()).collect();
    let mut tr = Tracker::new(&xr, TrackerParams { horizon: 30, ..TrackerParams::default() }).unwrap();
    tr.add_upper_bound(100, 200, 0.5).unwrap();
    let mut rls = lte_rls(&xr, 1e3).unwrap();
    // warm-up
    ilqr.control(&mut task, &q, &p_ref, &dq_ref, &mut dq).unwrap();
    let mut s = [0.0, 1.0];
    let pt = mimic_control::particle::Particle::default();
    s = pt.step(s, tr.step(s).unwrap());
    let before = allocations();
    for k in 0..50 {
        ilqr.control(&mut task, &q, &p_ref, &dq_ref, &mut dq).unwrap();
        for i in 0..3 {
            q[i] += dq[i];
        }
        let u = tr.step(s).unwrap();
        s = pt.step(s, u);
        rls.update_unit(k, 1e3, 0.1).unwrap();
    }
    let n = allocations() - before;
    assert_eq!(n, 0, "{n} allocations in 50 steps");
}

#[test]
fn humanoid_step_with_collision_support_polygon_and_imitation_does_not_allocate() {
    use mimic_control::collision::CollisionAvoidance;
    use mimic_control::ik::integrate;
    let mut m = model("hrp4.xml");
    let site = |m: &mimic_kin::Model, n: &str| m.site_id(n).unwrap();
    let mut corners = Vec::new();
    for foot in ["l_sole", "r_sole"] {
        let base = m.sites[site(&m, foot).0].clone();
        for (x, y) in [(0.1, 0.06), (0.1, -0.06), (-0.1, -0.06), (-0.1, 0.06)] {
            m.sites.push(mimic_kin::Site {
                name: None,
                body: base.body,
                pos: base.pos + base.quat * Vector3::new(x, y, 0.0),
                quat: base.quat,
            });
            corners.push(mimic_kin::SiteId(m.sites.len() - 1));
        }
    }
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let mut feet = Vec::new();
    for f in ["l_sole", "r_sole"] {
        feet.push(Task::position(site(&m, f), *ws.site_position(site(&m, f))));
        feet.push(Task::orientation(site(&m, f), ws.site_rotation(site(&m, f))));
    }
    let neck = [m.joint_id("neck_yaw").unwrap(), m.joint_id("neck_pitch").unwrap()];
    let levels = vec![
        feet,
        vec![Task::com_support(corners, 0.03, 0.02)],
        vec![
            Task::position(site(&m, "l_hand"), Vector3::new(0.30, -0.12, 1.0)),
            Task::position(site(&m, "r_hand"), Vector3::new(0.30, 0.12, 1.0)),
        ],
        vec![Task::imitation(&m, &neck, vec![0.3, 0.2]).unwrap()],
        vec![
            Task::imitation_points(
                vec![site(&m, "head"), site(&m, "r_hand")],
                vec![Vector3::new(0.05, 0.0, 1.5), Vector3::new(0.3, -0.3, 0.9)],
            )
            .unwrap(),
        ],
    ];
    let g = |n: &str| m.geom_id(n).unwrap();
    let ca = CollisionAvoidance {
        pairs: vec![(g("l_forearm_geom"), g("r_forearm_geom")), (g("l_upper_arm_geom"), g("r_forearm_geom"))],
        d_act: 0.05,
        gain: 0.5,
    };
    let p = IkParams { damping: 1e-4, max_step: 0.05, ..IkParams::default() };
    let mut ik = mimic_control::ik::Ik::with_collision(&m, levels, p, 1, ca).unwrap();
    let mut dq = vec![0.0; m.nv];
    ik.step(&m, &q, &mut dq).unwrap(); // warm-up
    let before = allocations();
    let mut active = 0;
    for _ in 0..100 {
        ik.step(&m, &q, &mut dq).unwrap();
        active += ik.active_rows(1);
        integrate(&m, &mut q, &dq, 1.0).unwrap();
    }
    let n = allocations() - before;
    assert!(active > 0, "the collision rows must have been active");
    assert_eq!(n, 0, "{n} allocations in 100 humanoid steps");
}

#[test]
fn an_ik_step_with_a_distance_mesh_task_does_not_allocate() {
    use mimic_kin::BodyId;
    use mimic_mesh::mesh::{DistanceMesh, Manipulability, MeshPoint};
    let m = model("hrp4.xml");
    let mut ws = m.workspace();
    m.forward(&m.qpos0, &mut ws).unwrap();
    for reading in [None, Some(Manipulability::Transmission), Some(Manipulability::Ellipsoid { lambda: 1e-3 })] {
        let points = (1..m.bodies.len()).take(32).map(|b| MeshPoint::Body(BodyId(b))).collect();
        let mut mesh = DistanceMesh::new(&m, points).unwrap();
        mesh.update(&m, &ws, &[]).unwrap();
        let mut reference = vec![0.0; mesh.len()];
        mesh.distances(&mut reference).unwrap();
        let weights: Vec<f64> = reference.iter().map(|d| if *d > 0.05 { 1.0 } else { 0.0 }).collect();
        let reference: Vec<f64> = reference.iter().map(|d| d * 1.01).collect();
        let task = Task::distance_mesh(mesh, reference, weights, Vec::new(), reading).unwrap();
        let p = IkParams { joint_limits: false, ..IkParams::default() };
        let mut ik = Ik::new(&m, vec![vec![task]], p).unwrap();
        let mut q = m.qpos0.clone();
        let mut dq = vec![0.0; m.nv];
        ik.step(&m, &q, &mut dq).unwrap(); // warm-up
        let before = allocations();
        for _ in 0..20 {
            ik.step(&m, &q, &mut dq).unwrap();
            mimic_control::ik::integrate(&m, &mut q, &dq, 0.1).unwrap();
        }
        let n = allocations() - before;
        assert_eq!(n, 0, "{reading:?}: {n} allocations in 20 steps");
    }
}
