//! The MPC's prediction model: the paper's error model (eq. 12–13,
//! [`crate::model::error_model`]) at the nominal point, augmented with the steering actuator's
//! first-order lag, its exact zero-order-hold discretisation, the steady-state reference of a
//! constant curvature, and the table of discretisations over speed.
//!
//! State x = \[e_y, Δψ, v_y, r, δ\] (δ the road-wheel angle, the lag's output), input u (the lag's
//! input, i.e. the steering command delayed by the dead time d), disturbance ρ (path curvature):
//!
//! ```text
//! ẋ = A5 x + B5 u + E5 ρ,   A5 = ⎡A   B1  ⎤   B5 = ⎡0  ⎤   E5 = ⎡−vx e₂⎤
//!                                ⎣0  −1/τ ⎦        ⎣1/τ⎦        ⎣0     ⎦
//! ```
//!
//! with A, B1 of eq. (13) (δ enters exactly like δ_fb, errata 7) and the ρ column of B2
//! (errata 4). For offset-free tracking the model carries a constant disturbance
//! w = \[w_vy, w_r\] added to v̇_y and ṙ (the columns of B2 for the lateral force and yaw moment
//! per mass and inertia): what the nominal model misses of the plant (stiffness, mass, tyre
//! non-linearity), estimated from the prediction error (see [`super`]). Over a step dt with u, ρ
//! and w held (zero-order hold), x⁺ = Φ x + Γ u + E ρ + G w, where \[Φ Γ E G\] is the top block
//! row of exp(\[A5 B5 E5 G5; 0 0 0 0\]·dt) ([`expm`], [`crate::expm`]; checked against
//! nalgebra's Padé exponential in the tests).

use nalgebra::{SMatrix, SVector};

use crate::model::error_model::{ErrorModel, NominalParams};
use crate::model::steady_state::understeer_gradient;

/// State dimension of the augmented model: \[e_y, Δψ, v_y, r, δ\].
pub const NS: usize = 5;
/// 5×5 matrix.
pub type M5 = SMatrix<f64, NS, NS>;
/// 5-vector.
pub type V5 = SVector<f64, NS>;
/// 2-vector (the disturbance w).
pub type V2 = SVector<f64, 2>;
/// The disturbance columns G (5×2).
pub type M52 = SMatrix<f64, NS, 2>;
type M9 = SMatrix<f64, 9, 9>;

/// Relative spacing of the speed grid of [`SpeedTable`]: v_{i+1} = v_i (1 + ε).
pub const TABLE_SPACING: f64 = 0.01;

/// One discretised step: x⁺ = Φ x + Γ u + E ρ + G w.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Discrete {
    /// State transition Φ.
    pub phi: M5,
    /// Input column Γ (steering input of the lag).
    pub gamma: V5,
    /// Curvature column E.
    pub e: V5,
    /// Disturbance columns G (w_vy on v̇_y, w_r on ṙ).
    pub g: M52,
}

impl Discrete {
    /// All zero.
    pub fn zero() -> Self {
        Discrete {
            phi: M5::zeros(),
            gamma: V5::zeros(),
            e: V5::zeros(),
            g: M52::zeros(),
        }
    }
}

/// The error model at the nominal point with the actuator lag τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AugmentedModel {
    /// Geometry lf, lr.
    pub geometry: ErrorModel,
    /// Nominal m, Iz, Cf, Cr (`m_nom`, `Iz_nom`, `Cf0`, `Cr0`).
    pub nominal: NominalParams,
    /// Steering lag τ \[s\] (`steer_tau`).
    pub tau: f64,
}

pub use crate::expm::expm;

impl AugmentedModel {
    /// The continuous-time (A5, B5, E5) at speed `vx` (> 0).
    pub fn continuous(&self, vx: f64) -> (M5, V5, V5) {
        let em = self.geometry.at_nominal(vx, &self.nominal);
        let mut a = M5::zeros();
        a.fixed_view_mut::<4, 4>(0, 0).copy_from(&em.A);
        a.fixed_view_mut::<4, 1>(0, 4).copy_from(&em.B1);
        a[(4, 4)] = -1.0 / self.tau;
        let mut b = V5::zeros();
        b[4] = 1.0 / self.tau;
        let mut e = V5::zeros();
        e[1] = em.B2[(1, 1)];
        (a, b, e)
    }

    /// Exact zero-order-hold discretisation over `dt` at speed `vx`.
    pub fn zoh(&self, vx: f64, dt: f64) -> Discrete {
        let (a, b, e) = self.continuous(vx);
        let mut m = M9::zeros();
        m.fixed_view_mut::<5, 5>(0, 0).copy_from(&a);
        m.fixed_view_mut::<5, 1>(0, 5).copy_from(&b);
        m.fixed_view_mut::<5, 1>(0, 6).copy_from(&e);
        m[(2, 7)] = 1.0;
        m[(3, 8)] = 1.0;
        let x = expm(&(m * dt));
        Discrete {
            phi: x.fixed_view::<5, 5>(0, 0).into_owned(),
            gamma: x.fixed_view::<5, 1>(0, 5).into_owned(),
            e: x.fixed_view::<5, 1>(0, 6).into_owned(),
            g: x.fixed_view::<5, 2>(0, 7).into_owned(),
        }
    }

    /// The steady state of a constant curvature ρ and disturbance w at speed `vx`:
    /// [`AugmentedModel::steady_state`] plus the steady response to w alone (e_y = 0, r = 0:
    /// ė_y = 0 gives Δψ = −v_y/vx, and rows v̇_y, ṙ = 0 give v_y and δ = u from the 2×2 system
    /// \[a33 b1; a43 b2\]\[v_y; δ\] = −w; left out if that system is singular).
    pub fn steady_state_with(&self, vx: f64, rho: f64, w: &V2) -> (V5, f64) {
        let (x, u) = self.steady_state(vx, rho);
        if w[0] == 0.0 && w[1] == 0.0 {
            return (x, u);
        }
        let (a, _, _) = self.continuous(vx);
        let m = nalgebra::Matrix2::new(a[(2, 2)], a[(2, 4)], a[(3, 2)], a[(3, 4)]);
        let Some(inv) = m.try_inverse() else {
            return (x, u);
        };
        let sol = -(inv * w);
        let (vy, delta) = (sol[0], sol[1]);
        let dx = V5::new(0.0, -vy / vx, vy, 0.0, delta);
        (x + dx, u + delta)
    }

    /// The steady state of a constant curvature ρ at speed `vx`: (x_ss, u_ss) with
    /// u_ss = δ_ref = (L + K_us vx²) ρ (eq. 6, K_us the understeer gradient of the nominal point),
    /// r = vx ρ (eq. 5), v_y = vx ρ (lr − m lf vx²/(Cr L)) (the rear axle's share of the lateral
    /// force m vx r), Δψ = −β_ss = −v_y/vx (so that ė_y = 0), e_y = 0 and δ = u_ss.
    pub fn steady_state(&self, vx: f64, rho: f64) -> (V5, f64) {
        let (lf, lr) = (self.geometry.lf, self.geometry.lr);
        let n = &self.nominal;
        let l = lf + lr;
        let k_us = understeer_gradient(n.m, lf, lr, n.cf, n.cr);
        let u = (l + k_us * vx * vx) * rho;
        let beta_per_rho = lr - n.m * lf * vx * vx / (n.cr * l);
        let x = V5::new(
            0.0,
            -beta_per_rho * rho,
            vx * beta_per_rho * rho,
            vx * rho,
            u,
        );
        (x, u)
    }
}

/// One speed of the table: the step's discretisation and the terminal cost matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableEntry {
    /// ZOH discretisation over dt_p.
    pub step: Discrete,
    /// Terminal cost P_f (the DARE solution at this speed, [`super::dare`]).
    pub terminal: M5,
}

/// Discretisations over dt_p and terminal costs on a geometric speed grid
/// v_i = v_lo (1 + [`TABLE_SPACING`])^i covering \[v_lo, v_hi\], computed once at design time;
/// between grid speeds the entries are interpolated linearly in v (the relative error against the
/// exact discretisation is measured in the tests); speeds outside are clamped.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedTable {
    v_lo: f64,
    speeds: Vec<f64>,
    entries: Vec<TableEntry>,
}

impl SpeedTable {
    /// Build over \[v_lo, v_hi\] with `entry(v)` at each grid speed.
    pub fn build<E>(
        v_lo: f64,
        v_hi: f64,
        mut entry: impl FnMut(f64) -> Result<TableEntry, E>,
    ) -> Result<Self, E> {
        let mut speeds = vec![v_lo];
        while *speeds.last().expect("non-empty") < v_hi {
            let v = speeds.last().expect("non-empty") * (1.0 + TABLE_SPACING);
            speeds.push(v);
        }
        let entries = speeds
            .iter()
            .map(|&v| entry(v))
            .collect::<Result<Vec<_>, E>>()?;
        Ok(SpeedTable {
            v_lo,
            speeds,
            entries,
        })
    }

    /// The grid speeds \[m/s\].
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// Lowest and highest grid speed \[m/s\].
    pub fn range(&self) -> (f64, f64) {
        (self.v_lo, self.speeds[self.speeds.len() - 1])
    }

    /// The model speed used for `v`: `v` clamped to [`SpeedTable::range`].
    pub fn clamp(&self, v: f64) -> f64 {
        let (lo, hi) = self.range();
        v.clamp(lo, hi)
    }

    /// The entry at speed `v` (clamped), linearly interpolated between grid speeds.
    pub fn at(&self, v: f64) -> TableEntry {
        let n = self.speeds.len();
        let v = self.clamp(v);
        if n == 1 {
            return self.entries[0];
        }
        let guess = ((v / self.v_lo).ln() / TABLE_SPACING.ln_1p()).floor() as usize;
        let mut i = guess.min(n - 2);
        // The logarithm may land one cell off at a grid speed.
        while i > 0 && self.speeds[i] > v {
            i -= 1;
        }
        while i < n - 2 && self.speeds[i + 1] <= v {
            i += 1;
        }
        let w = (v - self.speeds[i]) / (self.speeds[i + 1] - self.speeds[i]);
        let (a, b) = (&self.entries[i], &self.entries[i + 1]);
        TableEntry {
            step: Discrete {
                phi: a.step.phi + (b.step.phi - a.step.phi) * w,
                gamma: a.step.gamma + (b.step.gamma - a.step.gamma) * w,
                e: a.step.e + (b.step.e - a.step.e) * w,
                g: a.step.g + (b.step.g - a.step.g) * w,
            },
            terminal: a.terminal + (b.terminal - a.terminal) * w,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) const MODEL: AugmentedModel = AugmentedModel {
        geometry: ErrorModel { lf: 1.06, lr: 1.85 },
        nominal: NominalParams {
            m: 1200.0,
            iz: 1081.0,
            cf: 160_000.0,
            cr: 103_500.0,
        },
        tau: 0.1,
    };

    #[test]
    fn expm_matches_nalgebra_pade() {
        for (v, dt, tau) in [
            (5.0, 0.05, 0.1),
            (25.0, 0.05, 0.1),
            (30.0, 0.01, 0.001),
            (12.0, 0.5, 2.0),
        ] {
            let m = AugmentedModel { tau, ..MODEL };
            let (a, b, e) = m.continuous(v);
            let mut big = M9::zeros();
            big.fixed_view_mut::<5, 5>(0, 0).copy_from(&a);
            big.fixed_view_mut::<5, 1>(0, 5).copy_from(&b);
            big.fixed_view_mut::<5, 1>(0, 6).copy_from(&e);
            big[(2, 7)] = 1.0;
            big[(3, 8)] = 1.0;
            let mine = expm(&(big * dt));
            let theirs = (big * dt).exp();
            let err = (mine - theirs).amax() / theirs.amax();
            assert!(
                err < 1e-12,
                "v {v} dt {dt} tau {tau}: relative error {err:.3e}"
            );
        }
    }

    #[test]
    fn zoh_is_exact_for_the_lag_and_the_kinematics() {
        let (v, dt) = (20.0, 0.05);
        let d = MODEL.zoh(v, dt);
        // The lag alone: δ⁺ = e^{−dt/τ} δ + (1 − e^{−dt/τ}) u.
        let a = (-dt / MODEL.tau).exp();
        assert!((d.phi[(4, 4)] - a).abs() < 1e-15 && (d.gamma[4] - (1.0 - a)).abs() < 1e-15);
        // e_y and Δψ do not feed back into the dynamics: their columns are exact.
        assert_eq!((d.phi[(0, 0)], d.phi[(1, 1)]), (1.0, 1.0));
        assert!((d.phi[(0, 1)] - v * dt).abs() < 1e-14);
        // Curvature column: Δψ̇ = −vx ρ, ė_y = vx Δψ ⇒ Δψ⁺ = −vx ρ dt, e_y⁺ = −vx² ρ dt²/2.
        assert!((d.e[1] + v * dt).abs() < 1e-14 && (d.e[0] + v * v * dt * dt / 2.0).abs() < 1e-13);
        // Steady state is a fixed point of the discrete model too.
        let rho = 0.01;
        let (x, u) = MODEL.steady_state(v, rho);
        let next = d.phi * x + d.gamma * u + d.e * rho;
        assert!((next - x).amax() < 1e-12, "{next} vs {x}");
    }

    #[test]
    fn steady_state_with_a_disturbance_solves_the_model() {
        for (v, rho) in [(5.0, 0.05), (25.0, -0.004)] {
            let w = V2::new(0.3, -0.2);
            let (a, b, e) = MODEL.continuous(v);
            let (x, u) = MODEL.steady_state_with(v, rho, &w);
            let mut dx = a * x + b * u + e * rho;
            dx[2] += w[0];
            dx[3] += w[1];
            assert!(dx.amax() < 1e-9 * x.amax(), "v {v}: ẋ = {dx}");
            assert_eq!(x[0], 0.0);
            // And the discrete model holds it too.
            let d = MODEL.zoh(v, 0.05);
            let next = d.phi * x + d.gamma * u + d.e * rho + d.g * w;
            assert!((next - x).amax() < 1e-12, "{next} vs {x}");
        }
    }

    #[test]
    fn steady_state_solves_the_continuous_model() {
        for (v, rho) in [(5.0, 0.05), (25.0, -0.004), (30.0, 0.01)] {
            let (a, b, e) = MODEL.continuous(v);
            let (x, u) = MODEL.steady_state(v, rho);
            let dx = a * x + b * u + e * rho;
            assert!(dx.amax() < 1e-9 * x.amax(), "v {v}: ẋ = {dx}");
            let n = &MODEL.nominal;
            let g = understeer_gradient(n.m, 1.06, 1.85, n.cf, n.cr);
            assert!((u - (2.91 + g * v * v) * rho).abs() < 1e-15);
        }
    }

    #[test]
    fn table_interpolation_error_is_small() {
        let dt = 0.05;
        let t = SpeedTable::build(5.0, 36.0, |v| {
            Ok::<_, ()>(TableEntry {
                step: MODEL.zoh(v, dt),
                terminal: M5::identity() * v,
            })
        })
        .unwrap();
        let (lo, hi) = t.range();
        assert!(lo == 5.0 && hi >= 36.0);
        let mut worst: f64 = 0.0;
        for w in t.speeds().windows(2) {
            let v = 0.5 * (w[0] + w[1]);
            let exact = MODEL.zoh(v, dt);
            let got = t.at(v).step;
            let err = (got.phi - exact.phi).amax() / exact.phi.amax();
            let err_g = (got.gamma - exact.gamma).amax() / exact.gamma.amax();
            worst = worst.max(err).max(err_g);
        }
        // Measured 1.29e-5 at 1 % spacing (second-order error of linear interpolation).
        assert!(worst < 5e-5, "worst relative error {worst:.3e}");
        // Grid speeds are reproduced and speeds outside are clamped.
        let v3 = t.speeds()[3];
        assert_eq!(t.at(v3).step, MODEL.zoh(v3, dt));
        assert_eq!(t.at(1.0).step, t.at(5.0).step);
        assert_eq!(t.at(100.0).step, t.at(hi).step);
    }
}
