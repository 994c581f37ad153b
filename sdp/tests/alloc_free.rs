//! `Solver::solve` allocates nothing: all work space comes from `Solver::new`. Checked with a
//! counting global allocator; only this test binary uses `unsafe` (the `GlobalAlloc` impl, which
//! forwards to the system allocator); the library is `#![forbid(unsafe_code)]`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod support;

use sdp::{Settings, Solver, Status};
use support::pathfmu::{self, Design, Step};

struct Counting;

thread_local! {
    // Per thread: the test harness's other threads may allocate while the test runs.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

fn allocs() -> usize {
    ALLOCS.with(Cell::get)
}

// SAFETY: forwards every call unchanged to `System`, only counting allocations.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solve_does_not_allocate() {
    let n0 = allocs();
    std::hint::black_box(Vec::<u64>::with_capacity(8));
    assert!(allocs() > n0, "the counter works");
    let design = Design::controller1();
    for step in [
        Step::MinGamma,
        Step::MinGain {
            g2: 6.1515f64.powi(2),
        },
    ] {
        let (p, _) = pathfmu::problem(&design, step);
        let mut solver = Solver::new(&p, &Settings::with_tol(1e-7)).unwrap();
        let before = allocs();
        let sol = solver.solve();
        let after = allocs();
        assert_eq!(sol.status, Status::Solved);
        assert!(sol.iterations > 10);
        assert_eq!(
            after - before,
            0,
            "{step:?}: {} allocations in solve()",
            after - before
        );
    }
}
