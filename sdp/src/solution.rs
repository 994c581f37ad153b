//! What a solve returns: a [`Status`] callers must match, the primal x, the dual matrices Z_k,
//! objective values and the final residuals.
//!
//! The criteria (both backends; clarabel's definitions, in the unscaled problem):
//! * res_primal = ‖F(x) − S‖∞ / max(1, ‖F₀‖∞ + ‖x‖∞ + ‖S‖∞), with S the slack iterate;
//! * res_dual = ‖Σ_k ⟨F_ki, Z_k⟩ − c_i‖∞ / max(1, ‖c‖∞ + ‖x‖∞ + ‖Z‖∞);
//! * gap = |cᵀx + Σ_k⟨F_k0, Z_k⟩| (absolute) and gap / max(1, min(|cᵀx|, |Σ⟨F_k0, Z_k⟩|))
//!   (relative);
//! * `Solved`: κ/τ ≤ 1, both residuals ≤ tol_feas and either gap ≤ its tolerance;
//! * `PrimalInfeasible`: Z ⪰ 0 with Σ⟨F_k0, Z_k⟩ < −tol_infeas_abs and
//!   ‖(⟨F_ki, Z_k⟩)_i‖∞ / max(1, ‖Z‖∞) < tol_infeas_rel·(−Σ⟨F_k0, Z_k⟩): then
//!   ⟨F(x), Z⟩ < 0 for every x, so no x has F(x) ⪰ 0;
//! * `DualInfeasible`: a direction d with Σ d_i F_ki ⪰ 0 (to the same relative tolerance) and
//!   cᵀd < −tol_infeas_abs: the objective is unbounded below along d;
//! * the `Almost…` statuses are the same tests with the `reduced_…` tolerances, used when the
//!   solver stops early (iteration limit, no progress, numerical trouble).

use nalgebra::DMatrix;

/// Outcome of a solve. Only `Solved` and `AlmostSolved` carry a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Converged to the full tolerances.
    Solved,
    /// Converged to the reduced tolerances only (the solver then stalled or hit a limit).
    AlmostSolved,
    /// No x satisfies the LMIs: `z` holds a certificate Z ⪰ 0 with Σ⟨F_ki, Z_k⟩ ≈ 0 and
    /// Σ⟨F_k0, Z_k⟩ = −1.
    PrimalInfeasible,
    /// `PrimalInfeasible` at the reduced tolerances.
    AlmostPrimalInfeasible,
    /// The objective is unbounded below: `x` holds a direction d with Σ d_i F_ki ⪰ 0 and
    /// cᵀd = −1.
    DualInfeasible,
    /// `DualInfeasible` at the reduced tolerances.
    AlmostDualInfeasible,
    /// `max_iter` iterations without meeting any criterion.
    MaxIterations,
    /// The step length fell below `min_terminate_step_length` or the residuals grew, without
    /// meeting any criterion.
    InsufficientProgress,
    /// A factorisation failed (e.g. the iterate left the cone through rounding).
    NumericalError,
}

impl Status {
    /// `Solved` or `AlmostSolved`: x and Z are a (possibly reduced-accuracy) solution.
    pub fn is_usable(self) -> bool {
        matches!(self, Self::Solved | Self::AlmostSolved)
    }

    /// Primal infeasible, at full or reduced tolerance.
    pub fn is_primal_infeasible(self) -> bool {
        matches!(self, Self::PrimalInfeasible | Self::AlmostPrimalInfeasible)
    }

    /// Dual infeasible (unbounded), at full or reduced tolerance.
    pub fn is_dual_infeasible(self) -> bool {
        matches!(self, Self::DualInfeasible | Self::AlmostDualInfeasible)
    }

    /// The name of the variant ("Solved", …).
    pub fn name(self) -> &'static str {
        match self {
            Self::Solved => "Solved",
            Self::AlmostSolved => "AlmostSolved",
            Self::PrimalInfeasible => "PrimalInfeasible",
            Self::AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
            Self::DualInfeasible => "DualInfeasible",
            Self::AlmostDualInfeasible => "AlmostDualInfeasible",
            Self::MaxIterations => "MaxIterations",
            Self::InsufficientProgress => "InsufficientProgress",
            Self::NumericalError => "NumericalError",
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Result of a solve (see the module docs for the criteria behind `status`).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// How the solve ended.
    pub status: Status,
    /// Primal x (for `DualInfeasible`: the unbounded direction, normalised to cᵀd = −1).
    pub x: Vec<f64>,
    /// Dual matrices Z_k ⪰ 0, one per block (for `PrimalInfeasible`: the certificate,
    /// normalised to Σ⟨F_k0, Z_k⟩ = −1).
    pub z: Vec<DMatrix<f64>>,
    /// cᵀx.
    pub primal_objective: f64,
    /// −Σ⟨F_k0, Z_k⟩ (the dual objective).
    pub dual_objective: f64,
    /// Interior-point iterations.
    pub iterations: u32,
    /// Final relative primal residual.
    pub res_primal: f64,
    /// Final relative dual residual.
    pub res_dual: f64,
    /// Final absolute duality gap.
    pub gap_abs: f64,
    /// Final relative duality gap.
    pub gap_rel: f64,
}

impl Solution {
    /// An unsolved placeholder for a problem of `n_vars` variables and the given block sizes.
    pub(crate) fn empty(n_vars: usize, dims: &[usize]) -> Self {
        Self {
            status: Status::NumericalError,
            x: vec![0.0; n_vars],
            z: dims.iter().map(|&n| DMatrix::zeros(n, n)).collect(),
            primal_objective: f64::NAN,
            dual_objective: f64::NAN,
            iterations: 0,
            res_primal: f64::NAN,
            res_dual: f64::NAN,
            gap_abs: f64::NAN,
            gap_rel: f64::NAN,
        }
    }
}
