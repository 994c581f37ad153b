//! The front steering command and its limits (paper eq. 37–39, corrected per errata 16).
//!
//! δ_f = δ_ffw + δ_fb (eq. 37) is limited by the steering system δ_flim and by the steady-state
//! rollover threshold: with lateral acceleration a_y = vx r = vx² δ/(L + G vx²) (eq. 6,
//! [`crate::model::steady_state`]) and the rigid-body rollover threshold a_y ≤ g b/(2 h_g) (b the
//! track width), the rollover-prevention angle is δ_frp = g b (L + G vx²)/(2 h_g vx²) (eq. 38).
//! The printed eq. (38) lacks g and never defines b (errata 16). Eq. (39) writes min() of a signed
//! angle, which would never limit a right turn: we saturate the magnitude,
//! |δ_f| ≤ min(S_δ δ_flim, S_δ δ_frp), keeping the sign.
//! For a C-class car b/(2 h_g) ≈ 1.4–1.6 > μ, so the rollover limit rarely binds.

use crate::model::G_ACC;
use crate::model::steady_state::{SteadyStateCornering, VX_FLOOR};

/// Steering limit parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringLimits {
    /// Steering-system limit of the front wheel angle δ_flim \[rad\].
    pub delta_max: f64,
    /// Safety factor S_δ ∈ (0, 1] (paper: 0.9).
    pub s_delta: f64,
    /// Track width b \[m\].
    pub track: f64,
    /// Height of the centre of mass h_g \[m\].
    pub h_g: f64,
    /// Steady-state cornering of the design model (L + G vx² of eq. 38).
    pub cornering: SteadyStateCornering,
}

/// The limited steering command of one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteeringCommand {
    /// δ_cmd = sat(δ_ffw + δ_fb) (eq. 37, 39) \[rad\].
    pub delta_cmd: f64,
    /// The magnitude bound applied (eq. 39) \[rad\].
    pub delta_limit: f64,
}

impl SteeringLimits {
    /// Rollover-prevention angle δ_frp = g b (L + G vx²)/(2 h_g vx²) \[rad\] (eq. 38, errata 16).
    /// Uses max(|vx|, [`VX_FLOOR`]).
    pub fn rollover_limit(&self, vx: f64) -> f64 {
        let v = vx.abs().max(VX_FLOOR);
        let steer_factor = self.cornering.steer_factor(vx);
        (G_ACC * self.track * steer_factor / (2.0 * self.h_g * v * v)).abs()
    }

    /// The magnitude bound min(S_δ δ_flim, S_δ δ_frp) \[rad\] (eq. 39, errata 16).
    pub fn bound(&self, vx: f64) -> f64 {
        self.s_delta * self.delta_max.min(self.rollover_limit(vx))
    }

    /// Saturate δ magnitude to [`SteeringLimits::bound`], preserving the sign (eq. 39).
    pub fn apply(&self, delta: f64, vx: f64) -> f64 {
        let b = self.bound(vx);
        delta.clamp(-b, b)
    }

    /// The steering command δ_f = δ_ffw + δ_fb (eq. 37), limited (eq. 39).
    pub fn command(&self, delta_ffw: f64, delta_fb: f64, vx: f64) -> SteeringCommand {
        let delta_limit = self.bound(vx);
        SteeringCommand {
            delta_cmd: (delta_ffw + delta_fb).clamp(-delta_limit, delta_limit),
            delta_limit,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Track 1.55 m, h_g 0.54 m, L = 2.91 m, G = 0.002 rad·s²/m.
    const LIM: SteeringLimits = SteeringLimits {
        delta_max: 0.5,
        s_delta: 0.9,
        track: 1.55,
        h_g: 0.54,
        cornering: SteadyStateCornering {
            wheelbase: 2.91,
            understeer_gradient: 0.002,
        },
    };

    #[test]
    fn steering_system_limit_at_low_speed_both_signs() {
        // At 5 m/s the rollover angle is large: the steering system binds.
        assert!((LIM.apply(1.0, 5.0) - 0.45).abs() < 1e-15);
        assert!((LIM.apply(-1.0, 5.0) + 0.45).abs() < 1e-15);
        assert_eq!(LIM.apply(0.1, 5.0), 0.1);
    }

    #[test]
    fn rollover_limit_binds_at_high_speed() {
        let (v, f) = (30.0, 2.91 + 0.002 * 900.0);
        let frp = G_ACC * 1.55 * f / (2.0 * 0.54 * v * v);
        assert!((LIM.rollover_limit(v) - frp).abs() < 1e-15);
        assert!(frp < 0.5);
        assert!((LIM.apply(-0.3, v) + 0.9 * frp).abs() < 1e-15);
        // The limit equals the steady-state angle at the rollover threshold a_y = g b/(2 h_g).
        let ay = v * v * frp / f;
        assert!((ay - G_ACC * 1.55 / (2.0 * 0.54)).abs() < 1e-12);
    }

    #[test]
    fn command_is_the_limited_sum_of_feedforward_and_feedback() {
        let c = LIM.command(0.3, -0.1, 5.0);
        assert_eq!((c.delta_cmd, c.delta_limit), (0.3 + -0.1, LIM.bound(5.0)));
        let c = LIM.command(0.4, 0.3, 5.0);
        assert_eq!(c.delta_cmd, c.delta_limit);
        let c = LIM.command(-0.4, -0.3, 5.0);
        assert_eq!(c.delta_cmd, -c.delta_limit);
    }
}
