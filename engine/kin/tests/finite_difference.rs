//! Jacobians against central finite differences of forward kinematics (independent of
//! MuJoCo), on the fixture with hinge, slide, ball and free joints.
//!
//! A velocity `v` moves `q` by: hinge/slide `q += h v`; ball `quat <- quat exp(h omega_body / 2)`;
//! free `pos += h v_world`, `quat <- quat exp(h omega_body / 2)`. Then
//! `J_p v ~ (p(q+) - p(q-)) / 2h` and `J_r v ~ vee(R(q+) R(q-)^T - R(q-) R(q+)^T) / 4h`.

use std::path::PathBuf;

use mimic_kin::{BodyId, JointKind, Model};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn integrate(model: &Model, q: &[f64], dof: usize, h: f64) -> Vec<f64> {
    let mut out = q.to_vec();
    for j in &model.joints {
        let (a, d) = (j.qpos_adr, j.dof_adr);
        if dof < d || dof >= d + j.kind.nv() {
            continue;
        }
        let k = dof - d;
        let rotate = |out: &mut Vec<f64>, at: usize, axis: usize| {
            let quat = UnitQuaternion::from_quaternion(Quaternion::new(out[at], out[at + 1], out[at + 2], out[at + 3]));
            let mut w = Vector3::zeros();
            w[axis] = h;
            let quat = quat * UnitQuaternion::from_scaled_axis(w);
            let c = quat.quaternion();
            out[at..at + 4].copy_from_slice(&[c.w, c.i, c.j, c.k]);
        };
        match j.kind {
            JointKind::Hinge | JointKind::Slide => out[a] += h,
            JointKind::Ball => rotate(&mut out, a, k),
            JointKind::Free if k < 3 => out[a + k] += h,
            JointKind::Free => rotate(&mut out, a + 3, k - 3),
        }
    }
    out
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

#[test]
fn site_and_com_jacobians_match_finite_differences() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/mjcf_forms.xml");
    let model = Model::from_file(path).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut ws = model.workspace();
    let (mut jp, mut jr, mut jc) = (model.jacobian_buffer(), model.jacobian_buffer(), model.jacobian_buffer());
    let h = 1e-6;
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let mut q = model.qpos0.clone();
        for x in q.iter_mut() {
            *x += rng.random_range(-0.5..0.5);
        }
        for s in 0..model.sites.len() {
            let site = mimic_kin::SiteId(s);
            model.forward(&q, &mut ws).unwrap();
            model.site_jacobian(&ws, site, &mut jp, &mut jr).unwrap();
            model.com_jacobian(&ws, BodyId(0), &mut jc).unwrap();
            for dof in 0..model.nv {
                model.forward(&integrate(&model, &q, dof, h), &mut ws).unwrap();
                let (p_plus, r_plus, c_plus) = (*ws.site_position(site), ws.site_rotation(site), *ws.subtree_com(BodyId(0)));
                model.forward(&integrate(&model, &q, dof, -h), &mut ws).unwrap();
                let (p_minus, r_minus, c_minus) = (*ws.site_position(site), ws.site_rotation(site), *ws.subtree_com(BodyId(0)));
                let fd_p = (p_plus - p_minus) / (2.0 * h);
                let fd_r = vee(&(r_plus * r_minus.transpose() - r_minus * r_plus.transpose())) / (4.0 * h);
                let fd_c = (c_plus - c_minus) / (2.0 * h);
                worst = worst.max((fd_p - jp.column(dof)).amax()).max((fd_r - jr.column(dof)).amax()).max((fd_c - jc.column(dof)).amax());
            }
        }
    }
    assert!(worst < 1e-7, "finite differences differ by {worst:e}");
}
