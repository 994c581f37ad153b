//! `fmi2GetStatus`, `fmi2GetRealStatus`, `fmi2GetIntegerStatus`, `fmi2GetBooleanStatus`,
//! `fmi2GetStringStatus`: only `fmi2LastSuccessfulTime` (Real) and `fmi2Terminated` (Boolean)
//! have an answer for a synchronous FMU; everything else is `fmi2Discard`.

#![forbid(unsafe_code)]

use super::Instance;
use crate::Status;
use crate::model::CoSimModel;
use crate::state_machine::Function;

/// `fmi2StatusKind` values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StatusKind {
    /// `fmi2DoStepStatus`
    DoStep,
    /// `fmi2PendingStatus`
    Pending,
    /// `fmi2LastSuccessfulTime`
    LastSuccessfulTime,
    /// `fmi2Terminated`
    Terminated,
}

impl StatusKind {
    /// From the raw `fmi2StatusKind`.
    pub(crate) fn from_raw(k: u32) -> Option<StatusKind> {
        match k {
            0 => Some(StatusKind::DoStep),
            1 => Some(StatusKind::Pending),
            2 => Some(StatusKind::LastSuccessfulTime),
            3 => Some(StatusKind::Terminated),
            _ => None,
        }
    }
}

/// Answer of a status query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StatusAnswer {
    /// Real answer.
    Real(f64),
    /// Boolean answer.
    Boolean(bool),
}

impl<M: CoSimModel> Instance<M> {
    /// `fmi2Get*Status` of `kind` (None for a kind the standard does not define).
    pub(crate) fn status_query(
        &mut self,
        f: Function,
        kind: Option<StatusKind>,
    ) -> Result<StatusAnswer, Status> {
        self.check(f)?;
        let answer = match (f, kind) {
            (Function::GetRealStatus, Some(StatusKind::LastSuccessfulTime)) => {
                Some(StatusAnswer::Real(self.clock.last_successful_time))
            }
            (Function::GetBooleanStatus, Some(StatusKind::Terminated)) => {
                Some(StatusAnswer::Boolean(self.clock.terminate))
            }
            _ => None,
        };
        match answer {
            Some(a) => Ok(a),
            None => {
                self.logger.log(
                    Status::Discard,
                    "logStatusDiscard",
                    &format!(
                        "{}: status kind {kind:?} is not available (fmi2DoStep is synchronous)",
                        f.c_name()
                    ),
                );
                Err(Status::Discard)
            }
        }
    }
}
