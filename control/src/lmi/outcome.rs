//! What a synthesis returns: the verified [`SynthesisResult`] or why there are no gains
//! ([`SynthesisError`]).

use std::fmt;

use super::Verification;
use crate::lateral::scheduling::ScheduledGains;
use crate::model::error_model::NX;

/// A verified synthesis.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisResult {
    /// The vertex gains K_1..K_4 (eq. 36) in the order of [`crate::lateral::scheduling`].
    pub gains: ScheduledGains,
    /// Step-1 optimum γ* (min γ over the vertex LMIs).
    pub gamma_star: f64,
    /// The γ = f·γ* certified by the returned gains.
    pub gamma: f64,
    /// Clarabel status of the final solve ("Solved", "AlmostSolved").
    pub status: String,
    /// Interior-point iterations, summed over both steps.
    pub iterations: u32,
    /// Wall-clock time of the whole synthesis including verification [s].
    pub solve_time_s: f64,
    /// Lyapunov matrix Q = P⁻¹ (physical units).
    pub q: [[f64; NX]; NX],
    /// A-posteriori margins.
    pub verification: Verification,
}

/// Why a synthesis produced no gains.
#[derive(Debug, Clone, PartialEq)]
pub enum SynthesisError {
    /// A design parameter or option is out of range (message names it and its value).
    InvalidParameters(String),
    /// The LMI set has no solution (primal infeasibility certificate).
    Infeasible {
        /// Which formulation.
        formulation: String,
        /// Solver status and explanation.
        detail: String,
    },
    /// Clarabel stopped without a usable solution.
    SolverFailed {
        /// Which step ("step 1: min γ²", "step 2: min gain energy").
        stage: String,
        /// Clarabel status or setup error.
        status: String,
    },
    /// The returned point does not pass the a-posteriori check.
    VerificationFailed {
        /// Which LMI or closed-loop check failed.
        which: String,
        /// The offending value (max eigenvalue / max real part; should be < 0).
        by: f64,
    },
}

impl fmt::Display for SynthesisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameters(m) => write!(f, "invalid LMI design parameters: {m}"),
            Self::Infeasible {
                formulation,
                detail,
            } => {
                write!(f, "LMI synthesis ({formulation}) is infeasible: {detail}")
            }
            Self::SolverFailed { stage, status } => {
                write!(f, "LMI solver failed in {stage}: {status}")
            }
            Self::VerificationFailed { which, by } => {
                write!(
                    f,
                    "LMI synthesis verification failed: {which}; value {by:.3e}"
                )
            }
        }
    }
}

impl std::error::Error for SynthesisError {}
