//! The dense Schur complement M (m × m, m = number of variables): Cholesky with dynamic
//! regularisation of tiny pivots and iterative refinement against the unregularised M.
//!
//! M = Σ_k 𝓕_k* H_k⁻¹ 𝓕_k is positive definite when the coefficient matrices are linearly
//! independent, but near the optimum it is badly conditioned (its eigenvalues spread like 1/μ);
//! a pivot that cancellation makes tiny or negative (below ε·M_jj) is raised to ε·M_jj and the
//! refinement removes the perturbation from the solution as far as the conditioning allows.

use crate::dense;

/// Storage and factor of M, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Schur {
    /// m.
    pub dim: usize,
    /// M, column-major; blocks add to the upper triangle, `factor` mirrors it.
    pub mat: Vec<f64>,
    fac: Vec<f64>,
    res: Vec<f64>,
    corr: Vec<f64>,
    /// Pivots raised in the last factorisation.
    pub regularised: usize,
}

impl Schur {
    /// An m × m Schur complement.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            mat: vec![0.0; dim * dim],
            fac: vec![0.0; dim * dim],
            res: vec![0.0; dim],
            corr: vec![0.0; dim],
            regularised: 0,
        }
    }

    /// Zeroes M before the blocks add their parts.
    pub fn clear(&mut self) {
        self.mat.fill(0.0);
    }

    /// Mirrors the upper triangle and factors M = L Lᵀ (pivots below eps·M_jj raised).
    /// `false` if M has a non-finite entry or no positive diagonal.
    pub fn factor(&mut self, eps: f64) -> bool {
        let m = self.dim;
        for j in 0..m {
            for i in 0..j {
                self.mat[j + i * m] = self.mat[i + j * m];
            }
        }
        if self.mat.iter().any(|v| !v.is_finite()) {
            return false;
        }
        let max_diag = (0..m).map(|i| self.mat[i + i * m]).fold(0.0f64, f64::max);
        if max_diag <= 0.0 {
            return false;
        }
        let floor = eps * max_diag;
        self.fac.copy_from_slice(&self.mat);
        self.regularised = 0;
        let a = &mut self.fac;
        for j in 0..m {
            let mut d = a[j + j * m];
            for k in 0..j {
                let l = a[j + k * m];
                d -= l * l;
            }
            // Cancellation is measured against the pivot's own diagonal entry: the diagonal of M
            // spans many orders of magnitude (variables of very different size), so a global
            // threshold would regularise accurate pivots of small variables.
            let mjj = self.mat[j + j * m];
            let local = if mjj > 0.0 { eps * mjj } else { floor };
            if d < local {
                d = local;
                self.regularised += 1;
            }
            let d = d.sqrt();
            a[j + j * m] = d;
            for i in j + 1..m {
                let mut v = a[i + j * m];
                for k in 0..j {
                    v -= a[i + k * m] * a[j + k * m];
                }
                a[i + j * m] = v / d;
            }
        }
        true
    }

    /// x = M⁻¹ b with up to `refine` refinement steps.
    pub fn solve(&mut self, b: &[f64], x: &mut [f64], refine: u32) {
        let m = self.dim;
        x.copy_from_slice(b);
        substitute(m, &self.fac, x);
        let bnorm = dense::amax(b).max(f64::MIN_POSITIVE);
        let mut last = f64::INFINITY;
        for _ in 0..refine {
            for ((r, bi), row) in self.res.iter_mut().zip(b).zip(self.mat.chunks_exact(m)) {
                *r = bi - dense::dot(row, x);
            }
            let r = dense::amax(&self.res);
            if r <= 1e-15 * bnorm || r >= 0.5 * last {
                break;
            }
            last = r;
            self.corr.copy_from_slice(&self.res);
            substitute(m, &self.fac, &mut self.corr);
            for (xi, ci) in x.iter_mut().zip(&self.corr) {
                *xi += ci;
            }
        }
    }
}

/// b ← (L Lᵀ)⁻¹ b for the lower-triangular factor L (m × m, column-major).
fn substitute(m: usize, l: &[f64], b: &mut [f64]) {
    for i in 0..m {
        let mut v = b[i];
        for k in 0..i {
            v -= l[i + k * m] * b[k];
        }
        b[i] = v / l[i + i * m];
    }
    for i in (0..m).rev() {
        let mut v = b[i];
        for k in i + 1..m {
            v -= l[k + i * m] * b[k];
        }
        b[i] = v / l[i + i * m];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_an_spd_system_and_a_singular_one_in_the_least_squares_sense() {
        // M = [4 2; 2 3], b = [2, 1] → x = [0.5, 0].
        let mut s = Schur::new(2);
        s.mat.copy_from_slice(&[4.0, 0.0, 2.0, 3.0]);
        assert!(s.factor(1e-13));
        let mut x = [0.0; 2];
        s.solve(&[2.0, 1.0], &mut x, 3);
        assert!((x[0] - 0.5).abs() < 1e-15 && x[1].abs() < 1e-15);
        assert_eq!(s.regularised, 0);
        // Rank one: the tiny pivot is raised, the solve stays finite.
        let mut s = Schur::new(2);
        s.mat.copy_from_slice(&[1.0, 0.0, 1.0, 1.0]);
        assert!(s.factor(1e-13));
        assert_eq!(s.regularised, 1);
        s.solve(&[1.0, 1.0], &mut x, 3);
        assert!(x.iter().all(|v| v.is_finite()));
        assert!((x[0] + x[1] - 1.0).abs() < 1e-9);
    }
}
