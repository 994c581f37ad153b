//! `PathController::step` allocates nothing (issue 4: allocation-free step), checked with a
//! counting global allocator. Controller 5 (MPC) with clarabel (`mpc_qp_solver` = 1; the
//! default is 2) is the exception that the test pins: each clarabel 0.11.1 QP solve makes exactly one
//! allocation of its own (its timers' per-solve map, freed by the next solve), so a step
//! allocates once per QP and never more, and the memory in use does not grow. With the native
//! QP solver (`mpc_qp_solver` = 2) controller 5 allocates nothing after its first step either. Only this test binary uses `unsafe` (the `GlobalAlloc` impl, which
//! forwards to the system allocator); the library itself is `#!\[deny(unsafe_code)\]`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use control::{Measurement, PathController};

mod support;

struct Counting;

thread_local! {
    // Per thread: the test harness's other threads may allocate while the test runs.
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
    static LIVE: Cell<isize> = const { Cell::new(0) };
}

fn live() -> isize {
    LIVE.with(Cell::get)
}

fn add_live(bytes: isize) {
    LIVE.with(|c| c.set(c.get() + bytes));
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
        add_live(layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        add_live(-(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        add_live(new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A save into `saved` (cleared, capacity reserved by the caller), a restore, and a step refused
/// for a non-finite measurement: the paths besides the step that must not allocate either.
fn save_restore_and_refuse(c: &mut PathController, saved: &mut Vec<f64>, meas: &Measurement) {
    saved.clear();
    c.save(saved);
    c.restore(saved).unwrap();
    let _ = c.step(
        &Measurement {
            x: f64::NAN,
            ..*meas
        },
        0.01,
    );
}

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
        save_restore_and_refuse(&mut c, &mut saved, &meas[0]);
        let after = allocs();
        assert_eq!(
            after - before,
            0,
            "controller {kind}: {} allocations",
            after - before
        );
    }
}

#[test]
fn mpc_step_allocates_only_clarabels_one_block_per_qp() {
    use control::lateral::LateralLaw;
    let (mut c, meas) = support::mpc_setup(1, 400);
    let solves = |c: &PathController| match c.lateral() {
        LateralLaw::Mpc(m) => m.stats().solves as usize,
        _ => unreachable!(),
    };
    let mut saved = Vec::with_capacity(c.state_len());
    // The first QP's allocation stays live until the second solve frees it.
    c.step(&meas[0], 0.01).unwrap();
    let (before, live_before, solves_before) = (allocs(), live(), solves(&c));
    for m in &meas[1..] {
        std::hint::black_box(c.step(m, 0.01).unwrap());
    }
    save_restore_and_refuse(&mut c, &mut saved, &meas[0]);
    let (n, qps) = (allocs() - before, solves(&c) - solves_before);
    assert_eq!(qps, meas.len() - 1);
    assert_eq!(n, qps, "{n} allocations in {qps} MPC steps");
    assert_eq!(live(), live_before, "memory in use grew");
}

#[test]
fn mpc_step_with_the_native_qp_solver_does_not_allocate() {
    use control::lateral::LateralLaw;
    use control::lateral::mpc::QpSolver;
    let (mut c, meas) = support::mpc_setup(2, 400);
    let law = |c: &PathController| match c.lateral() {
        LateralLaw::Mpc(m) => (m.solver(), m.stats()),
        _ => unreachable!(),
    };
    assert_eq!(law(&c).0, QpSolver::Native);
    let mut saved = Vec::with_capacity(c.state_len());
    c.step(&meas[0], 0.01).unwrap();
    let (before, live_before) = (allocs(), live());
    for m in &meas[1..] {
        std::hint::black_box(c.step(m, 0.01).unwrap());
    }
    save_restore_and_refuse(&mut c, &mut saved, &meas[0]);
    let n = allocs() - before;
    let st = law(&c).1;
    // Every sample solved its QP (no fallback path hides the solver).
    assert_eq!((st.solves, st.fallbacks), (meas.len() as u64, 0));
    assert_eq!(n, 0, "{n} allocations in {} MPC steps", meas.len() - 1);
    assert_eq!(live(), live_before, "memory in use changed");
}
