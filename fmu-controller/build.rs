//! Links the FMU's cdylib with the FMI version script (only `fmi2*` symbols are exported) and
//! marks it not unloadable (`-z nodelete`).
fn main() {
    let dir = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let map = std::path::Path::new(&dir).join("../fmi2/exports.map");
    println!("cargo:rerun-if-changed={}", map.display());
    println!(
        "cargo:rustc-cdylib-link-arg=-Wl,--version-script={}",
        map.display()
    );
    // Never unmapped by dlclose: importers (fmpy's freeLibrary, parameter sweeps) unload and
    // reload FMUs while code of the binary may still be in use (OpenBLAS's worker threads in the
    // controller, thread-local destructors of the Rust runtime).
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
