//! The solve loops allocate nothing once the buffers are sized.
mod common;
use common::model;
use mimic_control::ik::{Ik, IkParams, Task};
use mimic_control::lqr_ik::{LqrIk, LqrIkParams};
use nalgebra::{DMatrix, Matrix3, Vector3};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    // Count only this thread's allocations (the test harness allocates on its own threads).
    static COUNT: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if COUNT.with(|c| c.get()) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn ik_step_and_lqr_ik_do_not_allocate() {
    let m = model("iiwa7.xml");
    let tcp = m.site_id("iiwa_tcp").unwrap();
    let levels = vec![
        vec![Task::position(tcp, Vector3::new(0.5, 0.2, 0.6))],
        vec![Task::orientation(tcp, Matrix3::identity())],
        vec![Task::com(Vector3::new(0.1, 0.0, 0.3))],
    ];
    let p = IkParams {
        w0: 0.01,
        w1: 0.1,
        ..IkParams::default()
    };
    let mut ik = Ik::new(&m, levels, p).unwrap();
    let mut q = vec![0.3, 0.6, -0.2, -1.0, 0.4, 0.7, 0.1];
    let mut dq = vec![0.0; 7];
    let mut lqr = LqrIk::new(3, 7, LqrIkParams::default()).unwrap();
    let j = DMatrix::from_fn(3, 7, |r, c| ((r * 7 + c) as f64).sin());
    let mut dq2 = [0.0; 7];
    ik.step(&m, &q, &mut dq).unwrap(); // warm-up
    let before = ALLOCS.load(Ordering::SeqCst);
    COUNT.with(|c| c.set(true));
    for _ in 0..50 {
        ik.step(&m, &q, &mut dq).unwrap();
        for (a, d) in q.iter_mut().zip(&dq) {
            *a += 0.1 * d;
        }
        lqr.control(&j, &[0.01, 0.02, -0.01], &[0.0; 7], &mut dq2)
            .unwrap();
    }
    COUNT.with(|c| c.set(false));
    let n = ALLOCS.load(Ordering::SeqCst) - before;
    assert_eq!(n, 0, "{n} allocations in 50 steps");
}
