//! Baseline `controller = 4`: Stanley steering law with the same curvature feedforward
//! (issue 5 item 5; Hoffmann, Tomlin, Montemerlo, Thrun 2007).
//!
//! δ_fb = −Δψ − atan(k e_f/(k_soft + vx)) − k_yaw (r − vx ρ), with e_f = e_y + lf sin Δψ the
//! lateral error of the front axle centre (the Stanley law is defined at the front axle), Δψ and
//! e_y in the signs of this crate (e_y > 0 left of the path, δ > 0 left), k the cross-track gain,
//! k_soft a softening speed and k_yaw a damping of the yaw rate relative to the path's
//! (r − vx ρ = Δψ̇). The feedforward (L + G vx²)ρ̄ replaces the original's steady-state yaw term.

/// Stanley gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stanley {
    /// Cross-track gain k \[1/s\].
    pub k: f64,
    /// Softening speed \[m/s\].
    pub k_soft: f64,
    /// Yaw-rate damping \[s\].
    pub k_yaw: f64,
    /// CG to front axle \[m\].
    pub lf: f64,
}

impl Stanley {
    /// δ_fb from e_y \[m\], Δψ \[rad\], vx \[m/s\], r \[rad/s\] and the path curvature ρ \[1/m\].
    pub fn feedback(&self, e_y: f64, e_psi: f64, vx: f64, r: f64, kappa: f64) -> f64 {
        let e_f = e_y + self.lf * e_psi.sin();
        -e_psi - (self.k * e_f / (self.k_soft + vx.abs())).atan() - self.k_yaw * (r - vx * kappa)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signs_and_saturation() {
        let s = Stanley {
            k: 1.0,
            k_soft: 1.0,
            k_yaw: 0.05,
            lf: 1.06,
        };
        assert!(
            s.feedback(1.0, 0.0, 10.0, 0.0, 0.0) < 0.0,
            "left of path → steer right"
        );
        assert!(
            s.feedback(0.0, 0.1, 10.0, 0.0, 0.0) < 0.0,
            "heading left → steer right"
        );
        assert!(
            s.feedback(0.0, 0.0, 10.0, 0.1, 0.0) < 0.0,
            "yawing left faster than the path"
        );
        assert_eq!(
            s.feedback(0.0, 0.0, 10.0, 0.2, 0.02),
            0.0,
            "r = vx ρ: no damping term"
        );
        // The cross-track term is bounded by π/2.
        assert!(s.feedback(1e6, 0.0, 10.0, 0.0, 0.0) > -std::f64::consts::FRAC_PI_2 - 1e-9);
        assert!((s.feedback(0.5, 0.0, 9.0, 0.0, 0.0) + (0.05f64).atan()).abs() < 1e-15);
    }
}
