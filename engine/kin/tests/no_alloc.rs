//! The FK/Jacobian hot path allocates nothing: a counting global allocator watches
//! `forward`, `site_jacobian` and `com_jacobian` on the humanoid after the workspace exists.

use std::path::PathBuf;

use mimic_alloc_count::allocations;
use mimic_kin::{BodyId, Model};

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

#[test]
fn forward_and_jacobians_do_not_allocate() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../py-sims/models/hrp4.xml");
    let model = Model::from_file(path).unwrap();
    let l = model.site_id("l_hand").unwrap();
    let r = model.site_id("r_hand").unwrap();
    let mut ws = model.workspace();
    let (mut jp, mut jr, mut jc) = (model.jacobian_buffer(), model.jacobian_buffer(), model.jacobian_buffer());
    let mut q = model.qpos0.clone();

    let before = allocations();
    for k in 0..100 {
        q[7 + k % 34] += 0.01;
        model.forward(&q, &mut ws).unwrap();
        model.site_jacobian(&ws, l, &mut jp, &mut jr).unwrap();
        model.site_jacobian(&ws, r, &mut jp, &mut jr).unwrap();
        model.com_jacobian(&ws, BodyId(0), &mut jc).unwrap();
    }
    let after = allocations();
    assert_eq!(after - before, 0, "hot path allocated {} times", after - before);
    assert!(jc.norm() > 0.0);
}
