//! Helpers shared by the test files: both backends on one problem, a posteriori checks of
//! solutions and certificates, a seeded random generator.
#![allow(dead_code)]

pub mod pathfmu;
pub mod random;

use nalgebra::DMatrix;
use sdp::{Backend, Problem, Settings, Solution, Status};

/// |x − reference| ≤ tol·max(1, |reference|).
pub fn assert_close(what: &str, x: f64, reference: f64, tol: f64) {
    assert!(
        (x - reference).abs() <= tol * reference.abs().max(1.0),
        "{what} = {x:.12e}, expected {reference:.12e} (tol {tol:e})"
    );
}

/// Smallest eigenvalue of a symmetric matrix.
pub fn min_eig(m: &DMatrix<f64>) -> f64 {
    m.clone()
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
}

/// Solves with both backends; returns (native, clarabel).
pub fn both(p: &Problem, s: &Settings) -> (Solution, Solution) {
    let n = Backend::Native.solve(p, s).expect("native setup");
    let c = Backend::Clarabel.solve(p, s).expect("clarabel setup");
    (n, c)
}

/// Every block satisfies λ_min(F_k(x)) ≥ −tol·max(1, ‖F_k(x)‖).
pub fn assert_feasible(p: &Problem, x: &[f64], tol: f64) {
    for (k, b) in p.blocks.iter().enumerate() {
        let f = b.eval(x);
        let l = min_eig(&f);
        assert!(
            l >= -tol * f.amax().max(1.0),
            "block {k}: λ_min(F(x)) = {l:e}"
        );
    }
}

/// An independent optimality check of (x, Z): F(x) ⪰ 0 and Z ⪰ 0 (to `tol` relative),
/// |Σ⟨F_ki, Z_k⟩ − c_i| ≤ tol·max(1, ‖c‖∞) and complementarity Σ⟨F_k(x), Z_k⟩ ≤
/// tol·max(1, |cᵀx|) (that is the duality gap cᵀx + Σ⟨F_k0, Z_k⟩ of a dual-feasible Z).
pub fn assert_optimal(p: &Problem, sol: &Solution, tol: f64) {
    assert_feasible(p, &sol.x, tol);
    let mut fz = vec![0.0; p.n_vars];
    let mut gap = 0.0;
    for (k, (b, z)) in p.blocks.iter().zip(&sol.z).enumerate() {
        let l = min_eig(z);
        assert!(l >= -tol * z.amax().max(1.0), "block {k}: λ_min(Z) = {l:e}");
        gap += b.eval(&sol.x).dot(z);
        for (i, f) in &b.terms {
            fz[*i] += f.dot(z);
        }
    }
    let cmax = p.cost.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let res = fz
        .iter()
        .zip(&p.cost)
        .fold(0.0f64, |a, (f, c)| a.max((f - c).abs()));
    assert!(res <= tol * cmax, "dual residual {res:e}");
    let obj = p.objective(&sol.x).abs().max(1.0);
    assert!(
        gap.abs() <= tol * obj,
        "complementarity Σ⟨F(x), Z⟩ = {gap:e}"
    );
}

/// Z is a certificate of primal infeasibility: Z_k ⪰ 0, Σ⟨F_ki, Z_k⟩ ≈ 0, Σ⟨F_k0, Z_k⟩ = −1.
pub fn assert_primal_certificate(p: &Problem, sol: &Solution, tol: f64) {
    assert!(sol.status.is_primal_infeasible(), "{}", sol.status);
    let mut fz = vec![0.0; p.n_vars];
    let mut bz = 0.0;
    for (b, z) in p.blocks.iter().zip(&sol.z) {
        let zmax = z.amax().max(1.0);
        assert!(min_eig(z) >= -tol * zmax, "Z not PSD: {}", min_eig(z));
        bz += b.constant.dot(z);
        for (i, f) in &b.terms {
            fz[*i] += f.dot(z);
        }
    }
    assert_close("Σ⟨F_k0, Z_k⟩", bz, -1.0, 1e-9);
    let worst = fz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(worst <= tol, "‖𝓕*(Z)‖∞ = {worst:e}");
}

/// x is a direction of unboundedness: Σ x_i F_ki ⪰ 0 and cᵀx = −1.
pub fn assert_dual_certificate(p: &Problem, sol: &Solution, tol: f64) {
    assert!(sol.status.is_dual_infeasible(), "{}", sol.status);
    assert_close("cᵀd", p.objective(&sol.x), -1.0, 1e-9);
    for (k, b) in p.blocks.iter().enumerate() {
        let mut f = DMatrix::zeros(b.dim(), b.dim());
        for (i, fi) in &b.terms {
            f += fi * sol.x[*i];
        }
        let l = min_eig(&f);
        assert!(
            l >= -tol * f.amax().max(1.0),
            "block {k}: λ_min(𝓕(d)) = {l:e}"
        );
    }
}

/// The status is `Solved` for both backends, the objectives match `reference` and (x, Z) passes
/// [`assert_optimal`].
pub fn assert_solved_both(
    p: &Problem,
    s: &Settings,
    reference: f64,
    tol: f64,
) -> (Solution, Solution) {
    let (n, c) = both(p, s);
    for (name, sol) in [("native", &n), ("clarabel", &c)] {
        assert_eq!(sol.status, Status::Solved, "{name}");
        assert_close(
            &format!("{name} objective"),
            sol.primal_objective,
            reference,
            tol,
        );
        assert_optimal(p, sol, 1e-7);
    }
    (n, c)
}

/// SplitMix64: a small seeded generator (deterministic tests).
pub struct Rng(pub u64);

impl Rng {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform integer in [0, n).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Random symmetric n × n with standard normal entries.
    pub fn symmetric(&mut self, n: usize) -> DMatrix<f64> {
        let a = DMatrix::from_fn(n, n, |_, _| self.normal());
        (&a + a.transpose()) * 0.5
    }

    /// Random positive definite n × n with eigenvalues in [lo, hi].
    pub fn spd(&mut self, n: usize, lo: f64, hi: f64) -> DMatrix<f64> {
        let q = DMatrix::from_fn(n, n, |_, _| self.normal()).qr().q();
        let d = DMatrix::from_diagonal(&nalgebra::DVector::from_fn(n, |_, _| self.range(lo, hi)));
        let m = &q * d * q.transpose();
        (&m + m.transpose()) * 0.5
    }
}
