//! Leaks: instantiate → run → free cycles (with FMU states, strings and logging) must return
//! every byte the layer allocated. Measured with a counting global allocator, in a test binary
//! of its own with one test (plus an ignored one), so that nothing else allocates meanwhile.

mod common;

use common::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Mutex;
use std::sync::atomic::{AtomicI64, Ordering::SeqCst};

/// The system allocator, counting the bytes currently allocated.
struct Counting;

static LIVE: AtomicI64 = AtomicI64::new(0);

// SAFETY: forwards to the system allocator; only adds bookkeeping.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size() as i64, SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as i64, SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_add(new_size as i64 - layout.size() as i64, SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// The tests of this file run one at a time (the counter is process-wide).
static SERIAL: Mutex<()> = Mutex::new(());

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
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    init();
    // Warm up: lazily built statics (the interface, the log map) reach their final size.
    for i in 0..50 {
        cycle(i);
    }
    let before = LIVE.load(SeqCst);
    for i in 0..1_000 {
        cycle(i);
    }
    let after = LIVE.load(SeqCst);
    assert!(
        after - before < SLACK,
        "{} bytes still allocated after 1,000 cycles",
        after - before
    );
    failed_instantiations_leak_nothing();
}

/// Allocations of the test harness itself (results of other tests) may fall into a
/// measurement; a leak of 2 bytes per cycle already exceeds this.
const SLACK: i64 = 1024;

fn failed_instantiations_leak_nothing() {
    let bad = std::ffi::CString::new("{not the guid}").unwrap();
    let run = || {
        for k in [0u32, 1] {
            let name = std::ffi::CString::new("soak-bad").unwrap();
            let c = instantiate_raw(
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
    for _ in 0..20 {
        run();
    }
    let before = LIVE.load(SeqCst);
    for _ in 0..500 {
        run();
    }
    let leaked = LIVE.load(SeqCst) - before;
    assert!(
        leaked < SLACK,
        "{leaked} bytes still allocated after 1,000 failed instantiations"
    );
}

/// FMI 2.0.4 section 2.1.6: fmi2FreeInstance "frees all the allocated memory and other
/// resources that have been allocated by the functions of the FMU interface". FMU states the
/// master did not free are not released with their instance.
#[test]
#[ignore = "deviation: fmi2/src/abi.rs free_instance does not release FMU states still allocated for the instance"]
fn free_instance_releases_outstanding_fmu_states() {
    let _g = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    init();
    cycle(0);
    let before = LIVE.load(SeqCst);
    for _ in 0..100 {
        let f = Fmu::with("soak-states", false, None);
        f.init();
        let _forgotten = f.get_state();
        f.free();
    }
    let leaked = LIVE.load(SeqCst) - before;
    assert!(leaked < SLACK, "{leaked} bytes of 100 forgotten FMU states");
}
