//! Eigenvalues with a bounded amount of work.
//!
//! nalgebra's `complex_eigenvalues` and `symmetric_eigenvalues` iterate until the QR iteration
//! converges, with no cap. On some matrices the real-Schur iteration never does: a 9×9 sampled
//! closed loop met in the actuator-aware verification (Monte Carlo seed 2, draw 72 of the
//! `study` example) kept `fmi2ExitInitializationMode` busy for minutes. Every eigenvalue the
//! controller computes goes through these wrappers instead: the iteration is capped at
//! [`MAX_SWEEPS`] per row; when it does not converge the transpose (same spectrum, a different
//! iteration) is tried, and when that does not converge either the caller gets `None` and must
//! treat the matrix as failing its test (a rejected design, never an accepted one).

use nalgebra::{Complex, DMatrix, Dim, Matrix, Schur, Storage, SymmetricEigen};

/// QR sweeps allowed per row of the matrix (a converging iteration needs 2–3 on average).
pub const MAX_SWEEPS: usize = 100;

/// A copy of any nalgebra matrix as a `DMatrix`.
fn dynamic<R: Dim, C: Dim, S: Storage<f64, R, C>>(a: &Matrix<f64, R, C, S>) -> DMatrix<f64> {
    DMatrix::from_iterator(a.nrows(), a.ncols(), a.iter().copied())
}

fn schur_eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let n = a.nrows();
    Schur::try_new(a.clone(), f64::EPSILON, MAX_SWEEPS * n.max(1))
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

/// The eigenvalues of a square matrix, or `None` when the iteration does not converge within
/// the cap (or the matrix holds a non-finite entry).
pub fn eigenvalues<R: Dim, C: Dim, S: Storage<f64, R, C>>(
    a: &Matrix<f64, R, C, S>,
) -> Option<Vec<Complex<f64>>> {
    if !a.is_square() || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let a = dynamic(a);
    schur_eigenvalues(&a).or_else(|| schur_eigenvalues(&a.transpose()))
}

/// Spectral radius max |λ|; +∞ when the eigenvalues cannot be computed.
pub fn spectral_radius<R: Dim, C: Dim, S: Storage<f64, R, C>>(a: &Matrix<f64, R, C, S>) -> f64 {
    eigenvalues(a).map_or(f64::INFINITY, |e| {
        e.iter().map(|z| z.norm()).fold(0.0, f64::max)
    })
}

/// Spectral abscissa max Re λ; +∞ when the eigenvalues cannot be computed.
pub fn max_real_part<R: Dim, C: Dim, S: Storage<f64, R, C>>(a: &Matrix<f64, R, C, S>) -> f64 {
    eigenvalues(a).map_or(f64::INFINITY, |e| {
        e.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
    })
}

/// The eigenvalues of the symmetric part ½(M + Mᵀ), or `None` when the iteration does not
/// converge within the cap (or M holds a non-finite entry).
pub fn symmetric_eigenvalues<R: Dim, C: Dim, S: Storage<f64, R, C>>(
    m: &Matrix<f64, R, C, S>,
) -> Option<Vec<f64>> {
    if !m.is_square() || m.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let m = dynamic(m);
    let s = 0.5 * (&m + m.transpose());
    let n = s.nrows();
    SymmetricEigen::try_new(s, f64::EPSILON, MAX_SWEEPS * n.max(1))
        .map(|e| e.eigenvalues.iter().copied().collect())
}

/// Largest eigenvalue of ½(M + Mᵀ); +∞ when it cannot be computed.
pub fn symmetric_max<R: Dim, C: Dim, S: Storage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> f64 {
    symmetric_eigenvalues(m).map_or(f64::INFINITY, |e| {
        e.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    })
}

/// Smallest eigenvalue of ½(M + Mᵀ); −∞ when it cannot be computed.
pub fn symmetric_min<R: Dim, C: Dim, S: Storage<f64, R, C>>(m: &Matrix<f64, R, C, S>) -> f64 {
    symmetric_eigenvalues(m).map_or(f64::NEG_INFINITY, |e| {
        e.iter().copied().fold(f64::INFINITY, f64::min)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectra_of_known_matrices() {
        // Rotation by 90° scaled by 0.5: eigenvalues ±0.5i.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, -0.5, 0.5, 0.0]);
        assert!((spectral_radius(&a) - 0.5).abs() < 1e-14);
        assert!(max_real_part(&a).abs() < 1e-14);
        let t = DMatrix::from_row_slice(3, 3, &[-1.0, 4.0, 2.0, 0.0, -2.0, 7.0, 0.0, 0.0, 0.25]);
        assert!((max_real_part(&t) - 0.25).abs() < 1e-14);
        assert!((spectral_radius(&t) - 2.0).abs() < 1e-14);
        let s = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]);
        assert!((symmetric_max(&s) - 3.0).abs() < 1e-14);
        assert!((symmetric_min(&s) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn non_finite_or_non_square_input_is_refused_not_looped_on() {
        let a = DMatrix::from_row_slice(2, 2, &[f64::NAN, 0.0, 0.0, 1.0]);
        assert!(eigenvalues(&a).is_none());
        assert_eq!(spectral_radius(&a), f64::INFINITY);
        assert_eq!(max_real_part(&a), f64::INFINITY);
        assert_eq!(symmetric_min(&a), f64::NEG_INFINITY);
        assert!(eigenvalues(&DMatrix::zeros(2, 3)).is_none());
    }
}
