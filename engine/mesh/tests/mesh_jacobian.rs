//! The distance mesh on the repository's robot models: distances equal the points'
//! separations, the Jacobian matches central finite differences, and the manipulability
//! weight vanishes where a link pair cannot move along its element (a stretched arm).

use mimic_kin::{BodyId, Model, SiteId};

use mimic_mesh::mesh::{DEFAULT_DAMPING, DistanceMesh, Manipulability, MeshPoint};
use nalgebra::{DMatrix, Vector3};
use std::path::PathBuf;

fn model(name: &str) -> Model {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models").join(name);
    Model::from_file(&path).expect("the repository's model loads")
}

fn distances(m: &Model, mesh: &mut DistanceMesh, q: &[f64], objects: &[Vector3<f64>]) -> Vec<f64> {
    let mut ws = m.workspace();
    m.forward(q, &mut ws).unwrap();
    mesh.update(m, &ws, objects).unwrap();
    let mut d = vec![0.0; mesh.len()];
    mesh.distances(&mut d).unwrap();
    d
}

fn check_jacobian(file: &str, q: &[f64]) {
    let m = model(file);
    assert_eq!(m.nq, m.nv, "{file}: hinge joints only, so q can be perturbed per dof");
    let objects = [Vector3::new(0.4, -0.2, 0.5), Vector3::new(-0.1, 0.3, 0.2)];
    let mut mesh = DistanceMesh::all_bodies(&m, objects.len()).unwrap();
    let n = mesh.points().len();
    assert_eq!(mesh.len(), n * (n - 1) / 2);
    let d = distances(&m, &mut mesh, q, &objects);
    let mut jac = DMatrix::zeros(mesh.len(), m.nv);
    mesh.jacobian(&mut jac).unwrap();
    for (k, &(i, j)) in mesh.pairs().iter().enumerate() {
        let sep = (mesh.positions()[i as usize] - mesh.positions()[j as usize]).norm();
        assert!((d[k] - sep).abs() < 1e-15);
    }
    let h = 1e-6;
    for c in 0..m.nv {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[c] += h;
        qm[c] -= h;
        let (dp, dm) = (distances(&m, &mut mesh, &qp, &objects), distances(&m, &mut mesh, &qm, &objects));
        for k in 0..mesh.len() {
            let fd = (dp[k] - dm[k]) / (2.0 * h);
            assert!((fd - jac[(k, c)]).abs() < 1e-7, "{file}: element {k}, dof {c}: analytic {} vs finite difference {fd}", jac[(k, c)]);
        }
    }
}

#[test]
fn the_jacobian_matches_finite_differences() {
    check_jacobian("planar3.xml", &[0.3, -0.7, 0.4]);
    check_jacobian("iiwa7.xml", &[0.2, 0.5, -0.3, -1.1, 0.4, 0.8, -0.2]);
}

#[test]
fn bad_input_is_refused_with_what_is_wrong() {
    let m = model("planar3.xml");
    assert!(DistanceMesh::new(&m, vec![MeshPoint::Body(BodyId(1))]).unwrap_err().to_string().contains("expected 2, got 1"));
    let e = DistanceMesh::new(&m, vec![MeshPoint::Body(BodyId(1)), MeshPoint::Site(SiteId(99))]).unwrap_err();
    assert!(e.to_string().contains("site index"), "{e}");
    let mut mesh = DistanceMesh::new(&m, vec![MeshPoint::Body(BodyId(1)), MeshPoint::Object(1)]).unwrap();
    let ws = m.workspace();
    let e = mesh.update(&m, &ws, &[Vector3::zeros()]).unwrap_err();
    assert!(e.to_string().contains("object points: expected 2, got 1"), "{e}");
    let e = mesh.update(&m, &ws, &[Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 0.0)]).unwrap_err();
    assert!(e.to_string().contains("NaN"), "{e}");
    assert!(mesh.distances(&mut [0.0; 3]).is_err());
}

/// D_man of the link-1-to-link-3 element of the planar arm (both origins in the arm's
/// plane): stretched, joint 2 moves link 3 only across the element (singular along it);
/// bent, it moves it along. Both readings of the thesis (module doc of `mesh`).
#[test]
fn the_manipulability_weight_vanishes_at_a_singularity() {
    let m = model("planar3.xml");
    let tip = m.body_id("p3_link3").unwrap();
    let base = m.body_id("p3_link1").unwrap();
    let object = Vector3::new(1.0, 1.0, 0.1);
    let mut mesh = DistanceMesh::new(&m, vec![MeshPoint::Body(tip), MeshPoint::Body(base), MeshPoint::Object(0)]).unwrap();
    let weight = |mesh: &mut DistanceMesh, q: &[f64], reading| {
        let mut ws = m.workspace();
        m.forward(q, &mut ws).unwrap();
        mesh.update(&m, &ws, &[object]).unwrap();
        let mut w = vec![0.0; mesh.len()];
        mesh.manipulability(reading, &mut w).unwrap();
        w
    };
    let (stretched, bent) = ([0.0, 0.0, 0.0], [0.0, 1.2, -0.6]);
    let t = Manipulability::Transmission;
    let (ts, tb) = (weight(&mut mesh, &stretched, t), weight(&mut mesh, &bent, t));
    // element 0 is (link 3, link 1): only joint 2 moves link 3's origin relative to link 1,
    // across the element when stretched; bent, ḋ/q̇2 = 0.35 * 0.30 sin(1.2) / d
    assert!(ts[0] < 1e-20, "stretched: D_man = {}", ts[0]);
    let d = (0.35f64.powi(2) + 0.30f64.powi(2) + 2.0 * 0.35 * 0.30 * 1.2f64.cos()).sqrt();
    let rate = 0.35 * 0.30 * 1.2f64.sin() / d;
    assert!((tb[0] - rate * rate).abs() < 1e-12, "bent: D_man = {} against {}", tb[0], rate * rate);
    // the ellipsoid reading of a rank-1 pair: tiny unless r lies on the one direction
    let e = Manipulability::Ellipsoid { lambda: DEFAULT_DAMPING };
    let eb = weight(&mut mesh, &bent, e);
    assert!(eb[0] <= tb[0] + 1e-12 && eb[0] < 1e-3 * tb[0], "ellipsoid {} vs transmission {}", eb[0], tb[0]);
    // element 1 (link 3, object): the object is fixed, J_{G/F} = J_G; by hand
    let mut ws = m.workspace();
    m.forward(&bent, &mut ws).unwrap();
    let (mut jp, mut jr) = (m.jacobian_buffer(), m.jacobian_buffer());
    let p = *ws.body_position(tip);
    m.point_jacobian(&ws, tip, &p, &mut jp, &mut jr).unwrap();
    let r = (p - object).normalize();
    let a = &jp * jp.transpose() + nalgebra::Matrix3::identity() * DEFAULT_DAMPING.powi(2);
    let by_hand = 1.0 / r.dot(&(a.try_inverse().unwrap() * r));
    assert!((eb[1] - by_hand).abs() < 1e-9 * by_hand, "{} vs {by_hand}", eb[1]);
    assert!(((jp.transpose() * r).norm_squared() - tb[1]).abs() < 1e-12);
    assert!(mesh.manipulability(Manipulability::Ellipsoid { lambda: f64::NAN }, &mut [0.0; 3]).is_err());
}

/// `cost_gradient` against finite differences of `c_cf` itself, and with the
/// manipulability weighting against the full Jacobian's rows weighted by `W D_man` (D_man
/// is held at the current posture, as the IK step does).
#[test]
fn the_cost_gradient_is_the_chain_rule_through_the_mesh() {
    let m = model("iiwa7.xml");
    let objects = [Vector3::new(0.4, -0.2, 0.5)];
    let mut mesh = DistanceMesh::all_bodies(&m, 1).unwrap();
    let q = [0.2, 0.5, -0.3, -1.1, 0.4, 0.8, -0.2];
    let d = distances(&m, &mut mesh, &q, &objects);
    let reference: Vec<f64> = d.iter().enumerate().map(|(k, x)| x * (1.0 + 0.05 * ((k % 7) as f64 - 3.0))).collect();
    let weights: Vec<f64> = (0..mesh.len()).map(|k| 0.5 + (k % 3) as f64).collect();
    let cost = |mesh: &mut DistanceMesh, q: &[f64]| {
        let d = distances(&m, mesh, q, &objects);
        d.iter().zip(&reference).zip(&weights).map(|((x, r), w)| w * ((x - r) / r).powi(2)).sum::<f64>()
    };
    distances(&m, &mut mesh, &q, &objects);
    let mut grad = vec![0.0; m.nv];
    let c = mesh.cost_gradient(&reference, &weights, None, &mut grad).unwrap();
    assert!((c - cost(&mut mesh, &q)).abs() < 1e-12);
    distances(&m, &mut mesh, &q, &objects);
    let h = 1e-6;
    for k in 0..m.nv {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[k] += h;
        qm[k] -= h;
        let fd = (cost(&mut mesh, &qp) - cost(&mut mesh, &qm)) / (2.0 * h);
        assert!((fd - grad[k]).abs() < 1e-6 * (1.0 + fd.abs()), "dof {k}: {} vs {fd}", grad[k]);
    }
    // with D_man: the same as weighting the full Jacobian's rows by W D_man
    distances(&m, &mut mesh, &q, &objects);
    let mut dman = vec![0.0; mesh.len()];
    mesh.manipulability(Manipulability::Transmission, &mut dman).unwrap();
    let mut jac = DMatrix::zeros(mesh.len(), m.nv);
    mesh.jacobian(&mut jac).unwrap();
    let mut g2 = vec![0.0; m.nv];
    mesh.cost_gradient(&reference, &weights, Some(Manipulability::Transmission), &mut g2).unwrap();
    for k in 0..m.nv {
        let by_rows: f64 =
            (0..mesh.len()).map(|i| 2.0 * weights[i] * dman[i] * (d[i] - reference[i]) / reference[i].powi(2) * jac[(i, k)]).sum();
        assert!((by_rows - g2[k]).abs() < 1e-9 * (1.0 + by_rows.abs()), "dof {k}: {} vs {by_rows}", g2[k]);
    }
    let bad = vec![0.0; mesh.len()];
    assert!(mesh.cost_gradient(&bad, &weights, None, &mut grad).unwrap_err().to_string().contains("reference mesh element = 0"));
}
