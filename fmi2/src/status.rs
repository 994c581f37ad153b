//! The FMI function status and its worst-status-wins order.

#![forbid(unsafe_code)]

use crate::sys;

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
