//! Seeded, deterministic property test ("fuzzing" without an external fuzzer): random
//! sequences of FMI calls with random arguments through the exported C ABI.
//!
//! Arguments include invalid value references, NaN/±inf/subnormal/huge values, strings that
//! are not UTF-8 or too long, NULL pointers wherever the layer must check for them, random
//! states, FMU states (valid, overwritten, corrupted or truncated serialized bytes) and the
//! demo model's deliberate panic. Pointers are never dangling: every non-NULL pointer points
//! to a live buffer of the stated length, and every FMU state passed in is live and came from
//! this FMU — the layer cannot be asked to survive undefined behaviour.
//!
//! Properties checked after every call:
//! 1. no panic escapes (one would abort the test process), the status is a valid fmi2Status
//!    (0–4; never fmi2Pending from a synchronous FMU);
//! 2. after fmi2Fatal, every function but fmi2FreeInstance returns fmi2Error;
//! 3. a call that returns fmi2Error leaves the instance unchanged (compared through a
//!    serialized FMU state), except fmi2ExitInitializationMode, whose failure enters `error`;
//! 4. fmi2GetReal with fmi2OK never reports a NaN or infinite value (the model and the layer
//!    only ever store finite values);
//! 5. bytes that fmi2SerializeFMUstate produced are accepted by fmi2DeSerializeFMUstate, and
//!    after fmi2SetFMUstate(s) the instance serializes to exactly the bytes of s;
//! 6. the FMU states left at the end can be freed (through the instance, or in fatal through
//!    another instance), and the instance can always be freed.
//!
//! CI runs 2,000 sequences; `PATHFMU_FUZZ_SEQUENCES=100000 cargo test -p fmi2 --test
//! fuzz_calls -- --nocapture` runs 10⁵ (about 10 s; `PATHFMU_FUZZ_SEED=<hex>` changes the base
//! seed) and prints coverage counts. A failure prints the seed and the calls of the failing
//! sequence. The same driver (`fuzz_driver/`) is the cargo-fuzz target in `fuzz/`, where the
//! fuzzer's input bytes make the choices instead of the seeded generator.

mod common;
mod fuzz_driver;

use common::*;
use fuzz_driver::{Rng, STATS, Trace, random_instantiate, run_seeded};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

fn sequences() -> u64 {
    std::env::var("PATHFMU_FUZZ_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2_000)
}

fn base_seed() -> u64 {
    std::env::var("PATHFMU_FUZZ_SEED")
        .ok()
        .and_then(|s| u64::from_str_radix(s.trim_start_matches("0x"), 16).ok())
        .unwrap_or(0x5041_5448_464d_5521)
}

#[test]
fn random_call_sequences_keep_the_properties() {
    init();
    let n = sequences();
    let base = base_seed();
    // Spread over two threads (the machine's cores); each sequence is independent and seeded.
    let threads = 2u64;
    let handles: Vec<_> = (0..threads)
        .map(|t| {
            std::thread::spawn(move || {
                let mut i = t;
                while i < n {
                    run_seeded(base ^ i.wrapping_mul(0x9e37_79b9_7f4a_7c15));
                    i += threads;
                }
            })
        })
        .collect();
    for h in handles {
        if let Err(e) = h.join() {
            std::panic::resume_unwind(e);
        }
    }
    let get = |a: &AtomicU64| a.load(Relaxed);
    let st: Vec<Vec<u64>> = STATS
        .statuses
        .iter()
        .map(|r| r.iter().map(get).collect())
        .collect();
    let machine: Vec<u64> = STATS.machine.iter().map(get).collect();
    // One string, one write: stderr is unbuffered, so a formatted eprintln! goes out in pieces
    // and the harness's "test … ok" lines of the other test can land inside the coverage line
    // (scripts/valgrind_abi.sh reads it with --nocapture).
    let coverage = format!(
        "fuzz_calls: {n} sequences (base seed {base:#x}), {} instances, {} calls kept every property\n\
         statuses [OK, Warning, Discard, Error, Fatal] by group: doStep {:?}, set {:?}, get {:?}, FMU state {:?}, other {:?}\n\
         calls made in state [instantiated, initializationMode, stepComplete, stepInProgress, stepFailed, stepCanceled, terminated, error, fatal]: {machine:?}",
        get(&STATS.instances),
        get(&STATS.calls),
        st[0],
        st[1],
        st[2],
        st[3],
        st[4]
    );
    {
        use std::io::Write;
        let mut err = std::io::stderr().lock();
        let _ = err.write_all(format!("{coverage}\n").as_bytes());
    }
    // The run reached every reachable state and both sides of the main functions.
    if n >= 2_000 {
        for (i, name) in [
            (0, "instantiated"),
            (1, "initializationMode"),
            (2, "stepComplete"),
            (4, "stepFailed"),
            (6, "terminated"),
            (7, "error"),
            (8, "fatal"),
        ] {
            assert!(machine[i] > 0, "no call was made in state {name}");
        }
        assert!(
            st[0][0] > 0 && st[0][2] > 0 && st[0][3] > 0 && st[0][4] > 0,
            "doStep OK/Discard/Error/Fatal: {:?}",
            st[0]
        );
        assert!(st[1][0] > 0 && st[1][3] > 0, "set OK/Error: {:?}", st[1]);
        assert!(st[2][0] > 0 && st[2][3] > 0, "get OK/Error: {:?}", st[2]);
        assert!(
            st[3][0] > 0 && st[3][3] > 0,
            "FMU state OK/Error: {:?}",
            st[3]
        );
    }
}

/// The generator is deterministic: the same seed gives the same calls.
#[test]
fn sequences_are_reproducible() {
    init();
    let calls = |seed| {
        let mut r = Rng::seeded(seed);
        let mut t = Trace {
            seed,
            calls: Vec::new(),
        };
        let (c, _) = random_instantiate(&mut r, &mut t);
        if !c.is_null() {
            // SAFETY: our instance.
            unsafe { fmi2FreeInstance(c) };
        }
        (t.calls, r.next())
    };
    assert_eq!(calls(42), calls(42));
    assert_ne!(calls(42).1, calls(43).1);
}
