//! `Plant::step` and `Plant::outputs` never allocate (counting global allocator; only the
//! test's own thread is counted, the harness may allocate on other threads meanwhile).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use vehicle::{ModelKind, Plant, PlantInputs, PlantParams};

struct Counting;

thread_local! {
    // Const-initialised, no destructor: accessing it never allocates.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator unchanged and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn step_does_not_allocate() {
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let p = PlantParams {
            model,
            ..PlantParams::default()
        };
        let mut plant = Plant::new(&p).unwrap();
        let u = PlantInputs {
            delta_cmd: 0.05,
            fx_cmd: -3000.0,
            mu: 0.8,
            grade: 0.03,
        };
        let before = allocations();
        let mut sum = 0.0;
        for _ in 0..200 {
            plant.step(&u, 0.01).unwrap();
            sum += plant.outputs().r;
        }
        // A refused step (rollback path) does not allocate either.
        let _ = plant.step(&PlantInputs { mu: f64::NAN, ..u }, 0.01);
        let after = allocations();
        assert!(sum.is_finite());
        assert_eq!(
            after - before,
            0,
            "{model:?} allocated {} times",
            after - before
        );
    }
}
