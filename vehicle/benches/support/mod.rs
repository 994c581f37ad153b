//! The plant setup and clock shared by `benches/step.rs` and control's `examples/step_cost.rs`
//! (included there with `#[path]`): one 10 ms step of a plant warmed up into a steady turn, and
//! this thread's CPU time.

use vehicle::{Integrator, ModelKind, Plant, PlantInputs, PlantParams};

/// The timed step's inputs: a small steering angle and drive force on a dry, level road.
pub fn inputs() -> PlantInputs {
    PlantInputs {
        delta_cmd: 0.02,
        fx_cmd: 400.0,
        mu: 1.0,
        grade: 0.0,
    }
}

/// A plant of `model` (default parameters otherwise: 10 ms steps of 1 ms explicit midpoint
/// substeps) warmed up for 3 s into a steady turn, so the tyres are loaded and slipping.
#[allow(dead_code)] // control's step_cost example calls only warm_plant_with
pub fn warm_plant(model: ModelKind) -> Plant {
    warm_plant_with(model, Integrator::default())
}

/// [`warm_plant`] with the substep method `integrator`.
pub fn warm_plant_with(model: ModelKind, integrator: Integrator) -> Plant {
    let p = PlantParams {
        model,
        integrator,
        ..PlantParams::default()
    };
    let mut plant = Plant::new(&p).expect("default parameters are valid");
    for _ in 0..300 {
        plant.step(&inputs(), 0.01).expect("step");
    }
    plant
}

/// `struct timespec` of 64-bit Linux.
#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

unsafe extern "C" {
    /// POSIX `clock_gettime` (libc, linked into every Rust binary on Linux).
    fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
}

/// `CLOCK_THREAD_CPUTIME_ID` on Linux.
const CLOCK_THREAD_CPUTIME_ID: i32 = 3;

/// CPU time of this thread \[ns\] (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`: nanosecond
/// resolution, excludes the time the thread waited for a core), or None where the call fails.
/// (`/proc/thread-self/schedstat`, read before, advances in scheduler ticks: too coarse for a
/// pass of 1,000 controller steps of ≈ 1 µs.)
pub fn thread_cpu_ns() -> Option<u64> {
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable timespec for the duration of the call.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) };
    (rc == 0).then(|| t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64)
}
