//! The parameter groups of each component, read off [`ControllerParams`]: the feedforward and
//! steering limits (lateral loop), the speed profile and the two longitudinal laws.

use super::ControllerParams;
use crate::lateral::feedforward::Feedforward;
use crate::lateral::limits::SteeringLimits;
use crate::longitudinal::exp_reaching::{ExpReachingSmc, ReachingLaw};
use crate::longitudinal::rbf_smc::RbfSmcParams;
use crate::longitudinal::speed_profile::SpeedProfileParams;
use crate::longitudinal::surface::SurfaceParams;
use crate::model::steady_state::{SteadyStateCornering, understeer_gradient};

impl ControllerParams {
    /// Wheelbase L = lf + lr \[m\].
    pub fn wheelbase(&self) -> f64 {
        self.lf + self.lr
    }

    /// Steady-state cornering of the design model: L and G from m_nom and the nominal
    /// stiffnesses (eq. 6, errata 1).
    pub fn cornering(&self) -> SteadyStateCornering {
        SteadyStateCornering {
            wheelbase: self.wheelbase(),
            understeer_gradient: understeer_gradient(
                self.m_nom, self.lf, self.lr, self.cf0, self.cr0,
            ),
        }
    }

    /// Feedforward (eq. 7–9) on [`ControllerParams::cornering`].
    pub fn feedforward(&self) -> Feedforward {
        Feedforward {
            cornering: self.cornering(),
            t_preview: self.t_preview,
        }
    }

    /// Steering limits (eq. 37–39) on [`ControllerParams::cornering`].
    pub fn steering_limits(&self) -> SteeringLimits {
        SteeringLimits {
            delta_max: self.delta_max,
            s_delta: self.s_delta,
            track: self.track,
            h_g: self.h_g,
            cornering: self.cornering(),
        }
    }

    /// Speed-profile parameters (eq. 51–57).
    pub fn speed_profile(&self) -> SpeedProfileParams {
        SpeedProfileParams {
            v_cruise: self.v_cruise,
            mu: self.mu_est,
            sf_v: self.sf_v,
            sf_ax: self.sf_ax,
            drive_share: self.drive_share,
            ax_max: self.ax_max,
            smoothing: self.profile_smoothing,
        }
    }

    fn surface(&self) -> SurfaceParams {
        SurfaceParams {
            xi: self.xi,
            int_max: self.int_max,
        }
    }

    /// RBF-SMC parameters (eq. 40–50); τ̂ band \[1/(1.2 m_max), 1/(0.9 m_min)\] (errata 19).
    pub fn rbf_smc(&self) -> RbfSmcParams {
        RbfSmcParams {
            surface: self.surface(),
            eta: self.eta,
            k_s: self.k_s,
            phi: self.phi,
            sigma_w: self.sigma_w,
            sigma_m: self.sigma_m,
            center_step: [self.rbf_step_e, self.rbf_step_i],
            width: self.rbf_width,
            dead_zone: self.dead_zone,
            leakage: self.leakage,
            tau0: 1.0 / self.m_nom,
            tau_min: 1.0 / (1.2 * self.m_max.max(self.m_nom)),
            tau_max: 1.0 / (0.9 * self.m_min.min(self.m_nom)),
            w_max: self.w_max,
            fx_min: self.fx_min,
            fx_max: self.fx_max,
        }
    }

    /// Controller 2's SMC (eq. 58, errata 21).
    pub fn exp_reaching_smc(&self) -> ExpReachingSmc {
        ExpReachingSmc {
            surface: self.surface(),
            m_nom: self.m_nom,
            eta: self.eta,
            k_s: self.k_s,
            phi: self.phi,
            reaching: if self.smc2_literal {
                ReachingLaw::Literal
            } else {
                ReachingLaw::ScaledByMass
            },
            fx_min: self.fx_min,
            fx_max: self.fx_max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tau_band_contains_nominal() {
        let r = ControllerParams::default().rbf_smc();
        assert!(r.tau_min < r.tau0 && r.tau0 < r.tau_max);
    }
}
