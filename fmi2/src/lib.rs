//! Generic FMI 2.0 Co-Simulation export layer, written once and used by every pathfmu FMU.
//!
//! - [`state_machine`]: the call-sequence state machine as data (allowed states per function).
//! - [`logger`]: messages through the importer's callback, with `"%s"` as the format.
//! - [`values`]: instance storage derived from the declaration (start values, typed access).
//! - [`instance`]: the safe implementation of every FMI function for a [`CoSimModel`].
//! - [`fmu_state`]: FMU state snapshots and their versioned, pointer-free byte format.
//! - [`uri`]: `fmuResourceLocation` parsing.
//! - [`abi`]: the only module with `unsafe`: pointer checks, slices, `catch_unwind` at every
//!   exported function. [`export_fmi2!`] generates the 34 `#[no_mangle]` functions of an FMU.

pub mod abi;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod state_machine;
pub mod uri;
pub mod values;

pub use fmi_sys::fmi2 as sys;
pub use logger::{Logger, STANDARD_LOG_CATEGORIES};
pub use model::{CoSimModel, Context, Interface, ModelError};
pub use state_machine::{Function, MachineState};
pub use values::{Value, Values};

/// FMI function status, mirrored from `fmi2Status` (worst status wins in [`Status::max`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// `fmi2OK`
    Ok = 0,
    /// `fmi2Warning`
    Warning = 1,
    /// `fmi2Discard`
    Discard = 2,
    /// `fmi2Error`
    Error = 3,
    /// `fmi2Fatal`
    Fatal = 4,
    /// `fmi2Pending` (never returned: doStep is synchronous)
    Pending = 5,
}

impl Status {
    /// The raw `fmi2Status` value.
    pub fn raw(self) -> sys::fmi2Status {
        self as sys::fmi2Status
    }
    /// The FMI name of the status.
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// Exports the 34 FMI 2.0 Co-Simulation functions for a [`CoSimModel`] type, as
/// `#[no_mangle] extern "C"` functions of the calling crate (the FMU's cdylib). Each is a
/// one-line forward into [`abi`]; each signature is checked against the bindgen-generated
/// function-pointer type of `fmi-sys` at compile time.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        mod fmi2_exports {
            use super::*;
            use $crate::abi;
            use $crate::instance::SetValue;
            use $crate::model_description::ScalarType;
            use $crate::state_machine::Function;
            use $crate::sys::*;
            use ::std::ffi::c_char;

            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char { abi::get_types_platform() }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char { abi::get_version() }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status {
                unsafe { abi::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(name: fmi2String, kind: fmi2Type, guid: fmi2String, resources: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component {
                unsafe { abi::instantiate::<M>(name, kind, guid, resources, functions, visible, logging_on) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) { unsafe { abi::free_instance::<M>(c) } }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetupExperiment(c: fmi2Component, tol_defined: fmi2Boolean, tol: fmi2Real, start: fmi2Real, stop_defined: fmi2Boolean, stop: fmi2Real) -> fmi2Status {
                abi::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status { abi::enter_initialization_mode::<M>(c) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status { abi::exit_initialization_mode::<M>(c) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status { abi::terminate::<M>(c) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status { abi::reset::<M>(c) }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status {
                unsafe { abi::get_values::<M, fmi2Real>(c, Function::GetReal, ScalarType::Real, vr, nvr, value, abi::real_of) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status {
                unsafe { abi::get_values::<M, fmi2Integer>(c, Function::GetInteger, ScalarType::Integer, vr, nvr, value, abi::integer_of) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status {
                unsafe { abi::get_values::<M, fmi2Boolean>(c, Function::GetBoolean, ScalarType::Boolean, vr, nvr, value, abi::boolean_of) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status {
                unsafe { abi::get_string::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status {
                unsafe { abi::set_values::<M, fmi2Real>(c, Function::SetReal, ScalarType::Real, vr, nvr, value, SetValue::Real) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status {
                unsafe { abi::set_values::<M, fmi2Integer>(c, Function::SetInteger, ScalarType::Integer, vr, nvr, value, SetValue::Integer) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status {
                unsafe { abi::set_values::<M, fmi2Boolean>(c, Function::SetBoolean, ScalarType::Boolean, vr, nvr, value, |b| SetValue::Boolean(b != 0)) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status {
                unsafe { abi::set_string::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status { unsafe { abi::get_fmu_state::<M>(c, state) } }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status { unsafe { abi::set_fmu_state::<M>(c, state) } }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status { unsafe { abi::free_fmu_state::<M>(c, state) } }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                unsafe { abi::serialized_size::<M>(c, state, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status {
                unsafe { abi::serialize::<M>(c, state, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status {
                unsafe { abi::deserialize::<M>(c, bytes, size, state) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetDirectionalDerivative(c: fmi2Component, _u: *const fmi2ValueReference, _nu: usize, _k: *const fmi2ValueReference, _nk: usize, _dk: *const fmi2Real, _du: *mut fmi2Real) -> fmi2Status {
                abi::unsupported::<M>(c, Function::GetDirectionalDerivative, "providesDirectionalDerivative = false")
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetRealInputDerivatives(c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *const fmi2Real) -> fmi2Status {
                abi::unsupported::<M>(c, Function::SetRealInputDerivatives, "canInterpolateInputs = false")
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetRealOutputDerivatives(c: fmi2Component, _vr: *const fmi2ValueReference, _n: usize, _o: *const fmi2Integer, _v: *mut fmi2Real) -> fmi2Status {
                abi::unsupported::<M>(c, Function::GetRealOutputDerivatives, "maxOutputDerivativeOrder = 0")
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_prior: fmi2Boolean) -> fmi2Status { abi::do_step::<M>(c, t, h, no_prior) }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status { abi::cancel_step::<M>(c) }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
                unsafe { abi::get_status::<M, fmi2Status>(c, Function::GetStatus, s, value, abi::status_none) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
                unsafe { abi::get_status::<M, fmi2Real>(c, Function::GetRealStatus, s, value, abi::status_real) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status {
                unsafe { abi::get_status::<M, fmi2Integer>(c, Function::GetIntegerStatus, s, value, abi::status_none) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
                unsafe { abi::get_status::<M, fmi2Boolean>(c, Function::GetBooleanStatus, s, value, abi::status_boolean) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status {
                unsafe { abi::get_status::<M, fmi2String>(c, Function::GetStringStatus, s, value, abi::status_none) }
            }

            // Every signature equals the bindgen type of fmi-sys (compile-time check).
            const _: () = {
                let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
                let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
                let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
                let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
                let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
                let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
                let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
                let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
                let _: fmi2TerminateTYPE = Some(fmi2Terminate);
                let _: fmi2ResetTYPE = Some(fmi2Reset);
                let _: fmi2GetRealTYPE = Some(fmi2GetReal);
                let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
                let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
                let _: fmi2GetStringTYPE = Some(fmi2GetString);
                let _: fmi2SetRealTYPE = Some(fmi2SetReal);
                let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
                let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
                let _: fmi2SetStringTYPE = Some(fmi2SetString);
                let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
                let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
                let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
                let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
                let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
                let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
                let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
                let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
                let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
                let _: fmi2DoStepTYPE = Some(fmi2DoStep);
                let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
                let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
                let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
                let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
                let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
                let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
            };
        }
        pub use fmi2_exports::*;
    };
}

#[doc(hidden)]
pub use model_description;
