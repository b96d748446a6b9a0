//! Encoding a step into a warmed-up buffer allocates nothing (counted by a global
//! allocator that only counts on the thread under test).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use mimic_cosim::{Duration, Time, ValueRef};
use mimic_wire::{Assign, Envelope, Outcome, Reply, Request, TypedRefs, TypedValues, encode_into};

struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if ARMED.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if ARMED.with(Cell::get) {
            COUNT.with(|c| c.set(c.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    COUNT.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    COUNT.with(Cell::get)
}

#[test]
fn step_request_and_reply_encode_without_allocating_after_warm_up() {
    let request = Envelope::new(
        1,
        Request::Step {
            inputs: Assign {
                refs: TypedRefs {
                    f64: (0..8).map(ValueRef).collect(),
                    str: vec![ValueRef(9)],
                    ..Default::default()
                },
                values: TypedValues {
                    f64: vec![1.5; 8],
                    str: vec!["mode".into()],
                    ..Default::default()
                },
            },
            t_ns: Time(0),
            dt_ns: Duration(1_000_000),
            outputs: TypedRefs {
                f64: (10..20).map(ValueRef).collect(),
                ..Default::default()
            },
        },
    );
    let reply = Envelope::new(
        1,
        Reply::StepDone {
            outcome: Outcome::Complete,
            outputs: TypedValues {
                f64: vec![0.5; 10],
                bytes: vec![vec![1, 2, 3]],
                ..Default::default()
            },
        },
    );
    let mut buf = Vec::new();
    encode_into(&request, &mut buf).unwrap();
    encode_into(&reply, &mut buf).unwrap();
    assert!(
        allocations(|| drop(Vec::<u8>::with_capacity(8))) == 1,
        "the counter counts"
    );
    let n = allocations(|| {
        for _ in 0..1000 {
            encode_into(&request, &mut buf).unwrap();
            encode_into(&reply, &mut buf).unwrap();
        }
    });
    assert_eq!(n, 0, "encoding the step path allocated");
}
