//! The matrix exponential of small fixed-size matrices, for the exact zero-order holds of the
//! MPC's prediction model ([`crate::lateral::mpc::model`], 9 × 9) and of the sampled-loop
//! verification ([`crate::aware::sampled`], 6 × 6).
//!
//! Scaling and squaring (Higham, *Functions of Matrices*, §10.3): Y = X / 2^s with ‖Y‖₁ ≤ 1/4,
//! the degree-12 Taylor polynomial of exp(Y) by Horner's rule, then s squarings. The truncation
//! error of the polynomial is at most Σ_{k≥13} (1/4)^k / k! ≈ 2.4·10⁻¹⁸, far below the rounding
//! error; s = ⌈log₂(4‖X‖₁)⌉, a handful for the holds here (‖X‖₁ grows with the hold and falls
//! with the speed). Smaller code than nalgebra's Padé `exp` (the FMU has a size budget) and no
//! norm estimation. A non-finite X gives a non-finite result (at most [`MAX_HALVINGS`]
//! halvings, so it also ends).

use nalgebra::SMatrix;

/// Degree of the Taylor polynomial.
const TAYLOR_DEGREE: i32 = 12;

/// ‖Y‖₁ bound of the scaled matrix.
const SCALED_NORM: f64 = 0.25;

/// Most halvings (a finite ‖X‖₁ below 2⁶² needs fewer).
pub const MAX_HALVINGS: u32 = 64;

/// exp(X) of a D × D matrix.
pub fn expm<const D: usize>(x: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    let norm = x
        .column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut s = 0;
    let mut scale = 1.0;
    while norm * scale > SCALED_NORM && s < MAX_HALVINGS {
        scale *= 0.5;
        s += 1;
    }
    let y = x * scale;
    let mut e = SMatrix::<f64, D, D>::identity();
    for k in (1..=TAYLOR_DEGREE).rev() {
        e = SMatrix::<f64, D, D>::identity() + (y * e) / f64::from(k);
    }
    for _ in 0..s {
        e = e * e;
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, Matrix6};

    #[test]
    fn matches_nalgebras_pade_exponential() {
        // Single-track plants with their lag (the sampled loop's zero-order hold) at the
        // extremes of the verification grid: slow and fast, light and heavy, fast and slow lag,
        // over a sample and over a fraction of one, and over longer holds.
        for (v, m, tau) in [
            (8.0, 1200.0, 0.0667),
            (30.0, 1700.0, 0.2),
            (19.0, 1450.0, 0.1),
        ] {
            for t in [0.5, 0.05, 0.01, 0.005, 0.0003] {
                // The sampled loop's holds (≤ 10 ms) to 1e-14; the MPC's prediction step and a
                // long hold (more squarings, each doubling both methods' rounding) to 1e-12, the
                // bound of the MPC model's own test.
                let bound = if t <= 0.01 { 1e-14 } else { 1e-12 };
                let mut x = Matrix6::zeros();
                x[(0, 1)] = v;
                x[(0, 2)] = 1.0;
                x[(1, 3)] = 1.0;
                x[(2, 2)] = -(208000.0 + 134550.0) / (m * v);
                x[(2, 3)] = -v - (208000.0 * 1.06 - 134550.0 * 1.85) / (m * v);
                x[(3, 2)] = (134550.0 * 1.85 - 208000.0 * 1.06) / (1081.0 * v);
                x[(3, 3)] = -(208000.0 * 1.06 * 1.06 + 134550.0 * 1.85 * 1.85) / (1081.0 * v);
                x[(2, 4)] = 208000.0 / m;
                x[(3, 4)] = 208000.0 * 1.06 / 1081.0;
                x[(4, 4)] = -1.0 / tau;
                x[(4, 5)] = 1.0 / tau;
                let x = x * t;
                let ours = expm(&x);
                let theirs = DMatrix::from_column_slice(6, 6, x.as_slice()).exp();
                let err = (DMatrix::from_column_slice(6, 6, ours.as_slice()) - &theirs).amax();
                assert!(err < bound * theirs.amax(), "v {v}, t {t}: {err:e}");
            }
        }
    }

    #[test]
    fn zero_gives_the_identity_and_a_scalar_its_exponential() {
        assert_eq!(expm(&Matrix6::<f64>::zeros()), Matrix6::identity());
        // Each of the s squarings doubles the relative rounding error: allow 2^(s+2) ε.
        for a in [-7.5, -0.3, 0.0, 0.2, 3.0] {
            let e = expm(&SMatrix::<f64, 1, 1>::new(a))[(0, 0)];
            let s = (f64::abs(a) / SCALED_NORM).log2().ceil().max(0.0);
            let tol = 2f64.powf(s + 2.0) * f64::EPSILON * a.exp();
            assert!((e - a.exp()).abs() <= tol, "{a}: {e} (tolerance {tol:e})");
        }
    }

    #[test]
    fn non_finite_input_gives_a_non_finite_result() {
        let mut bad = Matrix6::zeros();
        bad[(1, 2)] = f64::NAN;
        assert!(expm(&bad).iter().any(|v| !v.is_finite()));
        bad[(1, 2)] = f64::INFINITY;
        assert!(expm(&bad).iter().any(|v| !v.is_finite()));
    }
}
