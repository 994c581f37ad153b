//! Static BLAS/LAPACK for clarabel's SDP support (used by `src/lmi`), linked by
//! `blas-link` (its docs give the providers and the overrides): the reference BLAS/LAPACK by
//! default, OpenBLAS with `PATHFMU_BLAS=openblas`. Linking them here, in `control`, makes every
//! cdylib that depends on `control` self-contained.
//!
//! Finding (checked with a throwaway cdylib depending on `control` and calling `synthesize`,
//! release profile with thin LTO, Debian 12, glibc 2.36): `ldd` lists only linux-vdso,
//! libm.so.6, libgcc_s.so.1, libc.so.6 and ld-linux-x86-64, and `nm -D --defined-only` only the
//! probe's own `#[no_mangle]` function — no BLAS/LAPACK/gfortran symbol is exported.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    blas_link::link("control/build.rs");
}
