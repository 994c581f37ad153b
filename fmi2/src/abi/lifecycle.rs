//! The exported functions without array arguments: class queries, debug logging, setup,
//! initialization, terminate, reset, `fmi2DoStep`, `fmi2CancelStep`, and the three functions
//! pathfmu does not provide.

use super::{guard, slice, text};
use crate::model::CoSimModel;
use crate::state_machine::Function;
use crate::sys::*;
use std::ffi::c_char;

/// `fmi2GetTypesPlatform`
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging`
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    guard::<M>(c, Function::SetDebugLogging, |inst| {
        // SAFETY: array of n C strings from the importer.
        let Some(raw) = (unsafe { slice(categories, n) }) else {
            return inst.fail("fmi2SetDebugLogging: categories is NULL with nCategories > 0");
        };
        let mut names = Vec::with_capacity(raw.len());
        for &p in raw {
            // SAFETY: C string from the importer.
            match unsafe { text(p) } {
                Some(s) => names.push(s),
                None => return inst.fail("fmi2SetDebugLogging: a category is NULL or not UTF-8"),
            }
        }
        inst.set_debug_logging(on != 0, &names)
    })
}

/// `fmi2SetupExperiment`
pub fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: f64,
    start: f64,
    stop_defined: fmi2Boolean,
    stop: f64,
) -> fmi2Status {
    guard::<M>(c, Function::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tol_defined != 0).then_some(tol),
            start,
            (stop_defined != 0).then_some(stop),
        )
    })
}

/// `fmi2EnterInitializationMode`
pub fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::EnterInitializationMode, |inst| {
        inst.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`
pub fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::ExitInitializationMode, |inst| {
        inst.exit_initialization_mode()
    })
}

/// `fmi2Terminate`
pub fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::Terminate, |inst| inst.terminate())
}

/// `fmi2Reset`
pub fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::Reset, |inst| inst.reset())
}

/// `fmi2DoStep`
pub fn do_step<M: CoSimModel>(
    c: fmi2Component,
    t: f64,
    h: f64,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    guard::<M>(c, Function::DoStep, |inst| inst.do_step(t, h))
}

/// `fmi2CancelStep`: never legal (no asynchronous step can be in progress).
pub fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::CancelStep, |inst| {
        match inst.check(Function::CancelStep) {
            Err(s) => s,
            Ok(()) => crate::Status::Ok,
        }
    })
}

/// A function pathfmu does not provide (its capability flag is false): a logged error.
fn unsupported<M: CoSimModel>(c: fmi2Component, f: Function, why: &str) -> fmi2Status {
    guard::<M>(c, f, |inst| inst.unsupported(f, why))
}

/// `fmi2GetDirectionalDerivative` (not provided).
pub fn get_directional_derivative<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsupported::<M>(
        c,
        Function::GetDirectionalDerivative,
        "providesDirectionalDerivative = false",
    )
}

/// `fmi2SetRealInputDerivatives` (not provided).
pub fn set_real_input_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsupported::<M>(
        c,
        Function::SetRealInputDerivatives,
        "canInterpolateInputs = false",
    )
}

/// `fmi2GetRealOutputDerivatives` (not provided).
pub fn get_real_output_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsupported::<M>(
        c,
        Function::GetRealOutputDerivatives,
        "maxOutputDerivativeOrder = 0",
    )
}
