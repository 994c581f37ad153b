//! One PSD block inside the solver: its (scaled) data in support form (`support.rs`), its
//! iterate (S, Z), its Nesterov–Todd scaling, its part of the Schur complement and its step
//! length.
//!
//! ## Scaling
//! With S = L Lᵀ and Lᵀ Z L = V Ω Vᵀ, λ = √Ω, R = L V Λ^{−½}: R⁻¹ S R⁻ᵀ = Rᵀ Z R = Λ, and
//! W = R Rᵀ is the NT scaling point (W Z W = S). G = W⁻¹ = R⁻ᵀ R⁻¹ defines the Schur
//! complement M_ij = Σ_k ⟨F_ki, G_k F_kj G_k⟩.

use crate::dense::{self, by_size, size};
use crate::eig::EigWork;
use crate::support::{Term, gfg_k, inner_k};

/// A PSD block: data, iterate, scaling and work space (all allocated once).
#[derive(Debug, Clone)]
pub(crate) struct Block {
    /// Size n.
    pub n: usize,
    /// F₀ (dense, scaled).
    pub f0: Vec<f64>,
    /// F₀ in support form (for G F₀ G in the Schur pass).
    pub f0_term: Term,
    /// The coefficient matrices F_i of the variables that appear (increasing variable index).
    pub terms: Vec<Term>,
    /// Primal slack S.
    pub s: Vec<f64>,
    /// Dual Z.
    pub z: Vec<f64>,
    /// NT eigenvalues λ (scaled S and Z are diag(λ)).
    pub lam: Vec<f64>,
    /// λ^{−½} (entries).
    pub lam_isqrt: Vec<f64>,
    /// R (W = R Rᵀ).
    pub r: Vec<f64>,
    /// R⁻¹.
    pub rinv: Vec<f64>,
    /// R⁻ᵀ.
    pub rinv_t: Vec<f64>,
    /// G = W⁻¹ = R⁻ᵀ R⁻¹.
    pub g: Vec<f64>,
    /// G F₀ G.
    pub gf0g: Vec<f64>,
    /// Residual r_z = S − F̂(x) − F₀ τ.
    pub rz: Vec<f64>,
    /// G r_z G.
    pub grzg: Vec<f64>,
    /// X = λ \ d_s of the current right-hand side.
    pub xc: Vec<f64>,
    /// Y = R⁻ᵀ X R⁻¹.
    pub yc: Vec<f64>,
    /// Scaled step directions R⁻¹ΔS R⁻ᵀ and Rᵀ ΔZ R of the current solve.
    pub ds: Vec<f64>,
    /// See `ds`.
    pub dz: Vec<f64>,
    /// Scaled directions of the affine (predictor) step.
    pub ds_aff: Vec<f64>,
    /// See `ds_aff`.
    pub dz_aff: Vec<f64>,
    /// Unscaled ΔS (= −V of the solve).
    pub d_s: Vec<f64>,
    /// Scratch.
    pub t1: Vec<f64>,
    /// Scratch.
    pub t2: Vec<f64>,
    /// Scratch.
    pub t3: Vec<f64>,
    /// Scratch vector.
    pub w: Vec<f64>,
    /// Previous iterate (S, Z) for a step back.
    pub s_prev: Vec<f64>,
    /// See `s_prev`.
    pub z_prev: Vec<f64>,
}

impl Block {
    /// A block of size n with dense scaled F₀ and terms (var, dense F).
    pub fn new(n: usize, f0: Vec<f64>, terms: Vec<(usize, Vec<f64>)>) -> Self {
        let sq = || vec![0.0; n * n];
        let mut f0_term = Term::new(usize::MAX, n, &f0);
        f0_term.need = (0..n).collect();
        let mut terms: Vec<Term> = terms
            .into_iter()
            .map(|(v, f)| Term::new(v, n, &f))
            .filter(|t| t.r() > 0)
            .collect();
        let mut seen = vec![false; n];
        for t in &mut terms {
            for &p in &t.rows {
                seen[p] = true;
            }
            t.need = (0..n).filter(|&p| seen[p]).collect();
        }
        Self {
            n,
            f0,
            f0_term,
            terms,
            s: sq(),
            z: sq(),
            lam: vec![0.0; n],
            lam_isqrt: vec![0.0; n],
            r: sq(),
            rinv: sq(),
            rinv_t: sq(),
            g: sq(),
            gf0g: sq(),
            rz: sq(),
            grzg: sq(),
            xc: sq(),
            yc: sq(),
            ds: sq(),
            dz: sq(),
            ds_aff: sq(),
            dz_aff: sq(),
            d_s: sq(),
            t1: sq(),
            t2: sq(),
            t3: sq(),
            w: vec![0.0; n],
            s_prev: sq(),
            z_prev: sq(),
        }
    }

    /// NT scaling of the current (S, Z); `false` if S or Z is not positive definite.
    ///
    /// Every product is written as A·B or A·Bᵀ (column updates, no dot products), with the
    /// transposes copied once.
    pub fn nt_scaling(&mut self, eig: &mut EigWork) -> bool {
        let n = self.n;
        let l = &mut self.t1;
        l.copy_from_slice(&self.s);
        if !dense::cholesky(n, l) {
            return false;
        }
        // T = Lᵀ Z L (into t3; rinv is scratch here), eigenvectors V into g (temporarily).
        dense::transpose(n, l, &mut self.t2);
        dense::congruence(n, &self.t2, &self.z, &mut self.t3, &mut self.rinv);
        if !eig.decompose(n, &self.t3, &mut self.lam, Some(&mut self.g)) {
            return false;
        }
        let v = &self.g;
        for (w, wi) in self.lam.iter_mut().zip(self.lam_isqrt.iter_mut()) {
            if !(*w > 0.0 && w.is_finite()) {
                return false;
            }
            *w = w.sqrt();
            *wi = 1.0 / w.sqrt();
        }
        // R = L V Λ^{-1/2}.
        dense::mul(n, l, v, &mut self.r);
        for j in 0..n {
            let f = self.lam_isqrt[j];
            self.r[j * n..(j + 1) * n].iter_mut().for_each(|x| *x *= f);
        }
        // R⁻¹ = Λ^{1/2} Vᵀ L⁻¹ and its transpose.
        dense::lower_inverse(n, l, &mut self.t2);
        dense::transpose(n, v, &mut self.t3);
        dense::mul(n, &self.t3, &self.t2, &mut self.rinv);
        for j in 0..n {
            for i in 0..n {
                self.rinv[i + j * n] *= self.lam[i] * self.lam_isqrt[i];
            }
        }
        dense::transpose(n, &self.rinv, &mut self.rinv_t);
        // G = R⁻ᵀ R⁻¹.
        dense::mul(n, &self.rinv_t, &self.rinv, &mut self.g);
        dense::symmetrise(n, &mut self.g);
        true
    }

    /// The unit scaling (G = I, R = I, λ = 1), used for the initial point.
    pub fn unit_scaling(&mut self) {
        let n = self.n;
        for m in [&mut self.g, &mut self.r, &mut self.rinv, &mut self.rinv_t] {
            m.fill(0.0);
            for i in 0..n {
                m[i + i * n] = 1.0;
            }
        }
        self.lam.fill(1.0);
        self.lam_isqrt.fill(1.0);
    }

    /// Adds this block's part of the Schur complement to the upper triangle of `m` (m × m,
    /// column-major), of h = 𝓕*(G F₀ G) and of φ = ⟨F₀, G F₀ G⟩; stores G F₀ G.
    pub fn schur(&mut self, m: &mut [f64], dim: usize, h: &mut [f64], phi: &mut f64) {
        by_size!(self.n, schur_k(self, m, dim, h, phi))
    }

    /// min(cap, largest α with Λ + α D ⪰ 0) for the scaled direction `d`.
    ///
    /// Λ + αD ⪰ 0 ⟺ I + αB ⪰ 0 with B = Λ^{−½} D Λ^{−½}. A Cholesky factorisation of
    /// B + I/cap first tests whether this block limits the step below `cap` at all (most do not);
    /// only then is λ_min(B) computed.
    pub fn max_step(&mut self, d_scaled: &[f64], eig: &mut EigWork, cap: f64) -> f64 {
        let n = self.n;
        for j in 0..n {
            let fj = self.lam_isqrt[j];
            for i in 0..n {
                self.t1[i + j * n] = d_scaled[i + j * n] * (self.lam_isqrt[i] * fj);
            }
        }
        if cap.is_finite() {
            self.t2.copy_from_slice(&self.t1);
            for i in 0..n {
                self.t2[i + i * n] += 1.0 / cap;
            }
            if dense::cholesky(n, &mut self.t2) {
                return cap;
            }
        }
        let m = eig.min_eigenvalue(n, &self.t1, &mut self.w);
        if m.is_nan() {
            0.0
        } else if m >= 0.0 {
            cap
        } else {
            cap.min(-1.0 / m)
        }
    }
}

#[inline(always)]
fn schur_k<const N: usize>(b: &mut Block, m: &mut [f64], dim: usize, h: &mut [f64], phi: &mut f64) {
    let n = size::<N>(b.n);
    let nt = b.terms.len();
    for j in 0..nt {
        let tj = &b.terms[j];
        gfg_k::<N>(n, &b.g, tj, &mut b.t2, &mut b.t3);
        let vj = tj.var;
        for ti in &b.terms[..=j] {
            m[ti.var + vj * dim] += inner_k::<N>(ti, n, &b.t3);
        }
    }
    gfg_k::<N>(n, &b.g, &b.f0_term, &mut b.t2, &mut b.gf0g);
    for ti in &b.terms {
        h[ti.var] += inner_k::<N>(ti, n, &b.gf0g);
    }
    *phi += inner_k::<N>(&b.f0_term, n, &b.gf0g);
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn nt_scaling_maps_s_and_z_to_the_same_diagonal() {
        let n = 4;
        let s = DMatrix::from_fn(n, n, |i, j| if i == j { 2.0 + i as f64 } else { 0.3 });
        let z = DMatrix::from_fn(n, n, |i, j| {
            if i == j {
                1.0
            } else {
                -0.1 * (i + j) as f64 / 6.0
            }
        });
        let mut b = Block::new(n, vec![0.0; n * n], vec![]);
        b.s.copy_from_slice(s.as_slice());
        b.z.copy_from_slice(z.as_slice());
        assert!(b.nt_scaling(&mut EigWork::new(n)));
        let r = DMatrix::from_column_slice(n, n, &b.r);
        let ri = DMatrix::from_column_slice(n, n, &b.rinv);
        let lam = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&b.lam));
        assert!((&ri * &s * ri.transpose() - &lam).amax() < 1e-13);
        assert!((r.transpose() * &z * &r - &lam).amax() < 1e-13);
        let w = &r * r.transpose();
        assert!((&w * &z * &w - &s).amax() < 1e-12);
    }
}
