//! Residuals, objective values and the termination tests of one iterate, in the units of the
//! unscaled problem (criteria: [`crate::solution`]).

use crate::settings::Settings;
use crate::solution::Status;

/// Scaled-space quantities of one iterate from which [`Info`] is computed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Raw {
    /// τ.
    pub tau: f64,
    /// κ.
    pub kappa: f64,
    /// cᵀx (unscaled, not divided by τ).
    pub dot_cx: f64,
    /// Σ⟨F_k0, Z_k⟩ (unscaled, not divided by τ).
    pub dot_bz: f64,
    /// ‖x‖∞, ‖S‖∞, ‖Z‖∞ (unscaled, not divided by τ).
    pub norm_x: f64,
    /// See `norm_x`.
    pub norm_s: f64,
    /// See `norm_x`.
    pub norm_z: f64,
    /// ‖S − F(x)·… − F₀τ‖∞ (primal residual r_z, unscaled).
    pub norm_rz: f64,
    /// ‖cτ − 𝓕*(Z)‖∞ (dual residual r_x, unscaled).
    pub norm_rx: f64,
    /// ‖𝓕*(Z)‖∞ (unscaled).
    pub norm_fz: f64,
    /// ‖S − 𝓕(x)‖∞ (unscaled).
    pub norm_s_minus_fx: f64,
}

/// The termination quantities of one iterate.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Info {
    /// cᵀx/τ.
    pub cost_primal: f64,
    /// −Σ⟨F_k0, Z_k⟩/τ.
    pub cost_dual: f64,
    /// Relative primal residual.
    pub res_primal: f64,
    /// Relative dual residual.
    pub res_dual: f64,
    /// |cost_primal − cost_dual|.
    pub gap_abs: f64,
    /// gap_abs / max(1, min(|cost_primal|, |cost_dual|)).
    pub gap_rel: f64,
    /// κ/τ.
    pub ktratio: f64,
    /// ‖𝓕*(Z)‖ / max(1, ‖Z‖).
    pub res_primal_inf: f64,
    /// ‖S − 𝓕(x)‖ / max(1, ‖x‖ + ‖S‖).
    pub res_dual_inf: f64,
    /// Σ⟨F_k0, Z_k⟩ (not divided by τ).
    pub dot_bz: f64,
    /// cᵀx (not divided by τ).
    pub dot_cx: f64,
}

impl Info {
    /// Info from the raw quantities and the data norms ‖F₀‖∞, ‖c‖∞.
    pub fn new(r: &Raw, norm_f0: f64, norm_c: f64) -> Self {
        let ti = 1.0 / r.tau;
        let cost_primal = r.dot_cx * ti;
        let cost_dual = -r.dot_bz * ti;
        let gap_abs = (cost_primal - cost_dual).abs();
        Self {
            cost_primal,
            cost_dual,
            res_primal: r.norm_rz * ti / (norm_f0 + (r.norm_x + r.norm_s) * ti).max(1.0),
            res_dual: r.norm_rx * ti / (norm_c + (r.norm_x + r.norm_z) * ti).max(1.0),
            gap_abs,
            gap_rel: gap_abs / cost_primal.abs().min(cost_dual.abs()).max(1.0),
            ktratio: r.kappa * ti,
            res_primal_inf: r.norm_fz / r.norm_z.max(1.0),
            res_dual_inf: r.norm_s_minus_fx / (r.norm_x + r.norm_s).max(1.0),
            dot_bz: r.dot_bz,
            dot_cx: r.dot_cx,
        }
    }

    /// All values finite.
    pub fn is_finite(&self) -> bool {
        [
            self.cost_primal,
            self.cost_dual,
            self.res_primal,
            self.res_dual,
            self.ktratio,
            self.res_primal_inf,
            self.res_dual_inf,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    /// The status this iterate earns at full (`reduced = false`) or reduced tolerances, if any.
    pub fn status(&self, s: &Settings, reduced: bool) -> Option<Status> {
        let (feas, gap_abs, gap_rel, inf_abs, inf_rel, kt) = if reduced {
            (
                s.reduced_tol_feas,
                s.reduced_tol_gap_abs,
                s.reduced_tol_gap_rel,
                s.reduced_tol_infeas_abs,
                s.reduced_tol_infeas_rel,
                s.reduced_tol_ktratio,
            )
        } else {
            (
                s.tol_feas,
                s.tol_gap_abs,
                s.tol_gap_rel,
                s.tol_infeas_abs,
                s.tol_infeas_rel,
                s.tol_ktratio,
            )
        };
        let solved = (self.gap_abs < gap_abs || self.gap_rel < gap_rel)
            && self.res_primal < feas
            && self.res_dual < feas;
        if self.ktratio <= 1.0 && solved {
            return Some(if reduced {
                Status::AlmostSolved
            } else {
                Status::Solved
            });
        }
        if self.ktratio > 1000.0 / kt {
            if self.dot_bz < -inf_abs && self.res_primal_inf < -inf_rel * self.dot_bz {
                return Some(if reduced {
                    Status::AlmostPrimalInfeasible
                } else {
                    Status::PrimalInfeasible
                });
            }
            if self.dot_cx < -inf_abs && self.res_dual_inf < -inf_rel * self.dot_cx {
                return Some(if reduced {
                    Status::AlmostDualInfeasible
                } else {
                    Status::DualInfeasible
                });
            }
        }
        None
    }
}
