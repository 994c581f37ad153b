//! Static BLAS/LAPACK for the clarabel backend (feature `clarabel`), as in `control/build.rs`.
//!
//! clarabel's `sdp` feature calls Fortran BLAS/LAPACK symbols through the `blas`/`lapack` crates,
//! whose `-src` crates without a backend feature select no provider. This script provides
//! Debian's static OpenBLAS (which contains LAPACK) and the static Fortran runtime, in the same
//! search order and with the same overrides as `control/build.rs`: `PATHFMU_OPENBLAS_DIR`, then
//! `openblas-serial/` (no thread pool), `openblas-pthread/`, the multiarch directory;
//! `PATHFMU_BLAS_DYNAMIC=1` links the shared libraries instead.
//!
//! Without the feature nothing is linked: the native solver is pure Rust.

use std::env;
use std::path::{Path, PathBuf};

const MULTIARCH: &str = "/usr/lib/x86_64-linux-gnu";

fn first_existing(candidates: &[PathBuf], file: &str) -> Option<PathBuf> {
    candidates.iter().find(|d| d.join(file).is_file()).cloned()
}

/// GCC private library directories (libgfortran.a, libquadmath.a), newest version first.
fn gcc_lib_dirs() -> Vec<PathBuf> {
    let root = Path::new("/usr/lib/gcc/x86_64-linux-gnu");
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    let major = |d: &PathBuf| {
        d.file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.split('.').next())
            .and_then(|n| n.parse::<u32>().ok())
            .unwrap_or(0)
    };
    dirs.sort_by_key(|d| std::cmp::Reverse(major(d)));
    dirs
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=PATHFMU_OPENBLAS_DIR");
    println!("cargo:rerun-if-env-changed=PATHFMU_BLAS_DYNAMIC");
    if env::var_os("CARGO_FEATURE_CLARABEL").is_none() {
        return;
    }
    if env::var("PATHFMU_BLAS_DYNAMIC").is_ok_and(|v| v == "1") {
        println!("cargo:rustc-link-lib=dylib=openblas");
        println!("cargo:rustc-link-lib=dylib=gfortran");
        return;
    }
    let mut blas_dirs: Vec<PathBuf> = Vec::new();
    if let Ok(d) = env::var("PATHFMU_OPENBLAS_DIR") {
        blas_dirs.push(PathBuf::from(d));
    }
    for sub in ["openblas-serial", "openblas-pthread"] {
        blas_dirs.push(PathBuf::from(format!("{MULTIARCH}/{sub}")));
    }
    blas_dirs.push(PathBuf::from(MULTIARCH));
    let blas_dir = first_existing(&blas_dirs, "libopenblas.a").unwrap_or_else(|| {
        panic!(
            "sdp/build.rs (feature `clarabel`): no static libopenblas.a in {blas_dirs:?}; install \
             libopenblas-serial-dev, set PATHFMU_OPENBLAS_DIR or PATHFMU_BLAS_DYNAMIC=1, or build \
             without the feature (--no-default-features)"
        )
    });
    let gcc_dirs = gcc_lib_dirs();
    let gfortran_dir = first_existing(&gcc_dirs, "libgfortran.a").unwrap_or_else(|| {
        panic!(
            "sdp/build.rs (feature `clarabel`): no static libgfortran.a under \
             /usr/lib/gcc/x86_64-linux-gnu/*; install libgfortran-12-dev (or your GCC's)"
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
    println!("cargo:rustc-link-lib=dylib=pthread");
    println!("cargo:rustc-link-lib=dylib=m");
}
