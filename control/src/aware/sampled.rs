//! The implemented loop in discrete time, for the a-posteriori verification (issue 11 item 2):
//! the plant's single-track error dynamics (eq. 12) with the *true* steering actuator — an exact
//! dead time d and a first-order lag τ driven by the zero-order-held command — sampled exactly,
//! and the controller as it runs: the integral of e_y, its own actuator copy
//! ([`crate::model::actuator::ActuatorModel`], the *told* τ and d) and the gain row
//! K = [K_∫, K_ey, K_Δψ, K_vy, K_r, K_p, K_δ].
//!
//! Sampling of the dead time: with d = n·h + f (0 ≤ f < h) the lag sees u_{k−n−1} on
//! [t_k, t_k + f) and u_{k−n} on [t_k + f, t_k + h); past commands are states of the loop.
//!
//! The reference trajectory and the feedforward enter additively and do not change stability, so
//! the loop is analysed around zero. Its spectral radius must be < 1.

use nalgebra::{DMatrix, Matrix2, Matrix5, Matrix6, Vector2, Vector5};

use crate::model::actuator::{ActuatorModel, SteeringActuator};

/// The plant of one frozen grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrozenPlant {
    /// Speed \[m/s\].
    pub vx: f64,
    /// Mass \[kg\].
    pub m: f64,
    /// Yaw inertia \[kg·m²\].
    pub iz: f64,
    /// Front axle cornering stiffness \[N/rad\].
    pub cf: f64,
    /// Rear axle cornering stiffness \[N/rad\].
    pub cr: f64,
    /// CG to front axle \[m\].
    pub lf: f64,
    /// CG to rear axle \[m\].
    pub lr: f64,
    /// The plant's actuator.
    pub actuator: SteeringActuator,
}

/// Number of gain entries: [∫e_y, e_y, Δψ, v_y, r, p, δ].
pub const NK: usize = 7;

/// The continuous plant [e_y, Δψ, v_y, r, δ] with its input (the delayed command into the lag).
type Plant5 = (Matrix5<f64>, Vector5<f64>);

/// exp([[A t, B t], [0, 0]]) → (A_d, B_d): the zero-order hold of the 5-state plant over t
/// (fixed-size, no allocation).
fn zoh(a: &Matrix5<f64>, b: &Vector5<f64>, t: f64) -> Plant5 {
    let mut big = Matrix6::zeros();
    big.fixed_view_mut::<5, 5>(0, 0).copy_from(&(a * t));
    big.fixed_view_mut::<5, 1>(0, 5).copy_from(&(b * t));
    let e = crate::expm::expm(&big);
    (
        e.fixed_view::<5, 5>(0, 0).into_owned(),
        e.fixed_view::<5, 1>(0, 5).into_owned(),
    )
}

/// The closed-loop transition matrix of the implemented loop at one frozen point.
pub fn closed_loop(
    p: &FrozenPlant,
    k: &[f64; NK],
    told: &SteeringActuator,
    h: f64,
) -> DMatrix<f64> {
    closed_loop_with(p, k, &ActuatorModel::new(told, h).discrete(), h)
}

/// [`closed_loop`] with the controller's actuator copy already discretised (`copy` = its
/// (A_m, B_m) from [`ActuatorModel::discrete`]; the same for every point of a grid).
pub(crate) fn closed_loop_with(
    p: &FrozenPlant,
    k: &[f64; NK],
    copy: &(Matrix2<f64>, Vector2<f64>),
    h: f64,
) -> DMatrix<f64> {
    let (v, m, iz, cf, cr, lf, lr) = (p.vx, p.m, p.iz, p.cf, p.cr, p.lf, p.lr);
    let tau = p.actuator.tau;
    // Continuous plant: [e_y, Δψ, v_y, r, δ], input: the delayed command into the lag.
    let mut a = Matrix5::zeros();
    a[(0, 1)] = v;
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a[(2, 2)] = -(cf + cr) / (m * v);
    a[(2, 3)] = -v - (cf * lf - cr * lr) / (m * v);
    a[(3, 2)] = (cr * lr - cf * lf) / (iz * v);
    a[(3, 3)] = -(cf * lf * lf + cr * lr * lr) / (iz * v);
    a[(2, 4)] = cf / m;
    a[(3, 4)] = cf * lf / iz;
    a[(4, 4)] = -1.0 / tau;
    let mut b = Vector5::zeros();
    b[4] = 1.0 / tau;
    let d = p.actuator.delay.max(0.0);
    let nd = (d / h + 1e-9).floor() as usize;
    let f = (d - nd as f64 * h).max(0.0);
    let frac = f > 1e-12;
    // With a fractional delay the hold over h is the one over h − f after the one over f
    // (exp(M h) = exp(M (h − f)) exp(M f) for the augmented M): two exponentials, not three.
    let (ad, b_old, b_new) = if frac {
        let (af, bf) = zoh(&a, &b, f);
        let (ahf, bhf) = zoh(&a, &b, h - f);
        (ahf * af, ahf * bf, bhf)
    } else {
        let (ad, bd) = zoh(&a, &b, h);
        (ad, Vector5::zeros(), bd)
    };
    let nreg = nd + usize::from(frac);
    // Loop state: [plant 5, register nreg (u_{k−1} … u_{k−nreg}), I_{k−1}, p̂, δ̂].
    let i_int = 5 + nreg;
    let i_model = i_int + 1;
    let n = i_model + 2;
    // u_k = L ξ_k, with I_k = I_{k−1} + h e_y,k.
    let mut l = DMatrix::zeros(1, n);
    l[(0, 0)] = k[1] + k[0] * h;
    l[(0, 1)] = k[2];
    l[(0, 2)] = k[3];
    l[(0, 3)] = k[4];
    l[(0, i_int)] = k[0];
    l[(0, i_model)] = k[5];
    l[(0, i_model + 1)] = k[6];
    let mut acl = DMatrix::zeros(n, n);
    acl.fixed_view_mut::<5, 5>(0, 0).copy_from(&ad);
    // The delayed commands act through the register (or directly without delay).
    let add_col = |acl: &mut DMatrix<f64>, col: Option<usize>, bcol: &Vector5<f64>| {
        match col {
            Some(c) => {
                for r in 0..5 {
                    acl[(r, c)] += bcol[r];
                }
            }
            None => {
                // Acts through u_k = L ξ.
                for r in 0..5 {
                    for c in 0..n {
                        acl[(r, c)] += bcol[r] * l[(0, c)];
                    }
                }
            }
        }
    };
    // u_{k−nd} is register index nd−1 (or u_k when nd = 0); u_{k−nd−1} is index nd.
    add_col(&mut acl, nd.checked_sub(1).map(|j| 5 + j), &b_new);
    if frac {
        add_col(&mut acl, Some(5 + nd), &b_old);
    }
    if nreg > 0 {
        for c in 0..n {
            acl[(5, c)] = l[(0, c)];
        }
        for j in 1..nreg {
            acl[(5 + j, 5 + j - 1)] = 1.0;
        }
    }
    // Integral: I_k = I_{k−1} + h e_y,k.
    acl[(i_int, i_int)] = 1.0;
    acl[(i_int, 0)] = h;
    // Controller's actuator copy driven by u_k.
    let (am, bm) = copy;
    for r in 0..2 {
        for c in 0..2 {
            acl[(i_model + r, i_model + c)] += am[(r, c)];
        }
        for c in 0..n {
            acl[(i_model + r, c)] += bm[r] * l[(0, c)];
        }
    }
    acl
}

/// Spectral radius of a square matrix (largest |λ|): from the eigenvalues alone
/// ([`super::radius`]), or, when that iteration does not converge within its cap, from the real
/// Schur form ([`crate::eigen`]); +∞ when the eigenvalues cannot be computed.
pub fn spectral_radius(a: &DMatrix<f64>) -> f64 {
    super::radius::spectral_radius(a).unwrap_or_else(|| crate::eigen::spectral_radius(a))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plant(delay: f64, tau: f64) -> FrozenPlant {
        FrozenPlant {
            vx: 20.0,
            m: 1200.0,
            iz: 1081.0,
            cf: 160000.0,
            cr: 103500.0,
            lf: 1.06,
            lr: 1.85,
            actuator: SteeringActuator { tau, delay },
        }
    }

    #[test]
    fn open_loop_is_marginally_stable_and_zero_gain_keeps_the_plant_modes() {
        // K = 0: e_y and Δψ integrate (two eigenvalues at 1), the rest is stable.
        let told = SteeringActuator {
            tau: 0.1,
            delay: 0.05,
        };
        let a = closed_loop(&plant(0.05, 0.1), &[0.0; NK], &told, 0.01);
        let r = spectral_radius(&a);
        assert!((r - 1.0).abs() < 1e-9, "spectral radius {r}");
    }

    #[test]
    fn register_length_follows_the_dead_time() {
        let told = SteeringActuator {
            tau: 0.1,
            delay: 0.05,
        };
        for (d, n) in [(0.0, 8), (0.05, 13), (0.055, 14), (0.1, 18)] {
            let a = closed_loop(&plant(d, 0.1), &[0.0; NK], &told, 0.01);
            assert_eq!(a.nrows(), n, "delay {d}");
        }
    }

    #[test]
    fn a_simulated_step_matches_the_closed_loop_matrix() {
        // Plain simulation of the sampled loop (plant sampled with 1000 substeps, explicit
        // command history) against powers of the closed-loop matrix, for a fractional delay.
        let p = plant(0.037, 0.12);
        let told = SteeringActuator {
            tau: 0.1,
            delay: 0.05,
        };
        let k = [-0.3, -0.8, -2.0, -0.05, -0.2, -0.5, -1.0];
        let h = 0.01;
        let a = closed_loop(&p, &k, &told, h);
        let n = a.nrows();
        let mut xi = DMatrix::zeros(n, 1);
        xi[(0, 0)] = 0.5; // initial e_y
        // Simulation state.
        let (v, lf, lr) = (p.vx, p.lf, p.lr);
        let mut x = [0.5, 0.0, 0.0, 0.0, 0.0f64];
        let mut hist: Vec<f64> = Vec::new(); // u_0, u_1, …
        let mut integral = 0.0;
        let mut model = ActuatorModel::new(&told, h);
        let sub = 1000;
        let hs = h / sub as f64;
        for step in 0..50 {
            integral += h * x[0];
            let u = k[0] * integral
                + k[1] * x[0]
                + k[2] * x[1]
                + k[3] * x[2]
                + k[4] * x[3]
                + k[5] * model.z[0]
                + k[6] * model.z[1];
            hist.push(u);
            model.step(u);
            for j in 0..sub {
                let t = step as f64 * h + (j as f64 + 0.5) * hs;
                let idx = ((t - p.actuator.delay) / h).floor();
                let ud = if idx < 0.0 { 0.0 } else { hist[idx as usize] };
                let f = |x: [f64; 5]| {
                    [
                        v * x[1] + x[2],
                        x[3],
                        -(p.cf + p.cr) / (p.m * v) * x[2]
                            + (-v - (p.cf * lf - p.cr * lr) / (p.m * v)) * x[3]
                            + p.cf / p.m * x[4],
                        (p.cr * lr - p.cf * lf) / (p.iz * v) * x[2]
                            - (p.cf * lf * lf + p.cr * lr * lr) / (p.iz * v) * x[3]
                            + p.cf * lf / p.iz * x[4],
                        (ud - x[4]) / p.actuator.tau,
                    ]
                };
                let k1 = f(x);
                let x2: [f64; 5] = std::array::from_fn(|i| x[i] + 0.5 * hs * k1[i]);
                let k2 = f(x2);
                let x3: [f64; 5] = std::array::from_fn(|i| x[i] + 0.5 * hs * k2[i]);
                let k3 = f(x3);
                let x4: [f64; 5] = std::array::from_fn(|i| x[i] + hs * k3[i]);
                let k4 = f(x4);
                for i in 0..5 {
                    x[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
            xi = &a * xi;
            for i in 0..5 {
                assert!(
                    (xi[(i, 0)] - x[i]).abs() < 1e-9,
                    "step {step} state {i}: {} vs {}",
                    xi[(i, 0)],
                    x[i]
                );
            }
        }
    }
}
