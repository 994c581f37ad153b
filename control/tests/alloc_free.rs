//! `PathController::step` allocates nothing (issue 4: allocation-free step), checked with a
//! counting global allocator. Only this test binary uses `unsafe` (the `GlobalAlloc` impl, which
//! forwards to the system allocator); the library itself is `#!\[deny(unsafe_code)\]`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use control::Measurement;

mod support;

struct Counting;

thread_local! {
    // Per thread: the test harness's other threads may allocate while the test runs.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocs() -> usize {
    ALLOCS.with(Cell::get)
}

fn count() {
    ALLOCS.with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every call unchanged to `System`, only counting allocations.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_save_restore_do_not_allocate() {
    // The counter works.
    let n0 = allocs();
    std::hint::black_box(Vec::<u64>::with_capacity(8));
    assert!(allocs() > n0);
    let setups = (1..=4)
        .map(|k| (format!("{k} (paper design)"), support::dlc_setup(k, 400)))
        .chain([1, 2, 3].map(|k| {
            (
                format!("{k} (actuator-aware design)"),
                support::aware_setup(k, 400),
            )
        }));
    for (kind, (mut c, meas)) in setups {
        let mut saved = Vec::with_capacity(64);
        let before = allocs();
        // The first step (global projection, forward pass of the speed profile) included.
        for m in &meas {
            std::hint::black_box(c.step(m, 0.01).unwrap());
        }
        saved.clear();
        c.save(&mut saved);
        c.restore(&saved).unwrap();
        let _ = c.step(
            &Measurement {
                x: f64::NAN,
                ..meas[0]
            },
            0.01,
        );
        let after = allocs();
        assert_eq!(
            after - before,
            0,
            "controller {kind}: {} allocations",
            after - before
        );
    }
}
