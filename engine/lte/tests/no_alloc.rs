//! The replanning hot path allocates nothing: a counting global allocator watches
//! `set_target` + `solve_into` on factorized solvers.

mod common;

use common::helix;
use mimic_lte::{
    Constraint, CoopProblem, FreeFactor, LteProblem, LteSolver, OperatorSpec, QrBackend,
};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    f();
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn replanning_does_not_allocate() {
    let traj = helix(500);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, traj.point(0)).unwrap();
    let moving = pb.pin(250, &[0.0, 1.0, 2.0]).unwrap();
    pb.pin(499, traj.point(499)).unwrap();
    let vel = pb
        .add(Constraint::Velocity {
            index: 100,
            target: vec![0.0, 0.0, 1.0],
        })
        .unwrap();
    let mut out = vec![0.0; 1500];
    let mut solvers: Vec<(&str, Box<dyn LteSolver>)> = vec![
        ("weighted banded", Box::new(pb.weighted(1e6).unwrap())),
        (
            "weighted sparse",
            Box::new(pb.weighted_with(1e6, QrBackend::Sparse).unwrap()),
        ),
        ("eliminated qr", Box::new(pb.eliminated().unwrap())),
        (
            "eliminated cholesky",
            Box::new(pb.eliminated_with(FreeFactor::Cholesky).unwrap()),
        ),
    ];
    for (name, s) in solvers.iter_mut() {
        s.solve_into(&mut out).unwrap(); // warm
        let n = allocations_during(|| {
            for k in 0..10 {
                s.set_target(moving, &[k as f64 * 0.1, 1.0, 2.0]).unwrap();
                s.set_target(vel, &[0.0, k as f64, 1.0]).unwrap();
                s.solve_into(&mut out).unwrap();
            }
        });
        assert_eq!(n, 0, "{name}: {n} allocations in the replanning loop");
    }
    let mut coop =
        CoopProblem::new(vec![traj.clone(), traj.clone()], OperatorSpec::laplacian()).unwrap();
    coop.couple(0, 1, 1e6).unwrap();
    let id = coop.pin(0, 10, &[0.0, 0.0, 0.0]).unwrap();
    coop.pin(0, 400, &[1.0, 0.0, 0.0]).unwrap();
    let mut cs = coop.weighted(1e6).unwrap();
    let mut out2 = vec![0.0; 3000];
    cs.solve_into(&mut out2).unwrap();
    let n = allocations_during(|| {
        cs.set_target(id, &[0.5, 0.0, 0.0]).unwrap();
        cs.solve_into(&mut out2).unwrap();
    });
    assert_eq!(n, 0, "coop: {n} allocations");
}
