//! Feedforward by inversion of the single-track model along the path (issue 11 item 1, extended
//! from the steady state to the transient).
//!
//! If the vehicle follows the path exactly (e_y ≡ 0, so ė_y = v_x Δψ + v_y ≡ 0 by eq. 11), the
//! error model (eq. 12) leaves one free motion, its *zero dynamics*. With the ratios
//! θ = [C_f/m, C_r/m, C_f/I_z, C_r/I_z] (see [`super::stiffness_estimator`]) and v = v_x held constant:
//!
//! ```text
//! v_y = −v Δψ,   r = Δψ̇ + v ρ
//! a11 = −(θ1 + θ2)/v      a12 = −v − (θ1 l_f − θ2 l_r)/v      b1 = θ1
//! a21 = (θ4 l_r − θ3 l_f)/v   a22 = −(θ3 l_f² + θ4 l_r²)/v    b2 = θ3 l_f,   λ = b2/b1
//! Δψ̈ + c1 Δψ̇ + c0 Δψ = g v ρ − v ρ̇,
//!     c1 = λ v − a22 + λ a12,   c0 = (a21 − λ a11) v,   g = a22 − λ a12
//! δ_ref = (−v Δψ̇ + a11 v Δψ − a12 r)/b1                          (eq. 12, row v̇_y)
//! ```
//!
//! c0, c1 > 0 for a forward-driving car (tested), so the zero dynamics are stable and can be run
//! forward in time along the path. In a steady turn (ρ̇ = 0) they settle at Δψ_ss = g v ρ/c0 =
//! −β_ss and δ_ref = (L + K_us v²) ρ, the steady-state steering of errata 1 (tested): the
//! steady-state feedforward of item 1 is the constant-curvature limit of this one.
//!
//! The actuator (dead time d, lag τ, the ZOH's h/2) is inverted too: the command that makes the
//! modelled road-wheel angle equal δ_ref(t) is u_ff(t) = δ_ref(t + T) + τ δ̇_ref(t + T) with
//! T = d + h/2, so the feedforward runs a second copy of the zero dynamics at the preview point
//! s + v T (a documented formula from the actuator and the sample time, not a tuned constant).
//! The copy at the vehicle's own s gives the reference states the feedback acts around
//! (Δψ_ref, v_y,ref, r_ref: steady-state-compensated errors, errata 15).

/// Curvature of the path and its arc-length derivative at s.
pub trait CurvatureProfile {
    /// (ρ(s) \[1/m\], dρ/ds(s) \[1/m²\]); beyond the ends the path continues straight.
    fn curvature(&self, s: f64) -> (f64, f64);
}

/// Coefficients of the zero dynamics at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroDynamics {
    a11: f64,
    a12: f64,
    b1: f64,
    c1: f64,
    c0: f64,
    g: f64,
    v: f64,
}

impl ZeroDynamics {
    /// For ratios θ = [C_f/m, C_r/m, C_f/I_z, C_r/I_z], axle distances and speed v > 0.
    pub fn new(theta: [f64; 4], lf: f64, lr: f64, v: f64) -> Self {
        let [t1, t2, t3, t4] = theta;
        let a11 = -(t1 + t2) / v;
        let a12 = -v - (t1 * lf - t2 * lr) / v;
        let a21 = (t4 * lr - t3 * lf) / v;
        let a22 = -(t3 * lf * lf + t4 * lr * lr) / v;
        let lam = t3 * lf / t1;
        ZeroDynamics {
            a11,
            a12,
            b1: t1,
            c1: lam * v - a22 + lam * a12,
            c0: (a21 - lam * a11) * v,
            g: a22 - lam * a12,
            v,
        }
    }

    /// Whether the zero dynamics are stable (c0 > 0 and c1 > 0).
    pub fn is_stable(&self) -> bool {
        self.c0 > 0.0 && self.c1 > 0.0
    }

    /// Δψ̈ for state (Δψ, Δψ̇) and curvature (ρ, dρ/ds).
    pub fn accel(&self, z: [f64; 2], rho: f64, drho_ds: f64) -> f64 {
        let v = self.v;
        -self.c1 * z[1] - self.c0 * z[0] + self.g * v * rho - v * v * drho_ds
    }

    /// The steady state (Δψ_ss, 0) at curvature ρ.
    pub fn steady(&self, rho: f64) -> [f64; 2] {
        [self.g * self.v * rho / self.c0, 0.0]
    }

    /// (δ_ref, δ̇_ref) for state z at curvature (ρ, dρ/ds).
    pub fn steering(&self, z: [f64; 2], rho: f64, drho_ds: f64) -> (f64, f64) {
        let v = self.v;
        let zdd = self.accel(z, rho, drho_ds);
        let delta = (-v * z[1] + self.a11 * v * z[0] - self.a12 * (z[1] + v * rho)) / self.b1;
        let ddelta =
            (-v * zdd + self.a11 * v * z[1] - self.a12 * (zdd + v * v * drho_ds)) / self.b1;
        (delta, ddelta)
    }
}

/// One copy of the zero dynamics that follows a point moving along the path at speed v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceModel {
    /// (Δψ_ref, Δψ̇_ref) \[rad, rad/s\].
    pub z: [f64; 2],
}

/// RK4 substeps per sample in [`ReferenceModel::advance`].
pub const SUBSTEPS: usize = 4;

impl ReferenceModel {
    /// At the steady state of curvature ρ.
    pub fn steady(zd: &ZeroDynamics, rho: f64) -> Self {
        ReferenceModel { z: zd.steady(rho) }
    }

    /// Advance by `dt` while the point moves from `s0` at the speed of `zd`.
    pub fn advance(&mut self, zd: &ZeroDynamics, path: &impl CurvatureProfile, s0: f64, dt: f64) {
        let hs = dt / SUBSTEPS as f64;
        let v = zd.v;
        let f = |z: [f64; 2], s: f64| {
            let (rho, d) = path.curvature(s);
            [z[1], zd.accel(z, rho, d)]
        };
        let mut z = self.z;
        let mut s = s0;
        for _ in 0..SUBSTEPS {
            let k1 = f(z, s);
            let k2 = f(
                [z[0] + 0.5 * hs * k1[0], z[1] + 0.5 * hs * k1[1]],
                s + 0.5 * v * hs,
            );
            let k3 = f(
                [z[0] + 0.5 * hs * k2[0], z[1] + 0.5 * hs * k2[1]],
                s + 0.5 * v * hs,
            );
            let k4 = f([z[0] + hs * k3[0], z[1] + hs * k3[1]], s + v * hs);
            for i in 0..2 {
                z[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            s += v * hs;
        }
        self.z = z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LF: f64 = 1.06;
    const LR: f64 = 1.85;
    const M: f64 = 1200.0;
    const IZ: f64 = 1081.0;
    const CF: f64 = 160000.0;
    const CR: f64 = 103500.0;

    fn theta() -> [f64; 4] {
        [CF / M, CR / M, CF / IZ, CR / IZ]
    }

    #[test]
    fn zero_dynamics_are_stable_over_the_speed_range() {
        for v in [1.0, 3.0, 8.0, 15.0, 30.0, 60.0] {
            let zd = ZeroDynamics::new(theta(), LF, LR, v);
            assert!(zd.is_stable(), "v = {v}: c0 {} c1 {}", zd.c0, zd.c1);
        }
    }

    #[test]
    fn steady_state_is_errata_1_steering_and_minus_the_sideslip() {
        let (v, rho) = (25.0, 0.01);
        let zd = ZeroDynamics::new(theta(), LF, LR, v);
        let z = zd.steady(rho);
        let (delta, ddelta) = zd.steering(z, rho, 0.0);
        let l = LF + LR;
        let g = M * (CR * LR - CF * LF) / (CF * CR * l);
        assert!(
            (delta - (l + g * v * v) * rho).abs() < 1e-12,
            "δ_ss {delta}"
        );
        assert!(ddelta.abs() < 1e-12);
        // Independent steady state of eq. (12): solve A x + B δ + E ρ = 0 with e_y = 0.
        let a33 = -(CF + CR) / (M * v);
        let a34 = -v - (CF * LF - CR * LR) / (M * v);
        let a43 = (CR * LR - CF * LF) / (IZ * v);
        let a44 = -(CF * LF * LF + CR * LR * LR) / (IZ * v);
        // r = vρ; rows v̇y = 0, ṙ = 0 → unknowns (vy, δ).
        let m = nalgebra::Matrix2::new(a33, CF / M, a43, CF * LF / IZ);
        let rhs = nalgebra::Vector2::new(-a34 * v * rho, -a44 * v * rho);
        let sol = m.try_inverse().unwrap() * rhs;
        assert!((sol[1] - delta).abs() < 1e-12, "δ {} vs {}", sol[1], delta);
        // Δψ_ss = −v_y/v.
        assert!(
            (z[0] + sol[0] / v).abs() < 1e-12,
            "Δψ_ss {} vs {}",
            z[0],
            -sol[0] / v
        );
    }

    struct Ramp;
    impl CurvatureProfile for Ramp {
        // ρ rises linearly from 0 at s = 0 to 0.02 at s = 50 m, then stays (a clothoid into an arc).
        fn curvature(&self, s: f64) -> (f64, f64) {
            if s < 0.0 {
                (0.0, 0.0)
            } else if s < 50.0 {
                (0.02 * s / 50.0, 0.02 / 50.0)
            } else {
                (0.02, 0.0)
            }
        }
    }

    #[test]
    fn the_inverse_steering_makes_the_single_track_model_follow_the_path() {
        // Drive the exact single-track model (eq. 12) with δ_ref from the reference model and
        // check that e_y stays ~0 through a clothoid into an arc.
        let v = 20.0;
        let zd = ZeroDynamics::new(theta(), LF, LR, v);
        let h = 0.01;
        let mut rm = ReferenceModel::steady(&zd, 0.0);
        let s0 = -20.0;
        // Error-model state [e_y, Δψ, v_y, r].
        let mut x = [0.0f64; 4];
        let a33 = -(CF + CR) / (M * v);
        let a34 = -v - (CF * LF - CR * LR) / (M * v);
        let a43 = (CR * LR - CF * LF) / (IZ * v);
        let a44 = -(CF * LF * LF + CR * LR * LR) / (IZ * v);
        let mut worst: f64 = 0.0;
        let nsteps = (6.0 / h) as usize;
        for k in 0..nsteps {
            let s = s0 + v * h * k as f64;
            let (rho, d) = Ramp.curvature(s);
            // Held over the sample, the command leads by h/2 (the ZOH's mean delay, as the
            // controller's preview T = d + h/2 does with d = 0).
            let (delta_ref, ddelta_ref) = zd.steering(rm.z, rho, d);
            let delta = delta_ref + 0.5 * h * ddelta_ref;
            // Fine RK4 of the plant over the sample with δ held and ρ moving.
            let f = |x: [f64; 4], s: f64| {
                let (rho, _) = Ramp.curvature(s);
                [
                    v * x[1] + x[2],
                    x[3] - v * rho,
                    a33 * x[2] + a34 * x[3] + CF / M * delta,
                    a43 * x[2] + a44 * x[3] + CF * LF / IZ * delta,
                ]
            };
            let n = 20;
            let hs = h / n as f64;
            let mut ss = s;
            for _ in 0..n {
                let k1 = f(x, ss);
                let x2: [f64; 4] = std::array::from_fn(|i| x[i] + 0.5 * hs * k1[i]);
                let k2 = f(x2, ss + 0.5 * v * hs);
                let x3: [f64; 4] = std::array::from_fn(|i| x[i] + 0.5 * hs * k2[i]);
                let k3 = f(x3, ss + 0.5 * v * hs);
                let x4: [f64; 4] = std::array::from_fn(|i| x[i] + hs * k3[i]);
                let k4 = f(x4, ss + v * hs);
                for i in 0..4 {
                    x[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
                ss += v * hs;
            }
            rm.advance(&zd, &Ramp, s, h);
            worst = worst.max(x[0].abs());
        }
        // Open loop over 6 s (measured 3.1e-4 m): the inverse is exact up to the RK4 and the
        // first-order hold correction.
        assert!(worst < 1e-3, "max |e_y| {worst} m with the exact inverse");
        // And in the arc the steering is the steady state.
        let (rho, _) = Ramp.curvature(1000.0);
        let (d_end, _) = zd.steering(rm.z, rho, 0.0);
        let l = LF + LR;
        let g = M * (CR * LR - CF * LF) / (CF * CR * l);
        assert!((d_end - (l + g * v * v) * rho).abs() < 1e-6);
    }
}
