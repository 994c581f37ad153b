//! Leaks: instantiate → run → free cycles (with FMU states, strings and logging) must return
//! every byte the layer allocated. Measured with a global allocator that counts per thread, in
//! a test binary of its own.

mod common;

use common::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting per thread the bytes that thread allocated minus those it
/// freed (only on threads that switched counting on, so that the test harness's own
/// allocations on other threads do not disturb a measurement).
struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static LIVE: Cell<i64> = const { Cell::new(0) };
}

fn count(delta: i64) {
    let _ = COUNTING.try_with(|on| {
        if on.get() {
            let _ = LIVE.try_with(|l| l.set(l.get() + delta));
        }
    });
}

// SAFETY: forwards to the system allocator; only adds bookkeeping (const thread-locals, which
// never allocate).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size() as i64);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(-(layout.size() as i64));
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size as i64 - layout.size() as i64);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// Bytes this thread allocated (and has not freed) while `f` ran, after a warm-up run of
/// `warm_up` (lazily built statics reach their final size).
fn retained(warm_up: impl Fn(), f: impl FnOnce()) -> i64 {
    COUNTING.with(|c| c.set(true));
    warm_up();
    let before = LIVE.with(Cell::get);
    f();
    let after = LIVE.with(Cell::get);
    COUNTING.with(|c| c.set(false));
    after - before
}

/// One full cycle through the C ABI: instantiate, set every type, initialize, step, query,
/// FMU state get/serialize/deserialize/set/free, a few errors (logged), terminate, free.
fn cycle(i: usize) {
    let f = Fmu::with("soak", i & 1 == 0, None);
    assert_eq!(f.set_reals(&[X0, U], &[0.5, 1.0]), OK);
    assert_eq!(f.set_string(LABEL, &format!("run {i}")), OK);
    assert_eq!(f.set_integers(&[MODE], &[2]), OK);
    assert_eq!(f.set_booleans(&[FLAG], &[1]), OK);
    f.init();
    for n in 0..20 {
        assert_eq!(f.step(f64::from(n) * 0.01, 0.01), OK);
    }
    assert!(f.real(X).is_finite());
    assert_eq!(f.get_strings(&[LABEL]).0, OK);
    let st = f.get_state();
    let bytes = f.serialize(st);
    let (s, st2) = f.deserialize(&bytes);
    assert_eq!(s, OK);
    assert_eq!(f.set_state(st2), OK);
    f.free_state(st2);
    f.free_state(st);
    assert_eq!(f.set_real(X0, 1.0), ERROR);
    assert_eq!(f.step(9.0, 0.1), ERROR);
    assert_eq!(f.terminate(), OK);
    assert_eq!(f.reset(), OK);
    f.free();
}

#[test]
fn cycles_leak_nothing() {
    init();
    let leaked = retained(|| (0..50).for_each(cycle), || (0..1_000).for_each(cycle));
    assert_eq!(
        leaked, 0,
        "{leaked} bytes still allocated after 1,000 cycles"
    );
}

#[test]
fn failed_instantiations_leak_nothing() {
    init();
    let bad = std::ffi::CString::new("{not the guid}").unwrap();
    let run = || {
        for k in [0u32, 1] {
            let name = std::ffi::CString::new("soak-bad").unwrap();
            let c = Fmu::instantiate_raw(
                Some(&name),
                k,
                Some(&bad),
                Some(c"file:///nowhere"),
                &CALLBACKS.0,
                true,
            );
            assert!(c.is_null());
        }
        take_logs("soak-bad");
    };
    let leaked = retained(
        || (0..20).for_each(|_| run()),
        || (0..500).for_each(|_| run()),
    );
    assert_eq!(
        leaked, 0,
        "{leaked} bytes still allocated after 1,000 failed instantiations"
    );
}

/// FMI 2.0.4 section 2.1.6: fmi2FreeInstance "frees all the allocated memory and other
/// resources that have been allocated by the functions of the FMU interface". FMU states the
/// master did not free are not released with their instance.
#[test]
fn free_instance_releases_outstanding_fmu_states() {
    init();
    let forget = || {
        let f = Fmu::with("soak-states", false, None);
        f.init();
        let _forgotten = f.get_state();
        f.free();
    };
    let leaked = retained(|| cycle(0), || (0..100).for_each(|_| forget()));
    assert_eq!(leaked, 0, "{leaked} bytes of 100 forgotten FMU states");
}
