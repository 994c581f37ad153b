//! Choosing the solver for a [`Problem`].

use crate::ipm::Solver;
use crate::problem::{Problem, SdpError};
use crate::settings::Settings;
use crate::solution::Solution;

/// Which solver runs a [`Problem`]; both return the same [`Solution`] form.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// This crate's interior-point method ([`Solver`]): pure Rust, allocation-free iterations.
    #[default]
    Native,
    /// clarabel with PSD triangle cones ([`crate::clarabel_backend`]; feature `clarabel`).
    #[cfg(feature = "clarabel")]
    Clarabel,
}

impl Backend {
    /// Solves `problem`; `Err` only for invalid data or settings (numerical outcomes are a
    /// [`crate::Status`]).
    pub fn solve(self, problem: &Problem, settings: &Settings) -> Result<Solution, SdpError> {
        match self {
            Self::Native => {
                let mut s = Solver::new(problem, settings)?;
                s.solve();
                Ok(s.into_solution())
            }
            #[cfg(feature = "clarabel")]
            Self::Clarabel => crate::clarabel_backend::solve(problem, settings),
        }
    }

    /// The backend's name ("native", "clarabel").
    pub fn name(self) -> &'static str {
        match self {
            Self::Native => "native",
            #[cfg(feature = "clarabel")]
            Self::Clarabel => "clarabel",
        }
    }
}

impl Solver {
    /// The solution of the last [`Solver::solve`], consuming the solver.
    pub fn into_solution(self) -> Solution {
        self.solution
    }

    /// The solution of the last [`Solver::solve`].
    pub fn solution(&self) -> &Solution {
        &self.solution
    }
}
