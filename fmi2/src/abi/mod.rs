//! The C ABI: the only module of pathfmu's FMI layer with `unsafe`.
//!
//! Every exported function goes through `guard` (`fmi2Instantiate` and `fmi2FreeInstance`, which
//! have no instance yet or any more, do the same themselves): null checks, conversion of C arrays
//! and strings into Rust slices and `&str`, and `catch_unwind` so that no panic ever crosses into
//! the importer (a panic becomes `fmi2Fatal`, logged, and the instance then refuses
//! everything but `fmi2FreeInstance`). [`crate::export_fmi2!`] generates the 34 `#[no_mangle]`
//! functions of an FMU crate, each a one-line forward to the generic function here.
//!
//! - this file: the guard and the conversions of C arguments;
//! - `instantiate.rs`: `fmi2Instantiate` (logger sink, resource location), `fmi2FreeInstance`,
//!   the unload hook;
//! - `lifecycle.rs`: the functions without array arguments (setup, initialization, terminate,
//!   reset, debug logging, `fmi2DoStep`, `fmi2CancelStep`, the unsupported ones);
//! - `values.rs`: `fmi2Get*` / `fmi2Set*`;
//! - `fmu_state.rs`: the boxes behind `fmi2FMUstate` and the six FMU-state functions;
//! - `status.rs`: the five status queries;
//! - `library_memory.rs`: the FMU's global allocator;
//! - `testing/` (feature `testing`): the in-process test driver, re-exported as `fmi2::testing`.

#![allow(
    clippy::missing_safety_doc,
    clippy::not_unsafe_ptr_arg_deref,
    non_snake_case
)]

mod fmu_state;
mod instantiate;
mod library_memory;
mod lifecycle;
mod status;
#[cfg(feature = "testing")]
pub mod testing;
mod values;

pub use fmu_state::{
    deserialize, free_fmu_state, get_fmu_state, serialize, serialized_size, set_fmu_state,
};
pub use instantiate::{free_instance, instantiate, unload};
pub use library_memory::{LibraryAllocator, arena_bytes_used, create_runtime_buffers};
pub use lifecycle::{
    cancel_step, do_step, enter_initialization_mode, exit_initialization_mode,
    get_directional_derivative, get_real_output_derivatives, get_types_platform, get_version,
    reset, set_debug_logging, set_real_input_derivatives, setup_experiment, terminate,
};
pub use status::{
    get_boolean_status, get_integer_status, get_real_status, get_status, get_string_status,
};
pub use values::{
    get_boolean, get_integer, get_real, get_string, set_boolean, set_integer, set_real, set_string,
};

use crate::Status;
use crate::instance::Instance;
use crate::model::CoSimModel;
use crate::state_machine::Function;
use crate::sys::*;
use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Upper bound on array lengths accepted from the importer (guards against garbage counts).
pub const MAX_ARRAY: usize = 1 << 20;

const ERROR: fmi2Status = fmi2Status_fmi2Error;

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Runs `body` on the instance behind `c` with panics caught.
pub(crate) fn guard<M: CoSimModel>(
    c: fmi2Component,
    f: Function,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    let p = c.cast::<Instance<M>>();
    // SAFETY: a non-null fmi2Component is a pointer returned by our fmi2Instantiate and not yet
    // freed (FMI 2.0 section 2.1.5: the importer passes back what instantiate returned).
    match catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *p }))) {
        Ok(s) => s.raw(),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            // SAFETY: as above; the panicking borrow has ended.
            let inst = unsafe { &mut *p };
            catch_unwind(AssertUnwindSafe(|| inst.fatal(f, &text)))
                .map_or(fmi2Status_fmi2Fatal, |s| s.raw())
        }
    }
}

/// A slice from a C array; `n == 0` gives an empty slice whatever the pointer.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() || n > MAX_ARRAY {
        None
    } else {
        // SAFETY: the importer guarantees `n` valid elements at `p` (FMI 2.0 section 2.1.7).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A mutable slice from a C array.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() || n > MAX_ARRAY {
        None
    } else {
        // SAFETY: as for `slice`; the importer owns the output buffer.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A `&str` from a C string (None for null or non-UTF-8).
unsafe fn text<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the importer passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}
