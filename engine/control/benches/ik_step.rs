//! One prioritized IK step on the humanoid (feet pose / COM x-y / both hands; and feet /
//! collision / COM / hands with the collision rows active) and one LQR-IK control step
//! (horizon 10, 3 x 3), all allocation free; and the same humanoid step with a 496-element
//! distance mesh below the hands (Sec. 3.6).
use criterion::{Criterion, criterion_group, criterion_main};
use mimic_control::collision::CollisionAvoidance;
use mimic_control::ik::{Ik, IkParams, Task, integrate};
use mimic_control::lqr::finite_horizon;
use mimic_control::lqr_ik::{LqrIk, LqrIkParams};
use mimic_kin::{BodyId, Model};
use mimic_mesh::mesh::{DistanceMesh, Manipulability, MeshPoint};
use nalgebra::{DMatrix, Vector3};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../py-sims/models/hrp4.xml");
    let m = Model::from_file(path).unwrap();
    let site = |n: &str| m.site_id(n).unwrap();
    let q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let pose = |n: &str| (*ws.site_position(site(n)), ws.site_rotation(site(n)));
    let ((lp, lr), (rp, rr)) = (pose("l_sole"), pose("r_sole"));
    let levels = vec![
        vec![
            Task::position(site("l_sole"), lp),
            Task::orientation(site("l_sole"), lr),
            Task::position(site("r_sole"), rp),
            Task::orientation(site("r_sole"), rr),
        ],
        vec![Task::com(Vector3::new(0.03, 0.0, 0.0)).axes([true, true, false])],
        vec![Task::position(site("l_hand"), Vector3::new(0.4, 0.3, 1.0)), Task::position(site("r_hand"), Vector3::new(0.4, -0.3, 1.0))],
    ];
    let limited = IkParams { damping: 1e-4, ..IkParams::default() };
    let levels_clone = levels.clone();
    let mut ik = Ik::new(&m, levels.clone(), limited).unwrap();
    let p = IkParams { damping: 1e-4, joint_limits: false, ..IkParams::default() };
    let mut free = Ik::new(&m, levels, p).unwrap();
    let mut dq = vec![0.0; m.nv];
    c.bench_function("hrp4 prioritized IK step (feet / COM / hands)", |b| b.iter(|| ik.step(&m, black_box(&q), &mut dq).unwrap()));
    c.bench_function("hrp4 prioritized IK step, no joint limits", |b| b.iter(|| free.step(&m, black_box(&q), &mut dq).unwrap()));
    // feet / COM / hands / a distance mesh of 32 body origins (496 elements, thesis Sec.
    // 3.6) as the fourth level, with and without the manipulability weights D_man
    for (name, reading) in [
        ("hrp4 IK step with a 496-element distance mesh (level 4)", None),
        ("hrp4 IK step with a 496-element distance mesh and D_man", Some(Manipulability::Transmission)),
    ] {
        let points = (1..m.bodies.len()).take(32).map(|b| MeshPoint::Body(BodyId(b))).collect();
        let mut mesh = DistanceMesh::new(&m, points).unwrap();
        mesh.update(&m, &ws, &[]).unwrap();
        let mut reference = vec![0.0; mesh.len()];
        mesh.distances(&mut reference).unwrap();
        let weights: Vec<f64> = reference.iter().map(|d| if *d > 0.05 { 1.0 } else { 0.0 }).collect();
        let reference: Vec<f64> = reference.iter().map(|d| d * 1.02).collect();
        if reading.is_none() {
            let mut grad = vec![0.0; m.nv];
            let (r2, w2): (Vec<f64>, Vec<f64>) = (reference.clone(), weights.clone());
            let mut mesh2 = mesh.clone();
            c.bench_function("hrp4 distance mesh alone: update (32 point Jacobians)", |b| {
                b.iter(|| mesh2.update(&m, black_box(&ws), &[]).unwrap())
            });
            c.bench_function("hrp4 distance mesh alone: c_cf and its gradient", |b| {
                b.iter(|| mesh2.cost_gradient(black_box(&r2), &w2, None, &mut grad).unwrap())
            });
        }
        let mut with_mesh = levels_clone.clone();
        with_mesh.push(vec![Task::distance_mesh(mesh, reference, weights, Vec::new(), reading).unwrap()]);
        let mut ik = Ik::new(&m, with_mesh, IkParams { damping: 1e-4, ..IkParams::default() }).unwrap();
        ik.step(&m, &q, &mut dq).unwrap();
        eprintln!("{name}: {} joint-limit passes", ik.passes());
        c.bench_function(name, |b| b.iter(|| ik.step(&m, black_box(&q), &mut dq).unwrap()));
    }
    // feet / collision (three arm capsule pairs, 5 cm) / COM / hands crossed over: run the
    // crossing until the forearms are within the activation distance, bench there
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
    let mut crossed = levels_clone;
    crossed[2] =
        vec![Task::position(site("l_hand"), Vector3::new(0.30, -0.12, 1.0)), Task::position(site("r_hand"), Vector3::new(0.30, 0.12, 1.0))];
    let pc = IkParams { damping: 1e-4, max_step: 0.05, ..IkParams::default() };
    let mut col = Ik::with_collision(&m, crossed, pc, 1, ca).unwrap();
    let mut qc = q.clone();
    let mut active = 0;
    for _ in 0..150 {
        col.step(&m, &qc, &mut dq).unwrap();
        active = col.active_rows(1);
        if active > 0 {
            break;
        }
        integrate(&m, &mut qc, &dq, 1.0).unwrap();
    }
    assert!(active > 0, "the crossing must activate the collision level");
    let passes = col.passes();
    c.bench_function(
        &format!("hrp4 prioritized IK step (feet / collision, {active} of 3 pairs active / COM / hands; {passes} joint-limit passes)"),
        |b| b.iter(|| col.step(&m, black_box(&qc), &mut dq).unwrap()),
    );
    let mut lqr = LqrIk::new(3, 3, LqrIkParams::default()).unwrap();
    let j = DMatrix::from_row_slice(3, 3, &[-0.3, -0.2, -0.1, 0.6, 0.3, 0.1, 1.0, 1.0, 1.0]);
    let mut dq3 = [0.0; 3];
    c.bench_function("LQR-IK control step (3 x 3, horizon 10)", |b| {
        b.iter(|| lqr.control(black_box(&j), &[0.01, 0.0, 0.0], &[0.0; 3], &mut dq3).unwrap())
    });
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
    let bm = DMatrix::from_row_slice(2, 1, &[0.005, 0.1]);
    let (qm, rm) = (DMatrix::identity(2, 2), DMatrix::from_element(1, 1, 0.1));
    c.bench_function("finite-horizon LQR, double integrator, horizon 100", |b| {
        b.iter(|| finite_horizon(black_box(&a), &bm, &qm, &rm, &qm, 100).unwrap())
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
