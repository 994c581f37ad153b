//! One in-process driver for tests: it calls the exported `fmi2*` functions of the FMU linked
//! into the test binary, exactly as an importer would (through the function table that
//! [`export_fmi2!`](crate::export_fmi2) builds, [`ExportedModel::functions`]).
//!
//! - [`Fmu`]: the owner of one instance (freed on drop): instantiate, lifecycle, set/get by
//!   value reference or by name, `fmi2DoStep`, FMU state get/set/serialize, status queries;
//! - log capture: fmi-sys's C logger trampoline (which formats with `vsnprintf`, like an
//!   importer) forwards every message to the `log` crate, where [`init`] installs a logger that
//!   keeps the records per instance name ([`take_logs`], [`peek_logs`], [`has`]);
//! - [`CALLBACKS`] / [`NO_LOGGER`], [`unique_name`], the status constants.
//!
//! Enabled by the `testing` cargo feature (a dev-dependency feature: never in a packaged FMU).
//! The driver uses `unsafe` only to call the C functions with buffers it owns.

mod fmu;
mod logs;
mod state;
mod values;

pub use fmu::Fmu;
pub use log::Level;
pub use logs::{DELIBERATE_PANIC, Rec, has, init, peek_logs, take_logs};

use crate::ExportedModel;
use crate::sys::*;
use model_description::ModelInfo;
use std::ffi::{CStr, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicU64, Ordering};

/// `fmi2OK`
pub const OK: fmi2Status = fmi2Status_fmi2OK;
/// `fmi2Warning`
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
/// `fmi2Discard`
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
/// `fmi2Error`
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
/// `fmi2Fatal`
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// Name of the FMI status, for assertion messages.
pub fn status_name(s: fmi2Status) -> &'static str {
    match s {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "(invalid fmi2Status)",
    }
}

/// A variable as a test names it: its value reference, or its name in the declaration
/// (an unknown name panics: a bug in the test).
pub trait Var: Copy {
    /// The value reference in `info`.
    fn value_reference(self, info: &ModelInfo) -> u32;
}

impl Var for u32 {
    fn value_reference(self, _: &ModelInfo) -> u32 {
        self
    }
}

impl Var for &str {
    fn value_reference(self, info: &ModelInfo) -> u32 {
        info.by_name(self)
            .unwrap_or_else(|| panic!("{} declares no variable '{self}'", info.model_name))
            .value_reference
    }
}

impl<V: Var> Var for &V {
    fn value_reference(self, info: &ModelInfo) -> u32 {
        (*self).value_reference(info)
    }
}

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A process-unique instance name starting with `prefix`.
pub fn unique_name(prefix: &str) -> String {
    format!("{prefix}-{}", COUNTER.fetch_add(1, Ordering::Relaxed))
}

/// `fmi2CallbackFunctions` holding only the logger trampoline; shareable because the
/// component environment is NULL.
pub struct Callbacks(pub fmi2CallbackFunctions);
// SAFETY: the struct holds function pointers and a NULL environment only.
unsafe impl Sync for Callbacks {}

/// Callbacks with fmi-sys's C logger trampoline (formats with vsnprintf, like an importer).
pub static CALLBACKS: Callbacks = Callbacks(fmi2CallbackFunctions {
    logger: Some(logger::callback_logger_handler),
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: null_mut(),
});

/// Callbacks without a logger.
pub static NO_LOGGER: Callbacks = Callbacks(fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: null_mut(),
});

/// A pointer that may be NULL, as `*const c_char`, for raw calls.
pub fn cptr(s: Option<&CStr>) -> *const c_char {
    s.map_or(null(), CStr::as_ptr)
}

/// A NULL component environment, for completeness of raw callback structs.
pub fn null_env() -> *mut c_void {
    null_mut()
}

/// The function of the table (`export_fmi2!` fills every field).
fn function<T>(f: Option<T>) -> T {
    f.expect("export_fmi2! fills every function of the table")
}

/// The exported functions of `M`.
fn functions<M: ExportedModel>() -> &'static crate::Functions {
    M::functions()
}
