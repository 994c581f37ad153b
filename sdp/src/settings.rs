//! Solver settings with defaults (the names and default values follow clarabel's, so that both
//! backends stop on the same criteria; see [`crate::solution`] for the criteria).

use crate::problem::SdpError;

/// Settings of both backends. Construct with `Settings { tol_feas: 1e-7, ..Default::default() }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Maximum interior-point iterations.
    pub max_iter: u32,
    /// Relative primal and dual residual tolerance.
    pub tol_feas: f64,
    /// Absolute duality-gap tolerance.
    pub tol_gap_abs: f64,
    /// Relative duality-gap tolerance.
    pub tol_gap_rel: f64,
    /// Absolute tolerance on −bᵀz (−cᵀx) of an infeasibility certificate.
    pub tol_infeas_abs: f64,
    /// Relative residual tolerance of an infeasibility certificate.
    pub tol_infeas_rel: f64,
    /// κ/τ ratio: a solution needs κ/τ ≤ 1; certificates are tested once κ/τ > 1000/tol_ktratio.
    pub tol_ktratio: f64,
    /// Reduced tolerances for `AlmostSolved`: feasibility.
    pub reduced_tol_feas: f64,
    /// Reduced absolute gap tolerance.
    pub reduced_tol_gap_abs: f64,
    /// Reduced relative gap tolerance.
    pub reduced_tol_gap_rel: f64,
    /// Reduced absolute certificate tolerance (`AlmostPrimalInfeasible`, `AlmostDualInfeasible`).
    pub reduced_tol_infeas_abs: f64,
    /// Reduced relative certificate tolerance.
    pub reduced_tol_infeas_rel: f64,
    /// Reduced κ/τ tolerance.
    pub reduced_tol_ktratio: f64,
    /// Largest fraction of the step to the cone boundary taken, in (0, 1): the native solver
    /// takes min(this, 0.9 + 0.09·α_aff) with α_aff the affine step length; clarabel takes this.
    pub max_step_fraction: f64,
    /// Stop with `InsufficientProgress` (after trying the previous iterate at reduced tolerance)
    /// when the step length falls below this.
    pub min_terminate_step_length: f64,
    /// Scale variables and blocks before solving (Ruiz-type, one scalar per block).
    pub equilibrate: bool,
    /// Equilibration passes.
    pub equilibrate_max_iter: u32,
    /// Bounds of the equilibration factors [1/b, b].
    pub equilibrate_bound: f64,
    /// Pivots of the Schur-complement Cholesky factor below this fraction of their own diagonal
    /// entry M_jj are raised to it (dynamic regularisation; iterative refinement against the
    /// unregularised matrix follows).
    pub dynamic_regularization_eps: f64,
    /// Iterative refinement steps of each Schur-complement solve (at most).
    pub iterative_refinement_max_iter: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_iter: 200,
            tol_feas: 1e-8,
            tol_gap_abs: 1e-8,
            tol_gap_rel: 1e-8,
            tol_infeas_abs: 1e-8,
            tol_infeas_rel: 1e-8,
            tol_ktratio: 1e-6,
            reduced_tol_feas: 1e-4,
            reduced_tol_gap_abs: 5e-5,
            reduced_tol_gap_rel: 5e-5,
            reduced_tol_infeas_abs: 5e-12,
            reduced_tol_infeas_rel: 5e-5,
            reduced_tol_ktratio: 1e-4,
            max_step_fraction: 0.99,
            min_terminate_step_length: 1e-4,
            equilibrate: true,
            equilibrate_max_iter: 10,
            equilibrate_bound: 1e4,
            dynamic_regularization_eps: 1e-13,
            iterative_refinement_max_iter: 3,
        }
    }
}

impl Settings {
    /// All tolerances set to `tol` (feasibility, gaps, certificates), the rest default: the
    /// setting `control/src/lmi` uses with clarabel (`tol` = 1e-7).
    pub fn with_tol(tol: f64) -> Self {
        Self {
            tol_feas: tol,
            tol_gap_abs: tol,
            tol_gap_rel: tol,
            ..Self::default()
        }
    }

    /// Checks every value; the message names the first bad one.
    pub fn validate(&self) -> Result<(), SdpError> {
        let bad = |name: &str, v: f64, req: &str| {
            Err(SdpError::InvalidSettings(format!("{name} = {v} {req}")))
        };
        let positive = [
            ("tol_feas", self.tol_feas),
            ("tol_gap_abs", self.tol_gap_abs),
            ("tol_gap_rel", self.tol_gap_rel),
            ("tol_infeas_abs", self.tol_infeas_abs),
            ("tol_infeas_rel", self.tol_infeas_rel),
            ("tol_ktratio", self.tol_ktratio),
            ("reduced_tol_feas", self.reduced_tol_feas),
            ("reduced_tol_gap_abs", self.reduced_tol_gap_abs),
            ("reduced_tol_gap_rel", self.reduced_tol_gap_rel),
            ("reduced_tol_infeas_abs", self.reduced_tol_infeas_abs),
            ("reduced_tol_infeas_rel", self.reduced_tol_infeas_rel),
            ("reduced_tol_ktratio", self.reduced_tol_ktratio),
            ("min_terminate_step_length", self.min_terminate_step_length),
            (
                "dynamic_regularization_eps",
                self.dynamic_regularization_eps,
            ),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0 && v < 1.0) {
                return bad(name, v, "must be in (0, 1)");
            }
        }
        if !(self.max_step_fraction > 0.0 && self.max_step_fraction < 1.0) {
            return bad(
                "max_step_fraction",
                self.max_step_fraction,
                "must be in (0, 1)",
            );
        }
        if !(self.equilibrate_bound.is_finite() && self.equilibrate_bound >= 1.0) {
            return bad("equilibrate_bound", self.equilibrate_bound, "must be ≥ 1");
        }
        if self.max_iter == 0 {
            return bad("max_iter", 0.0, "must be ≥ 1");
        }
        Ok(())
    }
}
