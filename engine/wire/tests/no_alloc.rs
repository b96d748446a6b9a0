//! Encoding a step into a warmed-up buffer allocates nothing (counted by a global
//! allocator that only counts on the thread under test).

use mimic_cosim::{Duration, Time, ValueRef};
use mimic_wire::{Assign, Envelope, Outcome, Reply, Request, TypedRefs, TypedValues, encode_into};

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    mimic_alloc_count::allocations_during(f).0
}

#[test]
fn step_request_and_reply_encode_without_allocating_after_warm_up() {
    let request = Envelope::new(
        1,
        Request::Step {
            inputs: Assign {
                refs: TypedRefs { f64: (0..8).map(ValueRef).collect(), str: vec![ValueRef(9)], ..Default::default() },
                values: TypedValues { f64: vec![1.5; 8], str: vec!["mode".into()], ..Default::default() },
            },
            t_ns: Time(0),
            dt_ns: Duration(1_000_000),
            outputs: TypedRefs { f64: (10..20).map(ValueRef).collect(), ..Default::default() },
        },
    );
    let reply = Envelope::new(
        1,
        Reply::StepDone {
            outcome: Outcome::Complete,
            outputs: TypedValues { f64: vec![0.5; 10], bytes: vec![vec![1, 2, 3]], ..Default::default() },
        },
    );
    let mut buf = Vec::new();
    encode_into(&request, &mut buf).unwrap();
    encode_into(&reply, &mut buf).unwrap();
    assert!(allocations(|| drop(std::hint::black_box(Vec::<u8>::with_capacity(8)))) == 1, "the counter counts");
    let n = allocations(|| {
        for _ in 0..1000 {
            encode_into(&request, &mut buf).unwrap();
            encode_into(&reply, &mut buf).unwrap();
        }
    });
    assert_eq!(n, 0, "encoding the step path allocated");
}
