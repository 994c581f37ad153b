//! Controller 3 with `lqr_actuator = true` (issue 10 item 3): the LQR "made fair". It runs the
//! same law as the actuator-aware design ([`super::aware`]: the integral of e_y, the
//! steady-state-compensated errors, the controller's copy of the told actuator) with gains from
//! the continuous-time Riccati equation of the same design model ([`crate::aware::design_model`])
//! at the nominal point (m_nom, Iz_nom, Cf0, Cr0) and the told actuator, at [`LQR_SPEEDS`]
//! speeds over [aware_vx_min, aware_vx_max] (linear interpolation between them, clamped
//! outside), with Q = CᵀC and R = DᵀD of the same performance output (the Bryson tolerances
//! `aware_tol_*`). The feedforward is the steady state of the previewed curvature with the
//! nominal model (no adaptation), as in Apollo's lateral LQR.
//!
//! The Riccati equation is solved as in [`super::lqr`] (matrix sign function of the Hamiltonian,
//! P from its stable invariant subspace), here for the 7-state model, and each solution is
//! checked (residual, P ⪰ 0, closed loop Hurwitz).

use nalgebra::{DMatrix, DVector};

use super::lqr::{LQR_SPEEDS, LqrError};
use crate::aware::design_model::{AwareModel, Corner, NX};
use crate::aware::synthesis::{Tolerances, performance};
use crate::model::actuator::SteeringActuator;

/// Gains of the 7-state law at [`LQR_SPEEDS`] speeds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainTable {
    /// Design speeds, increasing \[m/s\].
    pub speeds: [f64; LQR_SPEEDS],
    /// K at each speed (δ_fb = K x).
    pub k: [[f64; NX]; LQR_SPEEDS],
}

impl GainTable {
    /// K(v), linearly interpolated between the design speeds, clamped outside.
    pub fn gain(&self, vx: f64) -> [f64; NX] {
        let s = &self.speeds;
        let v = vx.clamp(s[0], s[LQR_SPEEDS - 1]);
        let j = s.partition_point(|&x| x <= v).clamp(1, LQR_SPEEDS - 1) - 1;
        let u = ((v - s[j]) / (s[j + 1] - s[j])).clamp(0.0, 1.0);
        std::array::from_fn(|i| self.k[j][i] + u * (self.k[j + 1][i] - self.k[j][i]))
    }
}

/// Newton–Kleinman iteration for the CARE from `p0`: with K = R⁻¹BᵀP, solve the Lyapunov
/// equation (A − BK)ᵀP⁺ + P⁺(A − BK) + Q + KᵀRK = 0 (Kronecker form, n² unknowns) and repeat;
/// quadratic convergence from a stabilising K. `None` when K does not stabilise or a solve fails.
fn newton_kleinman(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: f64,
    p0: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let id = DMatrix::<f64>::identity(n, n);
    let mut p = p0.clone();
    for _ in 0..20 {
        let k = b.transpose() * &p / r;
        let acl_t = (a - b * &k).transpose();
        if crate::eigen::max_real_part(&acl_t) >= 0.0 {
            return None;
        }
        let m = id.kronecker(&acl_t) + acl_t.kronecker(&id);
        let c = -(q + k.transpose() * &k * r);
        let x = m.lu().solve(&DVector::from_column_slice(c.as_slice()))?;
        let next = DMatrix::from_column_slice(n, n, x.as_slice());
        let next = (&next + next.transpose()) * 0.5;
        let step = (&next - &p).norm() / next.norm().max(f64::MIN_POSITIVE);
        p = next;
        if step < 1e-14 {
            break;
        }
    }
    p.iter().all(|x| x.is_finite()).then_some(p)
}

/// Solves AᵀP + PA − PBR⁻¹BᵀP + Q = 0 for a single input; returns (P, K = R⁻¹BᵀP).
pub fn care_dense(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), String> {
    let n = a.nrows();
    let s = b * b.transpose() / r;
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&s));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let zi = z
            .clone()
            .try_inverse()
            .ok_or("Hamiltonian sign iteration hit a singular matrix")?;
        let det = z.determinant().abs();
        let c = if det > 0.0 && det.is_finite() {
            det.powf(-1.0 / (2 * n) as f64)
        } else {
            1.0
        };
        let zn = (&z * c + zi / c) * 0.5;
        let diff = (&zn - &z).norm() / zn.norm();
        z = zn;
        if diff < 1e-13 {
            converged = true;
            break;
        }
    }
    let id = DMatrix::<f64>::identity(n, n);
    let w11 = z.view((0, 0), (n, n)).into_owned();
    let w12 = z.view((0, n), (n, n)).into_owned();
    let w21 = z.view((n, 0), (n, n)).into_owned();
    let w22 = z.view((n, n), (n, n)).into_owned();
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + &id));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &id)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let p = lhs.svd(true, true).solve(&rhs, 1e-14)?;
    let mut p = (&p + p.transpose()) * 0.5;
    let residual = |p: &DMatrix<f64>| {
        let res = a.transpose() * p + p * a - p * &s * p + q;
        let scale = (a.transpose() * p).norm() + q.norm() + 1.0;
        (res.norm(), scale)
    };
    let (mut res, mut scale) = residual(&p);
    if !converged || res > 1e-6 * scale {
        // Badly scaled weights (e.g. a tolerance at its declared bound) leave the sign
        // iteration unconverged or its P inaccurate; Newton–Kleinman steps from its gain fix
        // that when the gain stabilises.
        if let Some(refined) = newton_kleinman(a, b, q, r, &p) {
            p = refined;
            (res, scale) = residual(&p);
        }
    }
    if res > 1e-6 * scale {
        return Err(if converged {
            format!("Riccati residual {res:.3e} too large")
        } else {
            "matrix sign iteration did not converge (eigenvalues near the imaginary axis?) and \
             the Newton-Kleinman refinement did not recover"
                .into()
        });
    }
    let min_eig = crate::eigen::symmetric_min(&p);
    if min_eig < -1e-9 * p.norm() {
        return Err(format!(
            "P is not positive semidefinite (smallest eigenvalue {min_eig:.3e})"
        ));
    }
    let k = b.transpose() * &p / r;
    let acl = a - b * &k;
    if crate::eigen::max_real_part(&acl) >= 0.0 {
        return Err("closed loop not stable".into());
    }
    Ok((p, k))
}

/// The gain table for the nominal `corner` of `model` (its speed range), the told actuator at
/// sample time `h` and the tolerances.
pub fn design(
    model: &AwareModel,
    corner: &Corner,
    told: &SteeringActuator,
    h: f64,
    tol: &Tolerances,
) -> Result<GainTable, LqrError> {
    let (c, d) = performance(tol);
    let q = c.transpose() * &c;
    let r = (d.transpose() * &d)[(0, 0)];
    let (v0, v1) = (model.speeds.vx_min, model.speeds.vx_max);
    let mut speeds = [0.0; LQR_SPEEDS];
    let mut k = [[0.0; NX]; LQR_SPEEDS];
    for j in 0..LQR_SPEEDS {
        let v = v0 + (v1 - v0) * j as f64 / (LQR_SPEEDS - 1) as f64;
        let (a, b) = model.matrices(v, 1.0 / v, corner, told.tau, told.pade_time(h));
        let a = DMatrix::from_column_slice(NX, NX, a.as_slice());
        let b = DMatrix::from_column_slice(NX, 1, b.as_slice());
        let (_, kk) = care_dense(&a, &b, &q, r).map_err(|what| LqrError { vx: v, what })?;
        speeds[j] = v;
        for i in 0..NX {
            k[j][i] = -kk[(0, i)];
        }
    }
    Ok(GainTable { speeds, k })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dense_riccati_matches_the_4_state_solver() {
        // The 4-state error model at 20 m/s: care_dense agrees with super::lqr::care.
        let m = crate::model::error_model::ErrorModel { lf: 1.06, lr: 1.85 };
        let nom = crate::model::error_model::NominalParams {
            m: 1200.0,
            iz: 1081.0,
            cf: 160000.0,
            cr: 103500.0,
        };
        let e = m.at_nominal(20.0, &nom);
        let q4 = nalgebra::Matrix4::from_diagonal(&nalgebra::Vector4::new(0.05, 1.0, 0.0, 0.0));
        let (p4, k4) = super::super::lqr::care(&e.A, &e.B1, &q4, 10.0).unwrap();
        let a = DMatrix::from_column_slice(4, 4, e.A.as_slice());
        let b = DMatrix::from_column_slice(4, 1, e.B1.as_slice());
        let q = DMatrix::from_column_slice(4, 4, q4.as_slice());
        let (p, k) = care_dense(&a, &b, &q, 10.0).unwrap();
        for i in 0..4 {
            assert!((k[(0, i)] - k4[i]).abs() <= 1e-9 * k4[i].abs().max(1.0));
            for j in 0..4 {
                assert!((p[(i, j)] - p4[(i, j)]).abs() <= 1e-9 * p4.norm());
            }
        }
    }

    #[test]
    fn table_interpolates_and_clamps() {
        let mut t = GainTable {
            speeds: std::array::from_fn(|j| 8.0 + 2.2 * j as f64),
            k: [[0.0; NX]; LQR_SPEEDS],
        };
        for j in 0..LQR_SPEEDS {
            t.k[j][0] = j as f64;
        }
        assert_eq!(t.gain(8.0)[0], 0.0);
        assert!((t.gain(9.1)[0] - 0.5).abs() < 1e-12);
        assert_eq!(t.gain(100.0)[0], (LQR_SPEEDS - 1) as f64);
        assert_eq!(t.gain(1.0)[0], 0.0);
    }
}
