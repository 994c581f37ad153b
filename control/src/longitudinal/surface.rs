//! The sliding surface shared by both longitudinal laws (paper eq. 44, errata 20): the RBF-SMC of
//! controllers 1, 3, 4 ([`super::rbf_smc`]) and the exponential-reaching SMC of controller 2
//! ([`super::exp_reaching`]).
//!
//! Sliding surface (eq. 44): S = e_x + ξ ∫e_x with e_x = v_xd − v_x.
//!
//! Discrete time: the integral is advanced by forward Euler, ∫e_x ← ∫e_x + e_x·dt, *before* S is
//! formed (so S uses the integral up to the current sample), then clamped to ±`int_max`
//! (anti-windup), and frozen while the previous command was saturated in the direction e_x would
//! push it (conditional integration). Both laws use sat(S/Φ) instead of sgn(S) (errata 20: sgn
//! chatters).

/// Saturation sat(x) = clamp(x, −1, 1), the boundary-layer replacement of sgn (errata 20).
pub fn sat(x: f64) -> f64 {
    x.clamp(-1.0, 1.0)
}

/// Sliding-surface parameters (eq. 44) and actuator bounds for anti-windup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceParams {
    /// ξ > 0 \[1/s\] (eq. 44).
    pub xi: f64,
    /// Anti-windup clamp of |∫e_x| \[m\].
    pub int_max: f64,
}

/// State of the sliding surface: ∫e_x and the sign of the last saturation (−1, 0, +1).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Surface {
    /// ∫e_x dt \[m\].
    pub int_ex: f64,
    /// Sign of the last command saturation: +1 at the upper force bound, −1 at the lower, 0 none.
    pub sat_sign: f64,
}

impl Surface {
    /// Advance ∫e_x by one step of `dt` with anti-windup and return S = e_x + ξ∫e_x (eq. 44).
    pub fn update(&mut self, p: &SurfaceParams, e_x: f64, dt: f64) -> f64 {
        let frozen = self.sat_sign != 0.0 && e_x * self.sat_sign > 0.0;
        if !frozen {
            self.int_ex = (self.int_ex + e_x * dt).clamp(-p.int_max, p.int_max);
        }
        e_x + p.xi * self.int_ex
    }

    /// Saturate a force command to \[fx_min, fx_max\] and remember the saturation side.
    pub fn saturate(&mut self, fx: f64, fx_min: f64, fx_max: f64) -> f64 {
        if fx > fx_max {
            self.sat_sign = 1.0;
            fx_max
        } else if fx < fx_min {
            self.sat_sign = -1.0;
            fx_min
        } else {
            self.sat_sign = 0.0;
            fx
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: SurfaceParams = SurfaceParams {
        xi: 2.0,
        int_max: 0.5,
    };

    #[test]
    fn surface_integrates_first_then_clamps() {
        let mut s = Surface::default();
        // ∫e_x = 0.3·0.1 before S is formed: S = 0.3 + 2·0.03.
        assert!((s.update(&P, 0.3, 0.1) - (0.3 + 2.0 * 0.03)).abs() < 1e-15);
        for _ in 0..100 {
            s.update(&P, 0.3, 0.1);
        }
        assert_eq!(s.int_ex, 0.5, "anti-windup clamp");
        assert_eq!(sat(3.0), 1.0);
        assert_eq!(sat(-0.25), -0.25);
    }

    #[test]
    fn saturation_side_freezes_the_integral_only_in_its_direction() {
        let mut s = Surface::default();
        assert_eq!(s.saturate(2.0, -1.0, 1.0), 1.0);
        assert_eq!(s.sat_sign, 1.0);
        s.update(&P, 0.3, 0.1);
        assert_eq!(s.int_ex, 0.0, "e_x > 0 would push further up");
        s.update(&P, -0.3, 0.1);
        assert!(s.int_ex < 0.0, "the other direction integrates");
        assert_eq!(s.saturate(0.2, -1.0, 1.0), 0.2);
        assert_eq!(s.sat_sign, 0.0);
    }
}
