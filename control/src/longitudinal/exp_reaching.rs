//! Controller 2's longitudinal law: sliding mode with exponential reaching (paper eq. 58,
//! corrected per errata 20–21), on the sliding surface of eq. 44 ([`super::surface`]).
//!
//! Eq. (58): F_x = m\[v̇_xd − r v_y + ξ(v_xd − v_x)\] + η sgn(S) + k_s S. There η and k_s act in
//! newtons, while in eq. (45) the same symbols ("the same as the proposed controller") act in
//! m/s². Read literally the reaching law is ~m ≈ 1200× weaker, which alone would produce a large
//! "improvement" of controller 1 (errata 21). Default ([`ReachingLaw::ScaledByMass`]):
//! F_x = m_nom \[v̇_xd − r v_y + ξ e_x + η sat(S/Φ) + k_s S\]. The literal reading is available as
//! [`ReachingLaw::Literal`]. Both use sat(S/Φ) instead of sgn(S) (errata 20).

use super::surface::{Surface, SurfaceParams, sat};
use super::{LongitudinalInput, LongitudinalOutput};

/// Which reading of eq. (58) controller 2 uses (errata 21).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReachingLaw {
    /// Fair reading (default): η and k_s in m/s² like eq. (45), multiplied by m_nom.
    #[default]
    ScaledByMass,
    /// Literal eq. (58): η \[N\] and k_s \[N·s/m\] added to the force unscaled.
    Literal,
}

/// Controller 2's sliding-mode law with exponential reaching (eq. 58, errata 21).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpReachingSmc {
    /// Surface parameters.
    pub surface: SurfaceParams,
    /// Nominal (design) mass m \[kg\].
    pub m_nom: f64,
    /// η (m/s² when scaled by mass, N when literal).
    pub eta: f64,
    /// k_s (1/s when scaled by mass, N·s/m when literal).
    pub k_s: f64,
    /// Boundary-layer width Φ \[m/s\].
    pub phi: f64,
    /// Reading of eq. (58).
    pub reaching: ReachingLaw,
    /// Force bounds \[N\].
    pub fx_min: f64,
    /// Force bounds \[N\].
    pub fx_max: f64,
}

impl ExpReachingSmc {
    /// One control sample of `dt` \[s\]; `state` holds ∫e_x.
    pub fn step(
        &self,
        state: &mut Surface,
        inp: &LongitudinalInput,
        dt: f64,
    ) -> LongitudinalOutput {
        let e_x = inp.vx_ref - inp.vx;
        let s = state.update(&self.surface, e_x, dt);
        let reach = self.eta * sat(s / self.phi) + self.k_s * s;
        let base = inp.ax_ref - inp.r * inp.vy + self.surface.xi * e_x;
        let fx_unsat = match self.reaching {
            ReachingLaw::ScaledByMass => self.m_nom * (base + reach),
            ReachingLaw::Literal => self.m_nom * base + reach,
        };
        let fx = state.saturate(fx_unsat, self.fx_min, self.fx_max);
        LongitudinalOutput {
            fx,
            fx_unsat,
            e_x,
            sliding: s,
            m_hat: self.m_nom,
            w5_hat: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn smc(reaching: ReachingLaw) -> ExpReachingSmc {
        ExpReachingSmc {
            surface: SurfaceParams {
                xi: 1.0,
                int_max: 5.0,
            },
            m_nom: 1200.0,
            eta: 0.2,
            k_s: 1.5,
            phi: 0.05,
            reaching,
            fx_min: -1.0e4,
            fx_max: 1.0e4,
        }
    }

    #[test]
    fn fair_reading_scales_reaching_terms_by_mass() {
        let inp = LongitudinalInput {
            vx_ref: 20.0,
            ax_ref: 0.0,
            vx: 19.0,
            vy: 0.0,
            r: 0.0,
        };
        let (mut a, mut b) = (Surface::default(), Surface::default());
        let fair = smc(ReachingLaw::ScaledByMass).step(&mut a, &inp, 0.01);
        let lit = smc(ReachingLaw::Literal).step(&mut b, &inp, 0.01);
        let s = 1.0 + 0.01;
        assert!((fair.sliding - s).abs() < 1e-12);
        assert!(
            (fair.fx - 1200.0 * (1.0 + 0.2 + 1.5 * s)).abs() < 1e-9,
            "{}",
            fair.fx
        );
        assert!(
            (lit.fx - (1200.0 * 1.0 + 0.2 + 1.5 * s)).abs() < 1e-9,
            "{}",
            lit.fx
        );
    }

    #[test]
    fn anti_windup_freezes_integral_while_saturated() {
        let c = smc(ReachingLaw::ScaledByMass);
        let mut st = Surface::default();
        let inp = LongitudinalInput {
            vx_ref: 30.0,
            ax_ref: 0.0,
            vx: 10.0,
            vy: 0.0,
            r: 0.0,
        };
        let first = c.step(&mut st, &inp, 0.01);
        assert_eq!(first.fx, 1.0e4);
        let i1 = st.int_ex;
        for _ in 0..100 {
            c.step(&mut st, &inp, 0.01);
        }
        assert_eq!(st.int_ex, i1, "integral must not wind up at saturation");
        // The error changing sign unfreezes it.
        let back = LongitudinalInput { vx: 31.0, ..inp };
        c.step(&mut st, &back, 0.01);
        assert!(st.int_ex < i1);
    }

    #[test]
    fn drives_point_mass_to_reference() {
        // True mass 1410 kg, drag 0.4 v² N: constant reference 20 m/s from 18 m/s.
        let c = smc(ReachingLaw::ScaledByMass);
        let mut st = Surface::default();
        let (mut v, dt, m) = (18.0, 0.01, 1410.0);
        for _ in 0..3000 {
            let o = c.step(
                &mut st,
                &LongitudinalInput {
                    vx_ref: 20.0,
                    ax_ref: 0.0,
                    vx: v,
                    vy: 0.0,
                    r: 0.0,
                },
                dt,
            );
            v += dt * (o.fx - 0.4 * v * v) / m;
        }
        assert!((v - 20.0).abs() < 0.02, "v = {v}");
    }
}
