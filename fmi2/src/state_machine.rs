//! The FMI 2.0 Co-Simulation call-sequence state machine as data (FMI 2.0.4 section 4.2.4,
//! "State Machine of Calling Sequence from Master to Slave").
//!
//! Each function has one bit mask of the states it may be called in. pathfmu's `fmi2DoStep`
//! is synchronous, so `StepInProgress` is never entered (and `fmi2CancelStep` is never legal).
//! Beyond the standard's table, `fmi2FreeInstance` is also accepted in `Fatal` so that a host
//! can always release the memory of an instance that failed.

#![forbid(unsafe_code)]

/// States of the Co-Simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MachineState {
    /// After `fmi2Instantiate` (and after `fmi2Reset`).
    Instantiated = 1 << 0,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 1 << 1,
    /// After initialization or a successful `fmi2DoStep`.
    StepComplete = 1 << 2,
    /// An asynchronous step is running (never entered by pathfmu).
    StepInProgress = 1 << 3,
    /// `fmi2DoStep` returned `fmi2Discard`.
    StepFailed = 1 << 4,
    /// A step was canceled (never entered by pathfmu).
    StepCanceled = 1 << 5,
    /// After `fmi2Terminate`.
    Terminated = 1 << 6,
    /// A function returned `fmi2Error` from a failed computation.
    Error = 1 << 7,
    /// A function returned `fmi2Fatal` (e.g. a caught panic): only `fmi2FreeInstance` is accepted.
    Fatal = 1 << 8,
}

impl MachineState {
    /// Every state, for tables and tests.
    pub const ALL: [MachineState; 9] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::StepInProgress,
        MachineState::StepFailed,
        MachineState::StepCanceled,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    /// Name as used in the standard and in log messages.
    pub fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepInProgress => "stepInProgress",
            MachineState::StepFailed => "stepFailed",
            MachineState::StepCanceled => "stepCanceled",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
        }
    }

    /// Stable code for the FMU state byte format.
    pub fn code(self) -> u8 {
        (self as u32).trailing_zeros() as u8
    }

    /// Inverse of [`MachineState::code`].
    pub fn from_code(c: u8) -> Option<MachineState> {
        MachineState::ALL.iter().copied().find(|s| s.code() == c)
    }
}

/// The 34 FMI 2.0 common and Co-Simulation functions that take an instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Function {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

use MachineState as S;

const INST: u32 = S::Instantiated as u32;
const INIT: u32 = S::InitializationMode as u32;
const DONE: u32 = S::StepComplete as u32;
const PROG: u32 = S::StepInProgress as u32;
const FAIL: u32 = S::StepFailed as u32;
const CANC: u32 = S::StepCanceled as u32;
const TERM: u32 = S::Terminated as u32;
const ERR: u32 = S::Error as u32;
const FATAL: u32 = S::Fatal as u32;
/// Every state except `Fatal`.
const NOT_FATAL: u32 = INST | INIT | DONE | PROG | FAIL | CANC | TERM | ERR;

/// Allowed-state mask of every function (the standard's table, one row per function).
pub const ALLOWED: &[(Function, u32)] = &[
    (Function::GetTypesPlatform, NOT_FATAL | FATAL),
    (Function::GetVersion, NOT_FATAL | FATAL),
    (Function::SetDebugLogging, NOT_FATAL),
    (Function::Instantiate, 0), // only before an instance exists
    (
        Function::FreeInstance,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR | FATAL,
    ),
    (Function::SetupExperiment, INST),
    (Function::EnterInitializationMode, INST),
    (Function::ExitInitializationMode, INIT),
    (Function::Terminate, DONE | FAIL),
    (
        Function::Reset,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (Function::GetReal, INIT | DONE | FAIL | CANC | TERM | ERR),
    (Function::GetInteger, INIT | DONE | FAIL | CANC | TERM | ERR),
    (Function::GetBoolean, INIT | DONE | FAIL | CANC | TERM | ERR),
    (Function::GetString, INIT | DONE | FAIL | CANC | TERM | ERR),
    (Function::SetReal, INST | INIT | DONE),
    (Function::SetInteger, INST | INIT | DONE),
    (Function::SetBoolean, INST | INIT | DONE),
    (Function::SetString, INST | INIT | DONE),
    (
        Function::GetFMUstate,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (
        Function::SetFMUstate,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (
        Function::FreeFMUstate,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (
        Function::SerializedFMUstateSize,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (
        Function::SerializeFMUstate,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (
        Function::DeSerializeFMUstate,
        INST | INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (
        Function::GetDirectionalDerivative,
        INIT | DONE | FAIL | CANC | TERM | ERR,
    ),
    (Function::SetRealInputDerivatives, INST | INIT | DONE),
    (
        Function::GetRealOutputDerivatives,
        DONE | FAIL | CANC | TERM | ERR,
    ),
    (Function::DoStep, DONE),
    (Function::CancelStep, PROG),
    (Function::GetStatus, DONE | PROG | FAIL | TERM),
    (Function::GetRealStatus, DONE | PROG | FAIL | TERM),
    (Function::GetIntegerStatus, DONE | PROG | FAIL | TERM),
    (Function::GetBooleanStatus, DONE | PROG | FAIL | TERM),
    (Function::GetStringStatus, DONE | PROG | FAIL | TERM),
];

impl Function {
    /// The C name of the function.
    pub fn c_name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// Whether the function may be called in `state`.
    pub fn allowed_in(self, state: MachineState) -> bool {
        ALLOWED
            .iter()
            .find(|(f, _)| *f == self)
            .is_some_and(|(_, mask)| mask & state as u32 != 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_has_every_function_once() {
        assert_eq!(ALLOWED.len(), 34);
        for (i, (f, _)) in ALLOWED.iter().enumerate() {
            assert!(ALLOWED[i + 1..].iter().all(|(g, _)| g != f), "{f:?} twice");
        }
    }

    #[test]
    fn fatal_refuses_all_but_free_and_version_queries() {
        for (f, _) in ALLOWED {
            let ok = f.allowed_in(MachineState::Fatal);
            let expected = matches!(
                f,
                Function::FreeInstance | Function::GetTypesPlatform | Function::GetVersion
            );
            assert_eq!(ok, expected, "{f:?} in fatal");
        }
    }

    #[test]
    fn state_codes_round_trip() {
        for s in MachineState::ALL {
            assert_eq!(MachineState::from_code(s.code()), Some(s));
        }
    }
}
