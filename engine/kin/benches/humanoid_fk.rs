//! The controller hot path for the HRP-4-class humanoid: forward kinematics, position and
//! rotation Jacobians of both hand sites and the whole-body centre-of-mass Jacobian, on a fixed
//! set of random in-range configurations (free base included).
//!
//! `CARGO_TARGET_DIR=/work/target-kin cargo bench -p mimic-kin --bench humanoid_fk`

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use mimic_kin::{BodyId, JointKind, Model};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn configs(model: &Model, n: usize) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    (0..n)
        .map(|_| {
            let mut q = model.qpos0.clone();
            for j in &model.joints {
                let a = j.qpos_adr;
                match (j.kind, j.range) {
                    (JointKind::Free, _) => {
                        for k in 0..3 {
                            q[a + k] = rng.random_range(-1.0..1.0);
                        }
                        for k in 3..7 {
                            q[a + k] = rng.random_range(-1.0..1.0);
                        }
                    }
                    (JointKind::Hinge | JointKind::Slide, Some((lo, hi))) => q[a] = rng.random_range(lo..hi),
                    _ => {}
                }
            }
            q
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models/hrp4.xml");
    let model = Model::from_file(path).expect("hrp4 loads");
    let l = model.site_id("l_hand").unwrap();
    let r = model.site_id("r_hand").unwrap();
    let qs = configs(&model, 64);
    let mut ws = model.workspace();
    let mut jp_l = model.jacobian_buffer();
    let mut jr_l = model.jacobian_buffer();
    let mut jp_r = model.jacobian_buffer();
    let mut jr_r = model.jacobian_buffer();
    let mut jc = model.jacobian_buffer();

    let mut i = 0;
    c.bench_function("hrp4 forward", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            model.forward(black_box(&qs[i]), &mut ws).unwrap();
        })
    });
    c.bench_function("hrp4 forward + hand Jacobians (pos, rot) + COM Jacobian", |b| {
        b.iter(|| {
            i = (i + 1) % qs.len();
            model.forward(black_box(&qs[i]), &mut ws).unwrap();
            model.site_jacobian(&ws, l, &mut jp_l, &mut jr_l).unwrap();
            model.site_jacobian(&ws, r, &mut jp_r, &mut jr_r).unwrap();
            model.com_jacobian(&ws, BodyId(0), &mut jc).unwrap();
            black_box((&jp_l, &jr_l, &jp_r, &jr_r, &jc));
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
