//! Curvature-preview feedforward steering (paper Sect. 3.1, eq. 7–9, corrected per errata 2–3),
//! on the steady-state cornering relation δ = (L + G vx²) ρ of eq. 5–6
//! ([`crate::model::steady_state`]).
//!
//! Eq. (8) as printed integrates \[ρ(s + L) − ρ(s)\]/Δt without dt and uses L both for the preview
//! distance and the wheelbase. At constant vx that integral equals the mean curvature over the
//! preview window \[s, s + Lp\], Lp = vx·t_preview (errata 2). We use the closed form
//! δ_ffw = (L + G vx²) · mean ρ over \[s, s + Lp\], computed from the path's unwrapped heading
//! (ψ_d(s + Lp) − ψ_d(s))/Lp: no integrator state, no drift, an effective lead of ≈ t_preview/2.
//!
//! Eq. (9): the steady-state yaw-rate limit r_max = μ g / vx bounds the feedforward to
//! |δ_ffw| ≤ μ g (L + G vx²)/vx². The printed bound `μg(L + G)/vx²` mixes units (errata 3), and
//! min() of a signed angle would never limit a right turn: we saturate the magnitude.

use crate::model::G_ACC;
use crate::model::steady_state::{SteadyStateCornering, VX_FLOOR};
use crate::path::Path;

/// The feedforward's parameters: the design model's steady-state cornering and the preview time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feedforward {
    /// Steady-state steering relation δ = (L + G vx²) ρ of the design model (eq. 6).
    pub cornering: SteadyStateCornering,
    /// Preview time t_preview (Δt of eq. 7) \[s\]; the preview distance is Lp = vx·t_preview.
    pub t_preview: f64,
}

/// Result of one feedforward evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeedforwardOutput {
    /// Mean preview curvature over \[s, s + vx·t_preview\] \[1/m\].
    pub kappa_preview: f64,
    /// Unlimited steady-state angle (L + G vx²)·ρ̄ \[rad\].
    pub delta_unlimited: f64,
    /// Yaw-rate limit μ g (L + G vx²)/vx² \[rad\] (eq. 9, errata 3).
    pub delta_limit: f64,
    /// δ_ffw after magnitude limitation \[rad\].
    pub delta_ffw: f64,
}

impl Feedforward {
    /// δ_ffw at arc length `s` \[m\] and speed `vx` \[m/s\] with friction estimate `mu` (eq. 7–9,
    /// errata 2–3). Uses |vx| for the preview distance; the limit uses max(|vx|, [`VX_FLOOR`]).
    pub fn evaluate(&self, path: &Path, s: f64, vx: f64, mu: f64) -> FeedforwardOutput {
        let v = vx.abs();
        let lp = v * self.t_preview;
        let kappa_preview = path.mean_kappa(s, s + lp);
        let factor = self.cornering.steer_factor(v);
        let delta_unlimited = factor * kappa_preview;
        let vl = v.max(VX_FLOOR);
        let delta_limit = (mu * G_ACC * factor / (vl * vl)).abs();
        let delta_ffw = delta_unlimited.clamp(-delta_limit, delta_limit);
        FeedforwardOutput {
            kappa_preview,
            delta_unlimited,
            delta_limit,
            delta_ffw,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::steady_state::understeer_gradient;
    use crate::path::PathBuilder;

    fn ff() -> Feedforward {
        // C-class car: m 1200 kg, lf 1.015 m, lr 1.895 m, Cf 1.0e5, Cr 1.1e5 N/rad.
        Feedforward {
            cornering: SteadyStateCornering {
                wheelbase: 2.91,
                understeer_gradient: understeer_gradient(1200.0, 1.015, 1.895, 1.0e5, 1.1e5),
            },
            t_preview: 0.3,
        }
    }

    #[test]
    fn equals_steady_state_angle_on_constant_curvature() {
        let r = 100.0;
        let p = PathBuilder::new(0.0, 0.0, 0.0)
            .arc(1.0 / r, 300.0)
            .build()
            .unwrap();
        let f = ff();
        for &v in &[5.0, 10.0, 20.0] {
            let out = f.evaluate(&p, 50.0, v, 1.0);
            let expect = (2.91 + f.cornering.understeer_gradient * v * v) / r;
            assert!(
                (out.delta_ffw - expect).abs() < 1e-12,
                "v {v}: {} vs {expect}",
                out.delta_ffw
            );
            assert!(out.delta_limit > out.delta_ffw);
        }
        // Mirror image: right turn gives the negative angle.
        let q = PathBuilder::new(0.0, 0.0, 0.0)
            .arc(-1.0 / r, 300.0)
            .build()
            .unwrap();
        let out = f.evaluate(&q, 50.0, 10.0, 1.0);
        assert!(
            (out.delta_ffw + (2.91 + f.cornering.understeer_gradient * 100.0) / r).abs() < 1e-12
        );
    }

    #[test]
    fn preview_averages_curvature_ahead() {
        // Straight 50 m then arc R = 50: at s = 47 with 10 m preview, 7 of 10 m are on the arc.
        let p = PathBuilder::new(0.0, 0.0, 0.0)
            .line(50.0)
            .arc(0.02, 100.0)
            .build()
            .unwrap();
        let f = Feedforward {
            t_preview: 1.0,
            ..ff()
        };
        let out = f.evaluate(&p, 47.0, 10.0, 1.0);
        assert!(
            (out.kappa_preview - 0.7 * 0.02).abs() < 1e-12,
            "{}",
            out.kappa_preview
        );
        // Zero preview time falls back to the local curvature.
        let f0 = Feedforward {
            t_preview: 0.0,
            ..ff()
        };
        assert_eq!(f0.evaluate(&p, 47.0, 10.0, 1.0).kappa_preview, 0.0);
        assert_eq!(f0.evaluate(&p, 60.0, 10.0, 1.0).kappa_preview, 0.02);
    }

    #[test]
    fn yaw_rate_limit_saturates_magnitude_both_signs() {
        let r = 20.0;
        let f = ff();
        let v = 20.0; // v²ρ = 20 m/s² > μ g = 3.43 m/s²
        for sign in [1.0, -1.0] {
            let p = PathBuilder::new(0.0, 0.0, 0.0)
                .arc(sign / r, 200.0)
                .build()
                .unwrap();
            let out = f.evaluate(&p, 10.0, v, 0.35);
            let lim = 0.35 * G_ACC * f.cornering.steer_factor(v) / (v * v);
            assert!((out.delta_limit - lim).abs() < 1e-15);
            assert!(
                (out.delta_ffw - sign * lim).abs() < 1e-15,
                "sign {sign}: {}",
                out.delta_ffw
            );
            assert!(out.delta_unlimited.abs() > lim);
        }
    }
}
