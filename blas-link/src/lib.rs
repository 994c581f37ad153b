//! Static BLAS/LAPACK for clarabel's SDP cones, linked from a build script.
//!
//! clarabel's `sdp` feature calls the Fortran BLAS/LAPACK symbols (`dgemm_`, `dsyevr_`,
//! `dpotrf_`, …) through the `blas`/`lapack` crates, whose `-src` crates without a backend
//! feature select no provider. [`link`] provides one from Debian's static archives plus the
//! static Fortran runtime (`libgfortran.a`, `libquadmath.a`), so every cdylib that depends on
//! the calling crate is self-contained (`ldd`: the C runtime only). `control/build.rs` and
//! `sdp/build.rs` (feature `clarabel`) both call it, so the two can never link different
//! providers into one binary.
//!
//! **Providers** (environment variable `PATHFMU_BLAS`):
//! - `reference` (the default when its archives are installed): Netlib's reference BLAS and
//!   LAPACK (`libblas-dev`, `liblapack-dev`: `blas/libblas.a`, `lapack/liblapack.a`). The
//!   synthesis' matrices are at most 8 × 8 (clarabel's PSD cones), where OpenBLAS's optimised
//!   kernels buy nothing, and its `DYNAMIC_ARCH` build carries kernel sets for every x86-64
//!   CPU generation: ≈ 23 MB of a 28 MB `PathController.so`.
//! - `openblas`: Debian's static OpenBLAS (which contains LAPACK), the serial build
//!   (`openblas-serial/`) if installed, else the pthread build, else the multiarch directory;
//!   `PATHFMU_OPENBLAS_DIR` overrides the directory. The calling crate gets
//!   `cfg(pathfmu_openblas)` (it pins OpenBLAS's thread pool to one thread).
//!
//! If `PATHFMU_BLAS` is unset and the reference archives are missing, OpenBLAS is used with a
//! build warning. `PATHFMU_BLAS_DYNAMIC=1` links the shared OpenBLAS and libgfortran instead
//! (not self-contained; for machines without static archives).

use std::env;
use std::path::{Path, PathBuf};

const MULTIARCH: &str = "/usr/lib/x86_64-linux-gnu";

/// The BLAS/LAPACK a build links.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Provider {
    /// Netlib reference BLAS + LAPACK, static.
    Reference,
    /// OpenBLAS (BLAS + LAPACK in one archive), static.
    OpenBlas,
    /// The shared OpenBLAS (`PATHFMU_BLAS_DYNAMIC=1`).
    DynamicOpenBlas,
}

/// Prints the cargo directives that link the chosen provider and the Fortran runtime; `who`
/// names the calling build script in error messages. Panics (a build error) with the apt
/// package to install when an archive is missing.
pub fn link(who: &str) -> Provider {
    for var in [
        "PATHFMU_BLAS",
        "PATHFMU_OPENBLAS_DIR",
        "PATHFMU_BLAS_DYNAMIC",
    ] {
        println!("cargo:rerun-if-env-changed={var}");
    }
    println!("cargo::rustc-check-cfg=cfg(pathfmu_openblas)");
    if env::var("PATHFMU_BLAS_DYNAMIC").is_ok_and(|v| v == "1") {
        println!("cargo:rustc-cfg=pathfmu_openblas");
        println!("cargo:rustc-link-lib=dylib=openblas");
        println!("cargo:rustc-link-lib=dylib=gfortran");
        return Provider::DynamicOpenBlas;
    }
    let reference = reference_dirs();
    let provider = match env::var("PATHFMU_BLAS").ok().as_deref() {
        Some("reference") => {
            if reference.is_none() {
                panic!(
                    "{who}: PATHFMU_BLAS=reference but {MULTIARCH}/blas/libblas.a or \
                     {MULTIARCH}/lapack/liblapack.a is missing; install the Debian packages \
                     libblas-dev and liblapack-dev"
                );
            }
            Provider::Reference
        }
        Some("openblas") => Provider::OpenBlas,
        Some(other) => {
            panic!("{who}: PATHFMU_BLAS = '{other}'; expected 'reference' or 'openblas'")
        }
        None if reference.is_some() => Provider::Reference,
        None => {
            println!(
                "cargo:warning={who}: reference BLAS/LAPACK not installed (libblas-dev, \
                 liblapack-dev); linking OpenBLAS, whose kernels for every CPU make the FMU ≈ 25 MB larger"
            );
            Provider::OpenBlas
        }
    };
    match (provider, reference) {
        (Provider::Reference, Some((blas, lapack))) => {
            println!("cargo:rustc-link-search=native={}", lapack.display());
            println!("cargo:rustc-link-search=native={}", blas.display());
            println!("cargo:rustc-link-lib=static=lapack");
            println!("cargo:rustc-link-lib=static=blas");
        }
        _ => {
            let dir = openblas_dir(who);
            println!("cargo:rustc-cfg=pathfmu_openblas");
            println!("cargo:rustc-link-search=native={}", dir.display());
            println!("cargo:rustc-link-lib=static=openblas");
        }
    }
    link_fortran_runtime(who);
    provider
}

/// (BLAS directory, LAPACK directory) of Debian's reference archives, if both are installed.
fn reference_dirs() -> Option<(PathBuf, PathBuf)> {
    let blas = PathBuf::from(format!("{MULTIARCH}/blas"));
    let lapack = PathBuf::from(format!("{MULTIARCH}/lapack"));
    (blas.join("libblas.a").is_file() && lapack.join("liblapack.a").is_file())
        .then_some((blas, lapack))
}

fn openblas_dir(who: &str) -> PathBuf {
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Ok(d) = env::var("PATHFMU_OPENBLAS_DIR") {
        dirs.push(PathBuf::from(d));
    }
    for sub in ["openblas-serial", "openblas-pthread"] {
        dirs.push(PathBuf::from(format!("{MULTIARCH}/{sub}")));
    }
    dirs.push(PathBuf::from(MULTIARCH));
    first_existing(&dirs, "libopenblas.a").unwrap_or_else(|| {
        panic!(
            "{who}: no static libopenblas.a in {dirs:?}; install libopenblas-serial-dev, set \
             PATHFMU_OPENBLAS_DIR or PATHFMU_BLAS_DYNAMIC=1, or use PATHFMU_BLAS=reference"
        )
    })
}

/// libgfortran.a and libquadmath.a from the newest GCC's private directory, and the system
/// libraries they need (all in the allowed set of an FMU's dependencies).
fn link_fortran_runtime(who: &str) {
    let dirs = gcc_lib_dirs();
    let gfortran = first_existing(&dirs, "libgfortran.a").unwrap_or_else(|| {
        panic!(
            "{who}: no static libgfortran.a under /usr/lib/gcc/x86_64-linux-gnu/*; install \
             libgfortran-12-dev (or the one matching your GCC)"
        )
    });
    let quadmath = first_existing(&dirs, "libquadmath.a");
    println!("cargo:rustc-link-search=native={}", gfortran.display());
    if let Some(q) = quadmath.as_ref().filter(|q| *q != &gfortran) {
        println!("cargo:rustc-link-search=native={}", q.display());
    }
    println!("cargo:rustc-link-lib=static=gfortran");
    if quadmath.is_some() {
        println!("cargo:rustc-link-lib=static=quadmath");
    }
    println!("cargo:rustc-link-lib=dylib=pthread");
    println!("cargo:rustc-link-lib=dylib=m");
}

fn first_existing(candidates: &[PathBuf], file: &str) -> Option<PathBuf> {
    candidates.iter().find(|d| d.join(file).is_file()).cloned()
}

/// GCC private library directories, newest major version first.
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
