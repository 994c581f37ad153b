//! What the MPC reports: its counters, the last sample's outcome, and the fallback warning that
//! the FMU logs.

use std::fmt;

use super::QpFailure;

/// A fallback the FMU should log (raised at most once per [`super::WARN_EVERY`] samples).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcWarning {
    /// Why this sample's QP failed.
    pub failure: QpFailure,
    /// Iterations the solver ran.
    pub iterations: u32,
    /// Fallbacks so far (this one included).
    pub fallbacks: u64,
    /// Fallbacks since the previous warning that were not warned about.
    pub suppressed: u64,
    /// What the command fell back to.
    pub source: Fallback,
}

impl fmt::Display for MpcWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "MPC: {} after {} iterations; command from {}; {} fallbacks so far ({} since the last warning not reported)",
            self.failure, self.iterations, self.source, self.fallbacks, self.suppressed
        )
    }
}

/// Where a fallback command came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fallback {
    /// Element `k` of the previous optimal sequence.
    Plan(usize),
    /// The reference steering u_ref,0 (no previous sequence left).
    Reference,
}

impl fmt::Display for Fallback {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fallback::Plan(k) => write!(f, "step {k} of the previous plan"),
            Fallback::Reference => write!(f, "the reference steering"),
        }
    }
}

/// Counters and the last sample's outcome.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MpcStats {
    /// QPs attempted.
    pub solves: u64,
    /// Samples that used the fallback command.
    pub fallbacks: u64,
    /// Solver iterations of the last sample.
    pub iterations: u32,
    /// The last sample's failure, if it fell back.
    pub last_failure: Option<QpFailure>,
}
