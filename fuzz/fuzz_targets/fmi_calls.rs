//! libFuzzer target: the input bytes drive one random sequence of FMI calls on the demo model
//! through the exported C ABI (`fmi2/tests/fuzz_driver`), which checks the layer's properties
//! after every call and panics (a crash for libFuzzer) when one is violated.
//!
//! The demo model's deliberate panics are caught by the layer (fmi2Fatal); the test helpers'
//! panic hook keeps them from reaching libFuzzer's abort-on-panic hook, every other panic
//! still does.

#![no_main]

#[path = "../../fmi2/tests/common/mod.rs"]
mod common;
#[path = "../../fmi2/tests/fuzz_driver/mod.rs"]
mod fuzz_driver;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    fuzz_driver::run_bytes(data);
});
