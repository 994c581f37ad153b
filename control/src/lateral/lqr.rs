//! Baseline `controller = 3`: LQR on the paper's error model (eq. 12–13,
//! [`crate::model::error_model`]) with nominal parameters, scheduled over speed, plus the same
//! curvature feedforward (issue 5 item 5, "Apollo-style").
//!
//! Apollo's lateral LQR uses the states \[e_y, ė_y, e_ψ, ė_ψ\]; here the paper's
//! x = \[e_y, Δψ, v_y, r\] is kept so that all controllers act on the same error model. At each of
//! [`LQR_SPEEDS`] speeds evenly spaced over \[vx_min, vx_max\] the continuous-time algebraic Riccati
//! equation AᵀP + PA − PBR⁻¹BᵀP + Q = 0 is solved once at design time with the matrix sign
//! function of the Hamiltonian (Newton iteration with determinant scaling; the stabilising P
//! spans the stable invariant subspace: \[W12; W22 + I\] P = −\[W11 + I; W21\], solved by SVD least
//! squares), and K = R⁻¹BᵀP. Each solution is checked: Riccati residual, symmetry, P ⪰ 0 and
//! closed-loop eigenvalues in the open left half-plane. At run time the gain is interpolated
//! linearly in vx between the two neighbouring speeds (clamped outside): no Riccati iteration
//! per step, unlike Apollo, to keep the step at ~µs. The sign: δ_fb = −K x (ISO 8855, e_y > 0
//! left), returned as the row `k` with δ_fb = k·x.

use nalgebra::{SMatrix, SVector};

use crate::model::error_model::{ErrorModel, NominalParams};

/// Number of speeds at which the Riccati equation is solved.
pub const LQR_SPEEDS: usize = 11;

type M4 = SMatrix<f64, 4, 4>;
type M8 = SMatrix<f64, 8, 8>;
type V4 = SVector<f64, 4>;

/// Why an LQR design failed.
#[derive(Debug, Clone, PartialEq)]
pub struct LqrError {
    /// Speed of the failing design \[m/s\].
    pub vx: f64,
    /// What failed.
    pub what: String,
}

impl std::fmt::Display for LqrError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LQR design at vx = {} m/s: {}", self.vx, self.what)
    }
}

impl std::error::Error for LqrError {}

/// Solve the CARE for (A, b, Q, r) and return (P, K) with u = −K x.
pub fn care(a: &M4, b: &V4, q: &M4, r: f64) -> Result<(M4, [f64; 4]), String> {
    let s = b * b.transpose() / r;
    let mut h = M8::zeros();
    h.fixed_view_mut::<4, 4>(0, 0).copy_from(a);
    h.fixed_view_mut::<4, 4>(0, 4).copy_from(&(-s));
    h.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-q));
    h.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    // Newton converges quadratically: once the relative change is below 1e-10, one more step
    // reaches the rounding level. There it can stagnate above 1e-13 when the Hamiltonian is
    // ill-conditioned (e.g. r = 1e-6: changes of 1e-12 for ever), so that step ends the
    // iteration; the residual, P ⪰ 0 and closed-loop checks below judge the result.
    let mut close = false;
    for _ in 0..100 {
        let zi = z
            .try_inverse()
            .ok_or("Hamiltonian sign iteration hit a singular matrix")?;
        let det = z.determinant().abs();
        let c = if det > 0.0 && det.is_finite() {
            det.powf(-1.0 / 8.0)
        } else {
            1.0
        };
        let zn = (z * c + zi / c) * 0.5;
        let diff = (zn - z).norm() / zn.norm();
        z = zn;
        if diff < 1e-13 || close {
            converged = true;
            break;
        }
        close = diff < 1e-10;
    }
    if !converged {
        return Err(
            "matrix sign iteration did not converge (eigenvalues near the imaginary axis?)".into(),
        );
    }
    let w11 = z.fixed_view::<4, 4>(0, 0).into_owned();
    let w12 = z.fixed_view::<4, 4>(0, 4).into_owned();
    let w21 = z.fixed_view::<4, 4>(4, 0).into_owned();
    let w22 = z.fixed_view::<4, 4>(4, 4).into_owned();
    let mut lhs = SMatrix::<f64, 8, 4>::zeros();
    lhs.fixed_view_mut::<4, 4>(0, 0).copy_from(&w12);
    lhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(w22 + M4::identity()));
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    rhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&(-(w11 + M4::identity())));
    rhs.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-w21));
    let p = lhs.svd(true, true).solve(&rhs, 1e-14)?;
    let p = (p + p.transpose()) * 0.5;
    let res = a.transpose() * p + p * a - p * s * p + q;
    let scale = (a.transpose() * p).norm() + q.norm() + 1.0;
    if res.norm() > 1e-6 * scale {
        return Err(format!("Riccati residual {:.3e} too large", res.norm()));
    }
    let min_eig = crate::eigen::symmetric_min(&p);
    if min_eig < -1e-9 * p.norm() {
        return Err(format!(
            "P is not positive semidefinite (smallest eigenvalue {min_eig:.3e})"
        ));
    }
    let k = b.transpose() * p / r;
    let acl = a - b * k;
    if crate::eigen::max_real_part(&acl) >= 0.0 {
        return Err("closed loop not stable".into());
    }
    Ok((p, [k[0], k[1], k[2], k[3]]))
}

/// LQR gains solved at [`LQR_SPEEDS`] speeds, interpolated in vx.
#[derive(Debug, Clone, PartialEq)]
pub struct LqrSchedule {
    speeds: [f64; LQR_SPEEDS],
    /// Rows k with δ_fb = k·x at each speed (k = −K).
    gains: [[f64; 4]; LQR_SPEEDS],
}

impl LqrSchedule {
    /// Design at evenly spaced speeds in \[vx_min, vx_max\] for the error model at the nominal
    /// point `nominal`, with Q = diag(q) and R = r.
    pub fn design(
        model: &ErrorModel,
        nominal: &NominalParams,
        q: [f64; 4],
        r: f64,
        vx_min: f64,
        vx_max: f64,
    ) -> Result<Self, LqrError> {
        let qm = M4::from_diagonal(&V4::from(q));
        let mut speeds = [0.0; LQR_SPEEDS];
        let mut gains = [[0.0; 4]; LQR_SPEEDS];
        for j in 0..LQR_SPEEDS {
            let v = vx_min + (vx_max - vx_min) * j as f64 / (LQR_SPEEDS - 1) as f64;
            let e = model.at_nominal(v, nominal);
            let (_, k) = care(&e.A, &e.B1, &qm, r).map_err(|what| LqrError { vx: v, what })?;
            speeds[j] = v;
            gains[j] = [-k[0], -k[1], -k[2], -k[3]];
        }
        Ok(LqrSchedule { speeds, gains })
    }

    /// Interpolated gain row at vx (δ_fb = k·x).
    pub fn gain(&self, vx: f64) -> [f64; 4] {
        let v = vx.clamp(self.speeds[0], self.speeds[LQR_SPEEDS - 1]);
        let j = self
            .speeds
            .partition_point(|&s| s <= v)
            .saturating_sub(1)
            .min(LQR_SPEEDS - 2);
        let u = (v - self.speeds[j]) / (self.speeds[j + 1] - self.speeds[j]);
        let mut k = [0.0; 4];
        for (i, ki) in k.iter_mut().enumerate() {
            *ki = self.gains[j][i] + u * (self.gains[j + 1][i] - self.gains[j][i]);
        }
        k
    }

    /// δ_fb = k(vx)·x.
    pub fn feedback(&self, vx: f64, x: &[f64; 4]) -> f64 {
        self.gain(vx).iter().zip(x.iter()).map(|(a, b)| a * b).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: ErrorModel = ErrorModel { lf: 1.06, lr: 1.85 };
    const NOMINAL: NominalParams = NominalParams {
        m: 1200.0,
        iz: 1081.0,
        cf: 160_000.0,
        cr: 103_500.0,
    };

    fn matrices(v: f64) -> (M4, V4) {
        let e = MODEL.at_nominal(v, &NOMINAL);
        (e.A, e.B1)
    }

    #[test]
    fn scalar_care_matches_closed_form_via_decoupled_check() {
        // Double integrator ẍ = u embedded: check against the known solution
        // P = [[√3, 1], [1, √3]] for Q = I, R = 1 (first two states), the others decoupled stable.
        let a = M4::new(
            0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -2.0,
        );
        let b = V4::new(0.0, 1.0, 0.0, 0.0);
        let q = M4::from_diagonal(&V4::new(1.0, 1.0, 0.0, 0.0));
        let (p, k) = care(&a, &b, &q, 1.0).unwrap();
        let s3 = 3f64.sqrt();
        assert!(
            (p[(0, 0)] - s3).abs() < 1e-9
                && (p[(0, 1)] - 1.0).abs() < 1e-9
                && (p[(1, 1)] - s3).abs() < 1e-9,
            "{p}"
        );
        assert!((k[0] - 1.0).abs() < 1e-9 && (k[1] - s3).abs() < 1e-9);
    }

    #[test]
    fn schedule_stabilises_error_model_with_correct_signs() {
        let sch =
            LqrSchedule::design(&MODEL, &NOMINAL, [0.05, 1.0, 0.0, 0.0], 1.0, 5.0, 30.0).unwrap();
        for &v in &[5.0, 12.3, 25.0, 30.0] {
            let k = sch.gain(v);
            // Left of the path (e_y > 0) → steer right (δ < 0).
            assert!(k[0] < 0.0 && k[1] < 0.0, "v {v}: {k:?}");
            let (a, b) = matrices(v);
            let kk = SMatrix::<f64, 1, 4>::new(k[0], k[1], k[2], k[3]);
            let acl = a + b * kk;
            assert!(
                acl.complex_eigenvalues().iter().all(|e| e.re < 0.0),
                "v {v}"
            );
        }
        // The FMU's declared extremes of the weights design too (issue 14 item 3): r = 1e-6
        // stagnates the sign iteration at ~1e-12 relative change; the checks of `care` (residual,
        // P ⪰ 0, stable closed loop) accept the result, and cheap control means high gain.
        let cheap =
            LqrSchedule::design(&MODEL, &NOMINAL, [0.05, 1.0, 0.0, 0.0], 1e-6, 5.0, 30.0).unwrap();
        assert!(
            cheap.gain(7.5)[0] < 100.0 * sch.gain(7.5)[0],
            "{:?}",
            cheap.gain(7.5)
        );
        for (q, r) in [
            ([1e-6, 1.0, 0.0, 0.0], 10.0),
            ([0.05, 1e-6, 0.0, 0.0], 10.0),
            ([0.05, 1.0, 0.0, 0.0], 1e6),
        ] {
            LqrSchedule::design(&MODEL, &NOMINAL, q, r, 5.0, 30.0).unwrap();
        }
        // Interpolation hits the design speeds exactly.
        let (a, b) = matrices(15.0);
        let q = M4::from_diagonal(&V4::new(0.05, 1.0, 0.0, 0.0));
        let (_, k) = care(&a, &b, &q, 1.0).unwrap();
        let g = sch.gain(15.0);
        for i in 0..4 {
            assert!((g[i] + k[i]).abs() < 1e-9);
        }
    }
}
