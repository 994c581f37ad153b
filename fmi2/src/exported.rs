//! The table of an FMU's 34 exported functions, filled by [`export_fmi2!`](crate::export_fmi2).
//!
//! The exported `fmi2*` symbols are what an importer loads; the table holds the same functions
//! as Rust function pointers, so that code linked with the FMU crate (the in-process test
//! driver `fmi2::testing`, the fuzz harness) calls exactly what an importer calls, without
//! naming the symbols. Each field has the bindgen type of `fmi-sys`, so building the table is
//! also the compile-time check of every exported signature.

#![forbid(unsafe_code)]

use crate::interface::Interface;
use crate::model::CoSimModel;
use crate::sys::*;
use std::sync::Arc;

/// The 34 FMI 2.0 Co-Simulation functions of one FMU (every field is `Some`).
#[allow(missing_docs)]
pub struct Functions {
    pub get_types_platform: fmi2GetTypesPlatformTYPE,
    pub get_version: fmi2GetVersionTYPE,
    pub set_debug_logging: fmi2SetDebugLoggingTYPE,
    pub instantiate: fmi2InstantiateTYPE,
    pub free_instance: fmi2FreeInstanceTYPE,
    pub setup_experiment: fmi2SetupExperimentTYPE,
    pub enter_initialization_mode: fmi2EnterInitializationModeTYPE,
    pub exit_initialization_mode: fmi2ExitInitializationModeTYPE,
    pub terminate: fmi2TerminateTYPE,
    pub reset: fmi2ResetTYPE,
    pub get_real: fmi2GetRealTYPE,
    pub get_integer: fmi2GetIntegerTYPE,
    pub get_boolean: fmi2GetBooleanTYPE,
    pub get_string: fmi2GetStringTYPE,
    pub set_real: fmi2SetRealTYPE,
    pub set_integer: fmi2SetIntegerTYPE,
    pub set_boolean: fmi2SetBooleanTYPE,
    pub set_string: fmi2SetStringTYPE,
    pub get_fmu_state: fmi2GetFMUstateTYPE,
    pub set_fmu_state: fmi2SetFMUstateTYPE,
    pub free_fmu_state: fmi2FreeFMUstateTYPE,
    pub serialized_fmu_state_size: fmi2SerializedFMUstateSizeTYPE,
    pub serialize_fmu_state: fmi2SerializeFMUstateTYPE,
    pub deserialize_fmu_state: fmi2DeSerializeFMUstateTYPE,
    pub get_directional_derivative: fmi2GetDirectionalDerivativeTYPE,
    pub set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE,
    pub get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE,
    pub do_step: fmi2DoStepTYPE,
    pub cancel_step: fmi2CancelStepTYPE,
    pub get_status: fmi2GetStatusTYPE,
    pub get_real_status: fmi2GetRealStatusTYPE,
    pub get_integer_status: fmi2GetIntegerStatusTYPE,
    pub get_boolean_status: fmi2GetBooleanStatusTYPE,
    pub get_string_status: fmi2GetStringStatusTYPE,
}

/// A [`CoSimModel`] exported by [`export_fmi2!`](crate::export_fmi2) in the crate that defines
/// it (implemented by the macro).
pub trait ExportedModel: CoSimModel {
    /// The exported functions.
    fn functions() -> &'static Functions;

    /// The interface the loaded library's instances share (built on first use).
    fn library_interface() -> Arc<Interface>;
}
