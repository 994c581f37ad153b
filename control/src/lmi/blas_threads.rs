//! Pins OpenBLAS to one thread before the first solve.
//!
//! Debian's static OpenBLAS is the pthread build unless the serial one is installed (see
//! `build.rs`). Its thread pool does not speed up the tiny dense blocks clarabel hands it (≤ 8×8
//! here) and is very costly on a loaded machine: measured 5 default syntheses took 43 s wall
//! (3 s CPU) with the default thread count on a 2-core host with load ≈ 12, against 6 s wall with
//! one thread; results also differed in the 8th digit between thread counts. One thread makes
//! the synthesis deterministic across hosts and cheap inside an FMU.
//!
//! `openblas_set_num_threads` exists in every OpenBLAS build (a no-op in the serial one). This is
//! an *import* of a symbol from the statically linked archive, not an export: the crate still
//! defines no C symbols.
#![allow(unsafe_code)]

use std::sync::Once;

unsafe extern "C" {
    fn openblas_set_num_threads(num_threads: std::ffi::c_int);
}

static ONCE: Once = Once::new();

/// Sets the OpenBLAS thread count to 1 (once per process).
pub(crate) fn single_thread() {
    ONCE.call_once(|| {
        // SAFETY: a plain setter without pointer arguments; OpenBLAS is initialised by its
        // constructor when the library is loaded, before any Rust code runs.
        unsafe { openblas_set_num_threads(1) }
    });
}
