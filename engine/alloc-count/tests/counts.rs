//! The allocator counts this thread's allocations and nothing else.

use mimic_alloc_count::{CountingAllocator, allocations, allocations_during};
use std::hint::black_box;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn alloc_zeroed_and_realloc_each_count_once() {
    let (n, v) = allocations_during(|| Vec::<u8>::with_capacity(16));
    assert_eq!(n, 1);
    let (n, _) = allocations_during(|| black_box(vec![0u64; 32]));
    assert_eq!(n, 1, "vec![0; n] goes through alloc_zeroed");
    let mut v = v;
    let (n, ()) = allocations_during(|| v.reserve_exact(1024));
    assert_eq!(n, 1, "growing is one realloc");
    let (n, ()) = allocations_during(|| drop(v));
    assert_eq!(n, 0, "freeing is not counted");
}

#[test]
fn other_threads_are_not_counted() {
    let before = allocations();
    let (n, ()) = allocations_during(|| {
        // the spawn itself allocates here; the worker's allocations are its own
        std::thread::spawn(|| {
            black_box((0..100).map(|k| vec![k; 10]).collect::<Vec<_>>());
        })
        .join()
        .unwrap()
    });
    assert!(n < 20, "{n} allocations counted on the spawning thread");
    assert!(allocations() >= before);
}

#[test]
fn work_without_allocation_counts_zero() {
    let mut buf = [0.0f64; 64];
    let (n, ()) = allocations_during(|| {
        for (k, x) in buf.iter_mut().enumerate() {
            *x = (k as f64).sqrt();
        }
    });
    assert_eq!(n, 0);
    assert!(buf[63] > 7.9);
}
