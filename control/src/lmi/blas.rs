//! OpenBLAS inside the synthesis: one thread, one caller at a time.
//!
//! `build.rs` links Debian's static OpenBLAS: the serial build (`libopenblas-serial-dev`, what
//! `scripts/setup.sh` installs) when present, else the pthread build.
//!
//! - **One caller at a time.** The serial build is not safe for concurrent calls from several
//!   threads: measured, four syntheses run at once on four threads (the four tests of
//!   `tests/lmi_synthesis.rs` under the default parallel test runner) made clarabel stop with
//!   `InsufficientProgress` or fail the verification, while the same tests on one thread, or with
//!   the pthread build, passed. An importer may well initialise several controller instances on
//!   a thread pool (libcosim does), so every clarabel solve holds [`exclusive`]'s process-wide
//!   lock (process-wide per loaded copy of the library, which has its own OpenBLAS). Syntheses of
//!   concurrent instances therefore run one after the other; stepping is not affected.
//! - **One thread.** With the pthread build the pool is pinned to one thread before the first
//!   solve. The pool does not speed up the tiny dense blocks clarabel hands it (≤ 8×8 here) and is
//!   very costly on a loaded machine: measured 5 default syntheses took 43 s wall (3 s CPU) with
//!   the default thread count on a 2-core host with load ≈ 12, against 6 s wall with one thread;
//!   results also differed in the 8th digit between thread counts. `openblas_set_num_threads`
//!   exists in every OpenBLAS build (a no-op in the serial one). This is an *import* of a symbol
//!   from the statically linked archive, not an export: the crate still defines no C symbols.
#![allow(unsafe_code)]

use std::sync::{Mutex, Once, PoisonError};

unsafe extern "C" {
    fn openblas_set_num_threads(num_threads: std::ffi::c_int);
}

/// Runs `f` (which may call BLAS/LAPACK, e.g. a clarabel SDP solve) with OpenBLAS pinned to one
/// thread and no other such call running in this process.
pub(crate) fn exclusive<R>(f: impl FnOnce() -> R) -> R {
    static ONE_THREAD: Once = Once::new();
    static CALLER: Mutex<()> = Mutex::new(());
    ONE_THREAD.call_once(|| {
        // SAFETY: a plain setter without pointer arguments; OpenBLAS is initialised by its
        // constructor when the library is loaded, before any Rust code runs.
        unsafe { openblas_set_num_threads(1) }
    });
    // A panic inside `f` leaves nothing of OpenBLAS half-done that a later caller could see
    // (clarabel's state is per solver), so a poisoned lock is simply taken over.
    let _one_at_a_time = CALLER.lock().unwrap_or_else(PoisonError::into_inner);
    f()
}
