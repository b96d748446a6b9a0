//! A counting global allocator for the tests that check a control loop allocates nothing.
//!
//! A test binary installs it once and reads the count around the code under test:
//!
//! ```ignore
//! #[global_allocator]
//! static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;
//!
//! let n = mimic_alloc_count::allocations_during(|| controller.step(&input));
//! assert_eq!(n, 0);
//! ```
//!
//! Only the **calling thread's** allocations are counted: the test harness runs the other
//! tests of the same binary on other threads, and a process-wide counter would pick up their
//! set-up (that made such tests flaky on a clean clone). `alloc`, `alloc_zeroed` and
//! `realloc` each count as one allocation; `dealloc` counts nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with`: the allocator also runs while thread-local storage is torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// The system allocator, counting every allocation of the thread that makes it.
pub struct CountingAllocator;

// SAFETY: every call is forwarded unchanged to `System`; counting touches no allocator state.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations (and reallocations) the calling thread has made so far. Meaningful only in a
/// binary whose `#[global_allocator]` is [`CountingAllocator`]; elsewhere it stays 0.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Runs `f` and returns how many allocations it made on this thread, with its result.
pub fn allocations_during<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = allocations();
    let result = f();
    (allocations() - before, result)
}
