//! Front steering angle limits (paper eq. 37–39, corrected per errata 16).
//!
//! δ_f = δ_ffw + δ_fb (eq. 37) is limited by the steering system δ_flim and by the steady-state
//! rollover threshold: with lateral acceleration a_y = vx r = vx² δ/(L + G vx²) and the rigid-body
//! rollover threshold a_y ≤ g b/(2 h_g) (b the track width), the rollover-prevention angle is
//! δ_frp = g b (L + G vx²)/(2 h_g vx²). The printed eq. (38) lacks g and never defines b
//! (errata 16). Eq. (39) writes min() of a signed angle, which would never limit a right turn: we
//! saturate the magnitude, |δ_f| ≤ min(S_δ δ_flim, S_δ δ_frp), keeping the sign.
//! For a C-class car b/(2 h_g) ≈ 1.4–1.6 > μ, so the rollover limit rarely binds.

use crate::feedforward::{G_ACC, VX_FLOOR};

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
}

impl SteeringLimits {
    /// Rollover-prevention angle δ_frp = g b (L + G vx²)/(2 h_g vx²) \[rad\] (eq. 38, errata 16);
    /// `steer_factor` = L + G vx² from the feedforward's design model. Uses max(|vx|, 0.5 m/s).
    pub fn rollover_limit(&self, vx: f64, steer_factor: f64) -> f64 {
        let v = vx.abs().max(VX_FLOOR);
        (G_ACC * self.track * steer_factor / (2.0 * self.h_g * v * v)).abs()
    }

    /// The magnitude bound min(S_δ δ_flim, S_δ δ_frp) \[rad\] (eq. 39, errata 16).
    pub fn bound(&self, vx: f64, steer_factor: f64) -> f64 {
        self.s_delta * self.delta_max.min(self.rollover_limit(vx, steer_factor))
    }

    /// Saturate δ magnitude to [`SteeringLimits::bound`], preserving the sign (eq. 39).
    pub fn apply(&self, delta: f64, vx: f64, steer_factor: f64) -> f64 {
        let b = self.bound(vx, steer_factor);
        delta.clamp(-b, b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LIM: SteeringLimits = SteeringLimits {
        delta_max: 0.5,
        s_delta: 0.9,
        track: 1.55,
        h_g: 0.54,
    };

    #[test]
    fn steering_system_limit_at_low_speed_both_signs() {
        // At 5 m/s the rollover angle is large: the steering system binds.
        assert!((LIM.apply(1.0, 5.0, 2.91) - 0.45).abs() < 1e-15);
        assert!((LIM.apply(-1.0, 5.0, 2.91) + 0.45).abs() < 1e-15);
        assert_eq!(LIM.apply(0.1, 5.0, 2.91), 0.1);
    }

    #[test]
    fn rollover_limit_binds_at_high_speed() {
        let (v, f) = (30.0, 2.91 + 0.002 * 900.0);
        let frp = G_ACC * 1.55 * f / (2.0 * 0.54 * v * v);
        assert!((LIM.rollover_limit(v, f) - frp).abs() < 1e-15);
        assert!(frp < 0.5);
        assert!((LIM.apply(-0.3, v, f) + 0.9 * frp).abs() < 1e-15);
        // The limit equals the steady-state angle at the rollover threshold a_y = g b/(2 h_g).
        let ay = v * v * frp / f;
        assert!((ay - G_ACC * 1.55 / (2.0 * 0.54)).abs() < 1e-12);
    }
}
