//! Shared by the export-layer ABI tests: the demo model exported through `export_fmi2!`, and
//! the in-process driver of `fmi2::testing` over it.
//!
//! Every test crate that includes this module exports the 34 `fmi2*` symbols of the demo model
//! (one `export_fmi2!` per test binary) and calls them exactly as an importer would, directly
//! or through [`Fmu`]. [`running`] gives an initialized demo instance a few steps in.

#![allow(dead_code)]

#[path = "../demo_model.rs"]
pub mod demo_model;

pub use demo_model::{Demo, DemoVar};
pub use fmi2::sys::*;
pub use fmi2::testing::*;

fmi2::export_fmi2!(Demo);

/// The driver of one demo instance.
pub type Fmu = fmi2::testing::Fmu<Demo>;

/// Value references of the demo model.
pub const U: u32 = DemoVar::U as u32;
pub const K: u32 = DemoVar::K as u32;
pub const X0: u32 = DemoVar::X0 as u32;
pub const X: u32 = DemoVar::X as u32;
pub const LABEL: u32 = DemoVar::Label as u32;
pub const MODE: u32 = DemoVar::Mode as u32;
pub const FLAG: u32 = DemoVar::Flag as u32;
pub const PANIC_AT: u32 = DemoVar::PanicAt as u32;
pub const CALC: u32 = DemoVar::Calc as u32;
pub const H_MAX: u32 = DemoVar::HMax as u32;

/// Steps `n` times by `h` from the instance's current time; returns (time, x) after each,
/// as bit patterns.
pub fn run(f: &Fmu, n: usize, h: f64) -> Vec<(u64, u64)> {
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let t = f.last_successful_time();
        assert_eq!(f.step(t, h), OK, "{:?}", peek_logs(f.name()));
        out.push((f.last_successful_time().to_bits(), f.real(X).to_bits()));
    }
    out
}

/// An initialized instance with non-trivial parameters, after `steps` steps of 0.01.
pub fn running(steps: usize) -> Fmu {
    let f = Fmu::new("state");
    assert_eq!(f.set_real(X0, 2.0), OK);
    assert_eq!(f.set_string(LABEL, "serialized"), OK);
    f.init();
    assert_eq!(f.set_reals(&[U, K], &[0.3, 1.5]), OK);
    run(&f, steps, 0.01);
    f
}
