//! Steady-state cornering of the single-track model (paper eq. 5–6, errata 1): the steering angle
//! that holds a curvature. Shared by the feedforward (eq. 7–9, [`crate::lateral::feedforward`]) and
//! the rollover limit (eq. 38, [`crate::lateral::limits`]).
//!
//! Steady cornering gives r = vx ρ (eq. 5) and r = vx δ/(L + G vx²) (eq. 6), so
//! δ = (L + G vx²) ρ with L = lf + lr the wheelbase and G = m (Cr lr − Cf lf)/(Cf Cr L) the
//! understeer gradient \[rad·s²/m\] (errata 1: the printed `C l` is Cf lf, and the result is the
//! steady-state steering angle).

/// Lowest speed used in the 1/vx² of the steady-state limits (eq. 9, 38) \[m/s\]: avoids a
/// division by zero at rest.
pub const VX_FLOOR: f64 = 0.5;

/// Understeer gradient G = m (Cr lr − Cf lf)/(Cf Cr (lf + lr)) \[rad·s²/m\] (eq. 6, errata 1).
pub fn understeer_gradient(m: f64, lf: f64, lr: f64, cf: f64, cr: f64) -> f64 {
    m * (cr * lr - cf * lf) / (cf * cr * (lf + lr))
}

/// The steady-state steering relation δ = (L + G vx²) ρ of one design model (eq. 6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyStateCornering {
    /// Wheelbase L = lf + lr \[m\].
    pub wheelbase: f64,
    /// Understeer gradient G \[rad·s²/m\] ([`understeer_gradient`]).
    pub understeer_gradient: f64,
}

impl SteadyStateCornering {
    /// Steady-state steering factor L + G vx² \[m\] (eq. 6): δ = factor · ρ.
    pub fn steer_factor(&self, vx: f64) -> f64 {
        self.wheelbase + self.understeer_gradient * vx * vx
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gradient_sign_and_value() {
        // Cr lr > Cf lf: understeer, G > 0.
        let g = understeer_gradient(1200.0, 1.015, 1.895, 1.0e5, 1.1e5);
        let expect = 1200.0 * (1.1e5 * 1.895 - 1.0e5 * 1.015) / (1.0e5 * 1.1e5 * 2.91);
        assert!((g - expect).abs() < 1e-15 && g > 0.0);
    }

    #[test]
    fn steer_factor_is_the_steady_state_angle_per_curvature() {
        // Kinematic at low speed, plus G vx² (eq. 6).
        let c = SteadyStateCornering {
            wheelbase: 2.91,
            understeer_gradient: 0.002,
        };
        assert_eq!(c.steer_factor(0.0), 2.91);
        assert!((c.steer_factor(20.0) - (2.91 + 0.8)).abs() < 1e-15);
        assert_eq!(c.steer_factor(-20.0), c.steer_factor(20.0));
    }
}
