//! BLAS/LAPACK inside the synthesis: one caller at a time (and, with OpenBLAS, one thread).
//!
//! `build.rs` links a static BLAS/LAPACK through `blas-link`: the reference BLAS/LAPACK by
//! default, Debian's OpenBLAS with `PATHFMU_BLAS=openblas` (then `cfg(pathfmu_openblas)`).
//!
//! - **One caller at a time.** The serial OpenBLAS is not safe for concurrent calls from several
//!   threads: measured, four syntheses run at once on four threads (the four tests of
//!   `tests/lmi_synthesis.rs` under the default parallel test runner) made clarabel stop with
//!   `InsufficientProgress` or fail the verification, while the same tests on one thread, or with
//!   the pthread build, passed. An importer may well initialise several controller instances on
//!   a thread pool (libcosim does), so every clarabel solve holds [`exclusive`]'s process-wide
//!   lock (process-wide per loaded copy of the library, which has its own BLAS). Syntheses of
//!   concurrent instances therefore run one after the other; stepping is not affected. The lock
//!   is kept with the reference BLAS too: it costs nothing measurable next to a solve, and the
//!   concurrency tests then hold whichever provider is linked.
//! - **One thread (OpenBLAS only).** With the pthread build the pool is pinned to one thread
//!   before the first solve. The pool does not speed up the tiny dense blocks clarabel hands it
//!   (≤ 8×8 here) and is very costly on a loaded machine: measured 5 default syntheses took 43 s
//!   wall (3 s CPU) with the default thread count on a 2-core host with load ≈ 12, against 6 s
//!   wall with one thread; results also differed in the 8th digit between thread counts.
//!   `openblas_set_num_threads` exists in every OpenBLAS build (a no-op in the serial one). This
//!   is an *import* of a symbol from the statically linked archive, not an export: the crate
//!   still defines no C symbols of its own API.
//! - **LAPACK's error handler.** Reference LAPACK reports an illegal argument through `xerbla_`,
//!   whose Fortran version prints with Fortran I/O and then executes `STOP`: it would end the
//!   importer's process, and its I/O objects in the static `libgfortran.a` are not
//!   position-independent, so it cannot even be linked into a shared library. [`xerbla_`] below
//!   replaces it (OpenBLAS ships its own, so it is defined only with the reference provider): it
//!   records the routine and argument, returns to LAPACK (which then returns to clarabel with
//!   `info < 0`), and [`exclusive`] turns the record into an error of the solve. The symbol is not
//!   exported from the FMU (`fmi2/exports.map`).
#![allow(unsafe_code)]

#[cfg(not(pathfmu_openblas))]
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::{Mutex, PoisonError};

#[cfg(pathfmu_openblas)]
unsafe extern "C" {
    fn openblas_set_num_threads(num_threads: std::ffi::c_int);
}

/// The argument position of the last illegal-argument report of LAPACK (0: none since the
/// last [`exclusive`] call began).
#[cfg(not(pathfmu_openblas))]
static ILLEGAL_ARGUMENT: AtomicI32 = AtomicI32::new(0);

/// LAPACK's error handler for an illegal argument `*info` of routine `srname` (Fortran calling
/// convention: a blank-padded name with its length passed last). Records the report and returns.
///
/// # Safety
/// Called by LAPACK only, with `info` pointing to an integer (or null).
#[cfg(not(pathfmu_openblas))]
#[unsafe(no_mangle)]
pub unsafe extern "C" fn xerbla_(
    _srname: *const std::ffi::c_char,
    info: *const std::ffi::c_int,
    _srname_len: usize,
) {
    // SAFETY: LAPACK passes a pointer to its INFO integer; null is tolerated.
    let position = if info.is_null() { -1 } else { unsafe { *info } };
    ILLEGAL_ARGUMENT.store(position.max(1), Ordering::Relaxed);
}

/// Runs `f` (which may call BLAS/LAPACK, e.g. a clarabel SDP solve) with no other such call
/// running in this process (and OpenBLAS, if linked, pinned to one thread). With the reference
/// LAPACK, an illegal-argument report during `f` (see [`xerbla_`]) makes the result an error.
pub(crate) fn exclusive<R>(f: impl FnOnce() -> Result<R, String>) -> Result<R, String> {
    #[cfg(pathfmu_openblas)]
    {
        static ONE_THREAD: std::sync::Once = std::sync::Once::new();
        ONE_THREAD.call_once(|| {
            // SAFETY: a plain setter without pointer arguments; OpenBLAS is initialised by its
            // constructor when the library is loaded, before any Rust code runs.
            unsafe { openblas_set_num_threads(1) }
        });
    }
    static CALLER: Mutex<()> = Mutex::new(());
    // A panic inside `f` leaves nothing of the BLAS half-done that a later caller could see
    // (clarabel's state is per solver), so a poisoned lock is simply taken over.
    let _one_at_a_time = CALLER.lock().unwrap_or_else(PoisonError::into_inner);
    #[cfg(not(pathfmu_openblas))]
    ILLEGAL_ARGUMENT.store(0, Ordering::Relaxed);
    let result = f();
    #[cfg(not(pathfmu_openblas))]
    if let position @ 1.. = ILLEGAL_ARGUMENT.swap(0, Ordering::Relaxed) {
        return Err(format!(
            "LAPACK rejected argument {position} of a routine called by the SDP solver (xerbla)"
        ));
    }
    result
}

#[cfg(all(test, not(pathfmu_openblas)))]
mod tests {
    use super::exclusive;
    use std::ffi::{c_char, c_int};

    unsafe extern "C" {
        /// LAPACK's Cholesky factorisation (Fortran calling convention, hidden length last).
        fn dpotrf_(
            uplo: *const c_char,
            n: *const c_int,
            a: *mut f64,
            lda: *const c_int,
            info: *mut c_int,
            uplo_len: usize,
        );
    }

    fn dpotrf(uplo: u8, n: c_int, a: &mut [f64]) -> Result<c_int, String> {
        let mut info = 0;
        exclusive(|| {
            // SAFETY: `a` holds n × n values with leading dimension max(n, 1), `uplo` is one byte.
            unsafe {
                dpotrf_(
                    (&raw const uplo).cast(),
                    &n,
                    a.as_mut_ptr(),
                    &n.max(1),
                    &mut info,
                    1,
                );
            }
            Ok(info)
        })
    }

    #[test]
    fn an_illegal_lapack_argument_is_an_error_not_a_stop() {
        // 'X' is neither 'U' nor 'L': the Fortran xerbla would print and STOP the process
        let mut a = [4.0, 2.0, 2.0, 3.0];
        let e = dpotrf(b'X', 2, &mut a).unwrap_err();
        assert!(e.contains("argument 1") && e.contains("xerbla"), "{e}");
        // the record does not leak into the next call: a valid factorisation succeeds
        let mut a = [4.0, 2.0, 2.0, 3.0];
        assert_eq!(dpotrf(b'L', 2, &mut a), Ok(0));
        assert_eq!(a[0], 2.0); // L₁₁ = √4
        assert!((a[1] - 1.0).abs() < 1e-15 && (a[3] - 2f64.sqrt()).abs() < 1e-15);
    }
}
