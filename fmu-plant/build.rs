//! Links the FMU's cdylib with the FMI version script (only `fmi2*` symbols are exported).
//!
//! The library is unloadable: `dlclose` of its last reference runs the unload hook of the export
//! layer (which frees the interface the library built) and unmaps it, so importers that load and
//! unload the FMU per run (fmpy's `simulate_fmu` extracts it anew each time) get everything back.
fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let map = std::path::Path::new(&dir).join("../fmi2/exports.map");
    println!("cargo:rerun-if-changed={}", map.display());
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        map.display()
    );
    // The map hides `xerbla_`, which only the controller's LAPACK defines; rustc passes
    // --no-undefined-version, so allow map entries without a definition here.
    println!("cargo:rustc-cdylib-link-arg=-Wl,--undefined-version");
}
