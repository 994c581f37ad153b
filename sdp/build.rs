//! Static BLAS/LAPACK for the clarabel backend (feature `clarabel`), linked by `blas-link`
//! exactly as `control/build.rs` does (same provider, same overrides). Without the feature
//! nothing is linked: the native solver is pure Rust.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo::rustc-check-cfg=cfg(pathfmu_openblas)");
    if std::env::var_os("CARGO_FEATURE_CLARABEL").is_some() {
        blas_link::link("sdp/build.rs (feature `clarabel`)");
    }
}
