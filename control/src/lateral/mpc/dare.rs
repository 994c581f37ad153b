//! The MPC's terminal cost: the stabilising solution P of the discrete algebraic Riccati equation
//! (DARE) of one discretised step (Φ, Γ) with stage cost xᵀQx + R u²:
//!
//! ```text
//! P = Q + ΦᵀPΦ − ΦᵀPΓ (R + ΓᵀPΓ)⁻¹ ΓᵀPΦ
//! ```
//!
//! so that xᵀP x is the infinite-horizon LQ cost-to-go of the unconstrained tail (the Δu term of
//! the stage cost is left out of the tail). Solved with the structured doubling algorithm
//! (A₀ = Φ, G₀ = Γ R⁻¹ Γᵀ, H₀ = Q; W = I + G H;
//! A⁺ = A W⁻¹ A, G⁺ = G + A W⁻¹ G Aᵀ, H⁺ = H + Aᵀ H W⁻¹ A; H → P quadratically), then checked:
//! residual, symmetry, P ⪰ 0 and the closed loop Φ − ΓK (K = (R + ΓᵀPΓ)⁻¹ΓᵀPΦ) inside the unit
//! circle.

use super::model::{M5, V5};

/// Largest number of doubling steps.
const MAX_DOUBLINGS: usize = 60;

/// Solve the DARE for (Φ, Γ, Q, R); `Err` says what failed.
pub fn dare(phi: &M5, gamma: &V5, q: &M5, r: f64) -> Result<M5, String> {
    let i5 = M5::identity();
    let (mut a, mut g, mut h) = (*phi, gamma * gamma.transpose() / r, *q);
    let mut converged = false;
    for _ in 0..MAX_DOUBLINGS {
        let w = (i5 + g * h)
            .try_inverse()
            .ok_or("doubling step hit a singular I + G H")?;
        let wa = w * a;
        let a_next = a * wa;
        let g_next = g + a * w * g * a.transpose();
        let h_next = h + a.transpose() * h * wa;
        let change = (h_next - h).amax();
        a = a_next;
        g = (g_next + g_next.transpose()) * 0.5;
        h = (h_next + h_next.transpose()) * 0.5;
        if !h.iter().all(|v| v.is_finite()) {
            return Err("doubling diverged (not stabilisable?)".into());
        }
        if change <= 1e-13 * h.amax().max(1e-300) {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err("doubling did not converge".into());
    }
    let p = h;
    let s = r + (gamma.transpose() * p * gamma)[0];
    let k = gamma.transpose() * p * phi / s;
    let res = q + phi.transpose() * p * phi - phi.transpose() * p * gamma * k - p;
    if res.amax() > 1e-8 * p.amax().max(q.amax()) {
        return Err(format!("DARE residual {:.3e} too large", res.amax()));
    }
    let min_eig = crate::eigen::symmetric_min(&p);
    if min_eig < -1e-9 * p.amax() {
        return Err(format!(
            "P is not positive semidefinite (smallest eigenvalue {min_eig:.3e})"
        ));
    }
    let acl = phi - gamma * k;
    let rho = crate::eigen::spectral_radius(&acl);
    if rho >= 1.0 {
        return Err(format!("closed loop not stable (spectral radius {rho:.6})"));
    }
    Ok(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_closed_form() {
        // x⁺ = a x + b u, cost q x² + r u² (the other states decoupled, stable, unweighted):
        // p = q + a² p − a² b² p²/(r + b² p) ⇔ b² p² + (r − a² r − q b²) p − q r = 0.
        let (a, b, q, r) = (1.05, 0.2, 2.0, 0.5);
        let mut phi = M5::identity() * 0.5;
        phi[(0, 0)] = a;
        let mut gamma = V5::zeros();
        gamma[0] = b;
        let mut qm = M5::zeros();
        qm[(0, 0)] = q;
        let p = dare(&phi, &gamma, &qm, r).unwrap();
        let (c2, c1, c0) = (b * b, r - a * a * r - q * b * b, -q * r);
        let expect = (-c1 + (c1 * c1 - 4.0 * c2 * c0).sqrt()) / (2.0 * c2);
        assert!(
            (p[(0, 0)] - expect).abs() < 1e-10 * expect,
            "{} vs {expect}",
            p[(0, 0)]
        );
        assert!(p.iter().enumerate().all(|(i, v)| i == 0 || v.abs() < 1e-12));
    }

    #[test]
    fn unstabilisable_is_refused() {
        // An unstable mode the input does not reach, weighted: no stabilising solution.
        let mut phi = M5::identity() * 0.5;
        phi[(1, 1)] = 1.2;
        let mut gamma = V5::zeros();
        gamma[0] = 1.0;
        let q = M5::identity();
        assert!(dare(&phi, &gamma, &q, 1.0).is_err());
    }
}
