//! `Plant::step` and `Plant::outputs` never allocate (counting global allocator).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use vehicle::{ModelKind, Plant, PlantInputs, PlantParams};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged and only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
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
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let mut sum = 0.0;
        for _ in 0..200 {
            plant.step(&u, 0.01).unwrap();
            sum += plant.outputs().r;
        }
        // A refused step (rollback path) does not allocate either.
        let _ = plant.step(&PlantInputs { mu: f64::NAN, ..u }, 0.01);
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert!(sum.is_finite());
        assert_eq!(
            after - before,
            0,
            "{model:?} allocated {} times",
            after - before
        );
    }
}
