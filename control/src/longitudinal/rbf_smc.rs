//! Longitudinal RBF-neural-network adaptive sliding-mode control (paper Sect. 3.3, eq. 40–50,
//! corrected per errata 17–20).
//!
//! Plant (eq. 40): v̇_x = τ F_x + r v_y + w5 with τ = 1/m and w5 the lumped disturbance (drag,
//! grade, rolling resistance). Two 5-node Gaussian networks on x = \[e_x, ∫e_x\] estimate
//! ŵ5 = Wᵀh(x) and τ̂ = Vᵀh(x) (eq. 41), h_j = exp(−‖x − c_j‖²/(2 b²)) (eq. 42 misses the minus
//! sign, errata 17).
//!
//! Control law (eq. 45 corrected, errata 18):
//! F_x = (1/τ̂)(v̇_xd − r v_y + ξ(v_xd − v_x) + η sat(S/Φ) + k_s S − ŵ5).
//! Then Ṡ = (τ̂ − τ)F_x + (ŵ5 − w5) − η sat(S/Φ) − k_s S, and with the Lyapunov function (47) the
//! adaptation laws are Ŵ̇ = −σ_w S h and V̂̇ = −σ_m S F_x h: the τ̂ law needs the F_x factor
//! (errata 19; the printed eq. 49 lacks it, which breaks the cancellation in eq. 48).
//!
//! Implementation choices (documented deviations):
//! - **Normalised regressor** h̄ = h/Σh (a partition of unity). With all V_j equal, τ̂ = V_j for
//!   every x, so the initial τ̂ = 1/m_nom is exact, and projecting each V_j into the band
//!   \[τ_min, τ_max\] = \[1/(1.2 m_max), 1/(0.9 m_min)\] (errata 19) keeps τ̂ in that band. The same h̄
//!   is used for ŵ5, whose weights are projected into ±`w_max`.
//! - **Boundary layer** sat(S/Φ) instead of sgn(S) (errata 20).
//! - **Dead zone**: no adaptation while |S| ≤ `dead_zone` (errata 20), plus optional leakage
//!   −λ(Ŵ − Ŵ0), −λ(V̂ − V̂0) (σ-modification; default λ = 0).
//! - **Saturation**: the regressor uses the applied (saturated) F_x, and adaptation is frozen while
//!   the force is saturated (the plant did not receive the commanded force).
//! - **Standstill**: adaptation is frozen while |v_x| < [`V_ADAPT_MIN`]. At rest the force does
//!   not act through eq. (40) (static friction, brakes holding, or no vehicle moving the input at
//!   all, e.g. a controller whose inputs are left at their start values): the τ̂ law would read
//!   the missing acceleration as a large mass and drive m̂ to the band's top (1.2 m_max), which then
//!   scales the command up to its limit. Frozen, m̂ and ŵ5 keep their values until the vehicle
//!   moves.
//! - **Discrete time**: per sample of dt, (1) ∫e_x is advanced (forward Euler, anti-windup, see
//!   [`super::surface::Surface`]), (2) S, h̄ and F_x are computed with the current weights, (3) the weights
//!   are advanced by one forward-Euler step of the adaptation laws and projected. The new weights
//!   act from the next sample on.

/// Speed below which the adaptation laws are frozen \[m/s\] (module doc, "Standstill"): below
/// the plant's low-speed blend (`v_low` = 1 m/s), where eq. (40) stops describing the vehicle.
pub const V_ADAPT_MIN: f64 = 0.5;

use super::surface::{Surface, SurfaceParams, sat};
use super::{LongitudinalInput, LongitudinalOutput};

/// Number of hidden nodes (paper: 5).
pub const NODES: usize = 5;

/// RBF-SMC parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RbfSmcParams {
    /// Sliding surface (eq. 44).
    pub surface: SurfaceParams,
    /// η > 0 \[m/s²\] (eq. 45).
    pub eta: f64,
    /// k_s > 0 \[1/s\] (eq. 45).
    pub k_s: f64,
    /// Boundary-layer width Φ \[m/s\] (errata 20).
    pub phi: f64,
    /// σ_w > 0: ŵ5 adaptation gain \[1/m\] (eq. 49).
    pub sigma_w: f64,
    /// σ_m > 0: τ̂ adaptation gain \[1/(kg²·m)·s²\] (eq. 49 with F_x, errata 19).
    pub sigma_m: f64,
    /// Node centres c_j = ((j − 2)·step_e, (j − 2)·step_i), j = 0..4; these are the steps
    /// \[m/s, m\].
    pub center_step: [f64; 2],
    /// Gaussian width b (in the units of x) (eq. 42).
    pub width: f64,
    /// No adaptation while |S| ≤ dead_zone \[m/s\].
    pub dead_zone: f64,
    /// Leakage λ ≥ 0 \[1/s\] towards the initial weights.
    pub leakage: f64,
    /// Initial τ̂ = 1/m_nom \[1/kg\].
    pub tau0: f64,
    /// Projection band of τ̂ \[1/kg\] (errata 19).
    pub tau_min: f64,
    /// Projection band of τ̂ \[1/kg\] (errata 19).
    pub tau_max: f64,
    /// Projection bound of |ŵ5| weights \[m/s²\].
    pub w_max: f64,
    /// Force bounds \[N\].
    pub fx_min: f64,
    /// Force bounds \[N\].
    pub fx_max: f64,
}

/// Adaptive state: surface integral and the network weights W (ŵ5) and V (τ̂).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RbfSmcState {
    /// Sliding surface state (∫e_x, saturation side).
    pub surface: Surface,
    /// Weights of ŵ5 \[m/s²\].
    pub w: [f64; NODES],
    /// Weights of τ̂ \[1/kg\].
    pub v: [f64; NODES],
}

impl RbfSmcParams {
    /// The initial state: ∫e_x = 0, W = 0, V_j = τ0.
    pub fn initial_state(&self) -> RbfSmcState {
        RbfSmcState {
            surface: Surface::default(),
            w: [0.0; NODES],
            v: [self.tau0; NODES],
        }
    }

    /// Normalised regressor h̄(x) (eq. 42 with the minus sign, normalised to Σh̄ = 1).
    pub fn regressor(&self, e_x: f64, int_ex: f64) -> [f64; NODES] {
        let mut h = [0.0; NODES];
        let inv = 1.0 / (2.0 * self.width * self.width);
        let mut sum = 0.0;
        for (j, hj) in h.iter_mut().enumerate() {
            let k = j as f64 - 2.0;
            let de = e_x - k * self.center_step[0];
            let di = int_ex - k * self.center_step[1];
            *hj = (-(de * de + di * di) * inv).exp();
            sum += *hj;
        }
        if sum < 1e-300 {
            // Far outside all nodes: share equally (the limit of the normalised basis is the
            // nearest node, but equal shares keep τ̂ inside the band either way).
            return [1.0 / NODES as f64; NODES];
        }
        for hj in h.iter_mut() {
            *hj /= sum;
        }
        h
    }

    /// One control sample of `dt` \[s\] (see the module doc for the order of operations).
    pub fn step(
        &self,
        st: &mut RbfSmcState,
        inp: &LongitudinalInput,
        dt: f64,
    ) -> LongitudinalOutput {
        let e_x = inp.vx_ref - inp.vx;
        let s = st.surface.update(&self.surface, e_x, dt);
        let h = self.regressor(e_x, st.surface.int_ex);
        let dot = |a: &[f64; NODES]| a.iter().zip(h.iter()).map(|(x, y)| x * y).sum::<f64>();
        let w5_hat = dot(&st.w);
        let tau_hat = dot(&st.v).clamp(self.tau_min, self.tau_max);
        let num = inp.ax_ref - inp.r * inp.vy
            + self.surface.xi * e_x
            + self.eta * sat(s / self.phi)
            + self.k_s * s
            - w5_hat;
        let fx_unsat = num / tau_hat;
        let fx = st.surface.saturate(fx_unsat, self.fx_min, self.fx_max);
        if s.abs() > self.dead_zone && st.surface.sat_sign == 0.0 && inp.vx.abs() >= V_ADAPT_MIN {
            for ((wj, vj), hj) in st.w.iter_mut().zip(st.v.iter_mut()).zip(h.iter()) {
                let dw = -self.sigma_w * s * hj - self.leakage * *wj;
                let dv = -self.sigma_m * s * fx * hj - self.leakage * (*vj - self.tau0);
                *wj = (*wj + dt * dw).clamp(-self.w_max, self.w_max);
                *vj = (*vj + dt * dv).clamp(self.tau_min, self.tau_max);
            }
        }
        LongitudinalOutput {
            fx,
            fx_unsat,
            e_x,
            sliding: s,
            m_hat: 1.0 / tau_hat,
            w5_hat,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> RbfSmcParams {
        RbfSmcParams {
            surface: SurfaceParams {
                xi: 1.0,
                int_max: 5.0,
            },
            eta: 0.2,
            k_s: 1.5,
            phi: 0.05,
            sigma_w: 5.0,
            sigma_m: 1e-6,
            center_step: [0.5, 0.5],
            width: 1.0,
            dead_zone: 0.005,
            leakage: 0.0,
            tau0: 1.0 / 1200.0,
            tau_min: 1.0 / (1.2 * 1600.0),
            tau_max: 1.0 / (0.9 * 1200.0),
            w_max: 5.0,
            fx_min: -1.5e4,
            fx_max: 1.0e4,
        }
    }

    /// The speed loop held at vx (the vehicle does not respond) for `seconds` at 0.01 s with
    /// vx_ref = vx + 1: returns the state.
    fn held(vx: f64, seconds: f64) -> RbfSmcState {
        let p = params();
        let mut st = p.initial_state();
        let inp = LongitudinalInput {
            vx_ref: vx + 1.0,
            ax_ref: 0.0,
            vx,
            vy: 0.0,
            r: 0.0,
        };
        for _ in 0..(seconds / 0.01) as usize {
            p.step(&mut st, &inp, 0.01);
        }
        st
    }

    #[test]
    fn adaptation_is_frozen_at_standstill() {
        let p = params();
        let st = held(0.0, 60.0);
        assert_eq!(st.v, p.initial_state().v, "tau weights unchanged at vx = 0");
        assert_eq!(st.w, p.initial_state().w, "w5 weights unchanged at vx = 0");
        // Just below the threshold too; above it the laws adapt as before.
        assert_eq!(held(V_ADAPT_MIN.next_down(), 10.0).v, p.initial_state().v);
        let moving = held(V_ADAPT_MIN, 10.0);
        assert_ne!(moving.v, p.initial_state().v, "adapts once moving");
    }

    #[test]
    fn regressor_is_a_partition_of_unity_with_the_minus_sign() {
        let p = params();
        for &(e, i) in &[(0.0, 0.0), (0.3, -0.7), (5.0, 5.0), (1e3, -1e3)] {
            let h = p.regressor(e, i);
            let sum: f64 = h.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12 && h.iter().all(|&x| (0.0..=1.0).contains(&x)));
        }
        // With the minus sign the node at the input dominates.
        let h = p.regressor(0.5, 0.5);
        assert!(h[3] > h[2] && h[3] > h[4] && h[2] > h[0]);
        // Initial τ̂ equals τ0 everywhere.
        let st = p.initial_state();
        let tau: f64 = st.v.iter().zip(h.iter()).map(|(a, b)| a * b).sum();
        assert!((tau - p.tau0).abs() < 1e-18);
    }

    /// Reference: cruise 10 s, accelerate 5 s at 2 m/s², cruise 10 s, brake 5 s at 2 m/s², cruise;
    /// point mass of unknown mass with quadratic drag and rolling resistance.
    struct Run {
        v_end: f64,
        m_before_acc: f64,
        m_after_acc: f64,
        m_before_brake: f64,
        m_after_brake: f64,
        e_max: f64,
        w5: f64,
    }

    fn run(m_true: f64) -> Run {
        let p = params();
        let mut st = p.initial_state();
        let dt = 0.01;
        let mut v = 15.0;
        let mut r = Run {
            v_end: 0.0,
            m_before_acc: 0.0,
            m_after_acc: 0.0,
            m_before_brake: 0.0,
            m_after_brake: 0.0,
            e_max: 0.0,
            w5: 0.0,
        };
        for k in 0..4500 {
            let t = k as f64 * dt;
            let (vr, ar) = if t < 10.0 {
                (15.0, 0.0)
            } else if t < 15.0 {
                (15.0 + 2.0 * (t - 10.0), 2.0)
            } else if t < 25.0 {
                (25.0, 0.0)
            } else if t < 30.0 {
                (25.0 - 2.0 * (t - 25.0), -2.0)
            } else {
                (15.0, 0.0)
            };
            let o = p.step(
                &mut st,
                &LongitudinalInput {
                    vx_ref: vr,
                    ax_ref: ar,
                    vx: v,
                    vy: 0.0,
                    r: 0.0,
                },
                dt,
            );
            v += dt * (o.fx - 0.4 * v * v - 150.0) / m_true;
            if t > 5.0 {
                r.e_max = r.e_max.max(o.e_x.abs());
            }
            for (tt, slot) in [
                (10.0, &mut r.m_before_acc),
                (15.0, &mut r.m_after_acc),
                (25.0, &mut r.m_before_brake),
                (30.0, &mut r.m_after_brake),
            ] {
                if (t - tt).abs() < 0.5 * dt {
                    *slot = o.m_hat;
                }
            }
            r.w5 = o.w5_hat;
        }
        r.v_end = v;
        r
    }

    #[test]
    fn drives_heavier_point_mass_and_mass_estimate_rises_when_accelerating_and_braking() {
        let r = run(1410.0);
        assert!((r.v_end - 15.0).abs() < 0.02, "final speed {}", r.v_end);
        assert!(r.e_max < 0.3, "max speed error {}", r.e_max);
        assert!(
            r.m_after_acc > r.m_before_acc + 20.0,
            "accelerating: m̂ {} → {}",
            r.m_before_acc,
            r.m_after_acc
        );
        assert!(
            r.m_after_brake > r.m_before_brake + 20.0,
            "braking: m̂ {} → {}",
            r.m_before_brake,
            r.m_after_brake
        );
        assert!(
            r.w5 < 0.0,
            "ŵ5 {} should capture the resistance (negative)",
            r.w5
        );
    }

    #[test]
    fn drives_lighter_point_mass_and_mass_estimate_falls_when_accelerating_and_braking() {
        let r = run(1100.0);
        assert!((r.v_end - 15.0).abs() < 0.02, "final speed {}", r.v_end);
        assert!(r.e_max < 0.3, "max speed error {}", r.e_max);
        assert!(
            r.m_after_acc < r.m_before_acc - 10.0,
            "accelerating: m̂ {} → {}",
            r.m_before_acc,
            r.m_after_acc
        );
        assert!(
            r.m_after_brake < r.m_before_brake - 10.0,
            "braking: m̂ {} → {}",
            r.m_before_brake,
            r.m_after_brake
        );
    }

    #[test]
    fn tau_stays_in_projection_band() {
        let mut p = params();
        p.sigma_m = 1e-3; // absurdly fast adaptation
        let mut st = p.initial_state();
        for _ in 0..1000 {
            let o = p.step(
                &mut st,
                &LongitudinalInput {
                    vx_ref: 20.0,
                    ax_ref: 2.0,
                    vx: 15.0,
                    vy: 0.0,
                    r: 0.0,
                },
                0.01,
            );
            assert!(
                o.m_hat >= 0.9 * 1200.0 - 1e-9 && o.m_hat <= 1.2 * 1600.0 + 1e-9,
                "{}",
                o.m_hat
            );
        }
    }
}
