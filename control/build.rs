//! Static BLAS/LAPACK for clarabel's SDP support (used by `src/lmi`).
//!
//! clarabel's `sdp` feature calls the Fortran BLAS/LAPACK symbols (`dgemm_`, `dsyevr_`, `dpotrf_`,
//! …) through the `blas`/`lapack` crates; `blas-src`/`lapack-src` without a backend feature
//! select no provider, so this script provides one: Debian's **static** OpenBLAS archive (which
//! contains LAPACK) plus the static Fortran runtime it needs (`libgfortran.a`, `libquadmath.a`).
//! Linking them here, in `control`, makes every cdylib that depends on `control` self-contained.
//!
//! Finding (checked with a throwaway cdylib in /tmp that depends on `control` by path and calls
//! `synthesize`, release profile with thin LTO and stripped symbols, Debian 12, glibc 2.36):
//! `ldd` lists only linux-vdso, libm.so.6, libgcc_s.so.1, libc.so.6 and ld-linux-x86-64 (pthread
//! and dl are inside libc since glibc 2.34); `nm -D --defined-only` lists only the probe's own
//! `#[no_mangle]` function — no BLAS/LAPACK/gfortran symbol is exported. Loaded with ctypes it
//! returned the same γ* as the Rust test. The .so is ≈ 27 MB, almost all of it OpenBLAS's
//! DYNAMIC_ARCH kernels for every x86-64 CPU generation.
//!
//! Search order for OpenBLAS: the serial build (`openblas-serial/`, apt `libopenblas-serial-dev`,
//! no thread pool inside an FMU) if installed, else the pthread build (`openblas-pthread/`, apt
//! `libopenblas-pthread-dev`, the default of `libopenblas-dev`). With the pthread build the
//! synthesis pins OpenBLAS to one thread at run time; with either build it lets one solve run at
//! a time (`src/lmi/blas.rs`: the serial build is not safe for concurrent callers).
//! `PATHFMU_OPENBLAS_DIR` overrides the directory. Set `PATHFMU_BLAS_DYNAMIC=1` to link the
//! shared libraries instead (not self-contained; for machines without the static archives).

use std::env;
use std::path::{Path, PathBuf};

const MULTIARCH: &str = "/usr/lib/x86_64-linux-gnu";

fn first_existing(candidates: &[PathBuf], file: &str) -> Option<PathBuf> {
    candidates.iter().find(|d| d.join(file).is_file()).cloned()
}

fn gcc_lib_dirs() -> Vec<PathBuf> {
    // libgfortran.a / libquadmath.a live in the GCC private directory, e.g. /usr/lib/gcc/x86_64-linux-gnu/12.
    let root = Path::new("/usr/lib/gcc/x86_64-linux-gnu");
    let mut dirs: Vec<PathBuf> = match std::fs::read_dir(root) {
        Ok(rd) => rd.filter_map(|e| e.ok().map(|e| e.path())).collect(),
        Err(_) => Vec::new(),
    };
    // Newest GCC first (numeric sort on the directory name).
    dirs.sort_by_key(|d| {
        d.file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.split('.').next())
            .and_then(|n| n.parse::<u32>().ok())
            .unwrap_or(0)
    });
    dirs.reverse();
    dirs
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PATHFMU_OPENBLAS_DIR");
    println!("cargo:rerun-if-env-changed=PATHFMU_BLAS_DYNAMIC");

    if env::var("PATHFMU_BLAS_DYNAMIC").is_ok_and(|v| v == "1") {
        println!("cargo:rustc-link-lib=dylib=openblas");
        println!("cargo:rustc-link-lib=dylib=gfortran");
        return;
    }

    let mut blas_dirs: Vec<PathBuf> = Vec::new();
    if let Ok(d) = env::var("PATHFMU_OPENBLAS_DIR") {
        blas_dirs.push(PathBuf::from(d));
    }
    blas_dirs.push(PathBuf::from(format!("{MULTIARCH}/openblas-serial")));
    blas_dirs.push(PathBuf::from(format!("{MULTIARCH}/openblas-pthread")));
    blas_dirs.push(PathBuf::from(MULTIARCH));

    let blas_dir = first_existing(&blas_dirs, "libopenblas.a").unwrap_or_else(|| {
        panic!(
            "control/build.rs: no static libopenblas.a in {blas_dirs:?}; install the Debian \
             package libopenblas-serial-dev (or libopenblas-dev), set PATHFMU_OPENBLAS_DIR, or \
             set PATHFMU_BLAS_DYNAMIC=1"
        )
    });
    let gcc_dirs = gcc_lib_dirs();
    let gfortran_dir = first_existing(&gcc_dirs, "libgfortran.a").unwrap_or_else(|| {
        panic!(
            "control/build.rs: no static libgfortran.a under /usr/lib/gcc/x86_64-linux-gnu/*; \
             install the Debian package libgfortran-12-dev (or the one matching your GCC)"
        )
    });
    let quadmath_dir = first_existing(&gcc_dirs, "libquadmath.a");

    println!("cargo:rustc-link-search=native={}", blas_dir.display());
    println!("cargo:rustc-link-search=native={}", gfortran_dir.display());
    if let Some(q) = quadmath_dir.as_ref().filter(|q| *q != &gfortran_dir) {
        println!("cargo:rustc-link-search=native={}", q.display());
    }
    println!("cargo:rustc-link-lib=static=openblas");
    println!("cargo:rustc-link-lib=static=gfortran");
    if quadmath_dir.is_some() {
        println!("cargo:rustc-link-lib=static=quadmath");
    }
    // OpenBLAS (pthread build) and libgfortran need these system libraries; all are in the
    // allowed set of an FMU's dependencies.
    println!("cargo:rustc-link-lib=dylib=pthread");
    println!("cargo:rustc-link-lib=dylib=m");
}
