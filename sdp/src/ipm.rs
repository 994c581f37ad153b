//! The native interior-point method: homogeneous self-dual embedding, NT scaling, Mehrotra
//! predictor–corrector, dense Schur complement (algorithm: crate docs).
//!
//! In the scaled problem (see `equilibrate.rs`) with A = −𝓕 and b = F₀, the embedding is
//! Aᵀz + cτ = 0, Ax + s − bτ = 0, cᵀx + bᵀz + κ = 0, (s, z) ∈ K × K, τ, κ ≥ 0, and each
//! Newton step solves M Δx = … twice (two right-hand sides share one factorisation) — see
//! `Solver::direction`. [`Solver::new`] allocates everything; [`Solver::solve`] allocates
//! nothing.

use crate::block::Block;
use crate::dense;
use crate::eig::EigWork;
use crate::equilibrate::{Scaling, equilibrate};
use crate::info::{Info, Raw};
use crate::problem::{Problem, SdpError};
use crate::schur::Schur;
use crate::settings::Settings;
use crate::solution::{Solution, Status};
use crate::support::{adjoint, apply};

/// The native solver for one problem: set up once, then [`Solver::solve`].
#[derive(Debug, Clone)]
pub struct Solver {
    pub(crate) settings: Settings,
    pub(crate) blocks: Vec<Block>,
    pub(crate) c: Vec<f64>,
    pub(crate) scaling: Scaling,
    pub(crate) nu: f64,
    pub(crate) norm_f0: f64,
    pub(crate) norm_c: f64,
    pub(crate) x: Vec<f64>,
    pub(crate) tau: f64,
    pub(crate) kappa: f64,
    pub(crate) x_prev: Vec<f64>,
    pub(crate) tau_prev: f64,
    pub(crate) kappa_prev: f64,
    pub(crate) have_prev: bool,
    pub(crate) schur: Schur,
    rx: Vec<f64>,
    pub(crate) fz: Vec<f64>,
    h: Vec<f64>,
    phi: f64,
    a: Vec<f64>,
    psi: f64,
    r_tau: f64,
    dx1: Vec<f64>,
    dx2: Vec<f64>,
    pub(crate) dx: Vec<f64>,
    rhs: Vec<f64>,
    dtau: f64,
    dkappa: f64,
    cdx2: f64,
    bdz2: f64,
    pub(crate) eig: EigWork,
    pub(crate) solution: Solution,
    pub(crate) info: Info,
}

/// Per-solve scalars of the Newton system.
struct Rhs {
    /// The first solve of an iteration (computes the parts shared with the second).
    first: bool,
    /// Residual weight η (1 predictor, 1 − σ corrector).
    eta: f64,
    /// d_κ.
    d_kappa: f64,
}

impl Solver {
    /// Validates `problem` and `settings`, equilibrates and allocates all work space.
    pub fn new(problem: &Problem, settings: &Settings) -> Result<Self, SdpError> {
        problem.validate()?;
        settings.validate()?;
        let scaling = equilibrate(problem, settings);
        let m = problem.n_vars;
        let blocks: Vec<Block> = problem
            .blocks
            .iter()
            .zip(&scaling.e)
            .map(|(b, &e)| {
                let n = b.dim();
                let sym = |f: &nalgebra::DMatrix<f64>, s: f64| {
                    let mut v: Vec<f64> = f.iter().map(|x| x * s).collect();
                    dense::symmetrise(n, &mut v);
                    v
                };
                let terms = b
                    .terms
                    .iter()
                    .map(|(i, f)| (*i, sym(f, e * scaling.d[*i])))
                    .collect();
                Block::new(n, sym(&b.constant, e), terms)
            })
            .collect();
        let cap = blocks.iter().map(|b| b.n).max().unwrap_or(1);
        let c = problem
            .cost
            .iter()
            .zip(&scaling.d)
            .map(|(c, d)| scaling.sigma * c * d)
            .collect();
        let norm_f0 = problem
            .blocks
            .iter()
            .fold(0.0f64, |a, b| a.max(b.constant.amax()));
        let norm_c = dense::amax(&problem.cost);
        let dims: Vec<usize> = blocks.iter().map(|b| b.n).collect();
        let v = || vec![0.0; m];
        Ok(Self {
            settings: settings.clone(),
            nu: problem.cone_degree() as f64,
            blocks,
            c,
            scaling,
            norm_f0,
            norm_c,
            x: v(),
            tau: 1.0,
            kappa: 1.0,
            x_prev: v(),
            tau_prev: 1.0,
            kappa_prev: 1.0,
            have_prev: false,
            schur: Schur::new(m),
            rx: v(),
            fz: v(),
            h: v(),
            phi: 0.0,
            a: v(),
            psi: 0.0,
            r_tau: 0.0,
            dx1: v(),
            dx2: v(),
            dx: v(),
            rhs: v(),
            dtau: 0.0,
            dkappa: 0.0,
            cdx2: 0.0,
            bdz2: 0.0,
            eig: EigWork::new(cap),
            solution: Solution::empty(m, &dims),
            info: Info::default(),
        })
    }

    /// Runs the interior-point method from the standard initial point and returns the
    /// solution (also kept in the solver). Allocation-free; deterministic.
    pub fn solve(&mut self) -> &Solution {
        let status = self.run();
        self.finish(status);
        &self.solution
    }

    fn run(&mut self) -> Status {
        if !self.initial_point() {
            return Status::NumericalError;
        }
        self.have_prev = false;
        let mut iter = 0u32;
        loop {
            let info = self.residuals();
            self.solution.iterations = iter;
            if !info.is_finite() {
                return self.fall_back(Status::NumericalError);
            }
            if let Some(st) = info.status(&self.settings, false) {
                return st;
            }
            if iter >= self.settings.max_iter {
                return self.stop(Status::MaxIterations, &info);
            }
            iter += 1;
            let mu = self.complementarity() / (self.nu + 1.0);
            if !self.blocks.iter_mut().all(|b| b.nt_scaling(&mut self.eig)) {
                return self.fall_back(Status::NumericalError);
            }
            if !self.assemble() {
                return self.fall_back(Status::NumericalError);
            }
            // Predictor: d_s = λ∘λ (X = Λ, Y = Z), d_κ = τκ.
            for b in &mut self.blocks {
                let n = b.n;
                b.xc.fill(0.0);
                for i in 0..n {
                    b.xc[i + i * n] = b.lam[i];
                }
                b.yc.copy_from_slice(&b.z);
            }
            let aff = Rhs {
                first: true,
                eta: 1.0,
                d_kappa: self.tau * self.kappa,
            };
            self.direction(&aff);
            let alpha_aff = self.max_step(1.0);
            let sigma = (1.0 - alpha_aff).powi(3);
            let (dtau_a, dkappa_a) = (self.dtau, self.dkappa);
            // Corrector: d_s = λ∘λ + Δs̃_a∘Δz̃_a − σμe.
            for b in &mut self.blocks {
                let n = b.n;
                std::mem::swap(&mut b.ds, &mut b.ds_aff);
                std::mem::swap(&mut b.dz, &mut b.dz_aff);
                dense::jordan(n, &b.ds_aff, &b.dz_aff, &mut b.t1, &mut b.t2);
                for j in 0..n {
                    for i in 0..n {
                        let mut d = b.t1[i + j * n];
                        if i == j {
                            d += b.lam[i] * b.lam[i] - sigma * mu;
                        }
                        b.xc[i + j * n] = 2.0 * d / (b.lam[i] + b.lam[j]);
                    }
                }
                dense::congruence(n, &b.rinv_t, &b.xc, &mut b.yc, &mut b.t2);
            }
            let cor = Rhs {
                first: false,
                eta: 1.0 - sigma,
                d_kappa: self.tau * self.kappa + dtau_a * dkappa_a - sigma * mu,
            };
            self.direction(&cor);
            // Step-length parameter 0.9 + 0.09·α_aff (as in SDPT3), at most max_step_fraction:
            // a short affine step means the iterate is near the boundary, so stay further
            // inside (measured: 193 instead of 206 iterations in total over the four pathfmu
            // problems and the eight random problems of the bench and tests, README).
            let frac = (0.9 + 0.09 * alpha_aff).min(self.settings.max_step_fraction);
            let alpha = frac * self.max_step(1.0 / frac);
            if alpha < self.settings.min_terminate_step_length {
                return self.stop(Status::InsufficientProgress, &info);
            }
            self.save_iterate();
            self.take_step(alpha);
        }
    }

    /// Σ⟨S, Z⟩ + τκ.
    fn complementarity(&self) -> f64 {
        let sz: f64 = self.blocks.iter().map(|b| dense::dot(&b.s, &b.z)).sum();
        sz + self.tau * self.kappa
    }

    /// The initial point: x̂ = least-squares fit of F̂(x) ≈ −F₀, Z = minimum-norm solution of
    /// 𝓕*(Z) = c, both shifted into the cone interior (λ_min ≥ 1); τ = κ = 1.
    fn initial_point(&mut self) -> bool {
        for b in &mut self.blocks {
            b.unit_scaling();
        }
        if !self.assemble() {
            return false;
        }
        for (r, h) in self.rhs.iter_mut().zip(&self.h) {
            *r = -h;
        }
        let refine = self.settings.iterative_refinement_max_iter;
        self.schur.solve(&self.rhs, &mut self.x, refine);
        self.schur.solve(&self.c, &mut self.dx, refine);
        for b in &mut self.blocks {
            let n = b.n;
            b.s.copy_from_slice(&b.f0);
            apply(&b.terms, n, &self.x, 1.0, &mut b.s);
            b.z.fill(0.0);
            apply(&b.terms, n, &self.dx, 1.0, &mut b.z);
        }
        for b in &mut self.blocks {
            let n = b.n;
            for which in 0..2 {
                let m = if which == 0 { &mut b.s } else { &mut b.z };
                let lmin = self.eig.min_eigenvalue(n, m, &mut b.w);
                if !lmin.is_finite() {
                    return false;
                }
                if lmin < 1.0 {
                    for i in 0..n {
                        m[i + i * n] += 1.0 - lmin;
                    }
                }
            }
        }
        self.tau = 1.0;
        self.kappa = 1.0;
        true
    }

    /// Schur complement, h = 𝓕*(G F₀ G) and φ = ⟨F₀, G F₀ G⟩ for the current scaling; factor.
    fn assemble(&mut self) -> bool {
        self.schur.clear();
        self.h.fill(0.0);
        self.phi = 0.0;
        let dim = self.schur.dim;
        for b in &mut self.blocks {
            b.schur(&mut self.schur.mat, dim, &mut self.h, &mut self.phi);
        }
        self.schur.factor(self.settings.dynamic_regularization_eps)
    }

    /// Residuals r_x, r_z, r_τ of the current iterate and its [`Info`].
    pub(crate) fn residuals(&mut self) -> Info {
        let sc = &self.scaling;
        self.fz.fill(0.0);
        let mut raw = Raw {
            tau: self.tau,
            kappa: self.kappa,
            ..Raw::default()
        };
        let mut dot_bz = 0.0;
        for (b, &e) in self.blocks.iter_mut().zip(&sc.e) {
            adjoint(&b.terms, b.n, &b.z, 1.0, &mut self.fz);
            dot_bz += dense::dot(&b.f0, &b.z);
            b.t1.fill(0.0);
            apply(&b.terms, b.n, &self.x, 1.0, &mut b.t1);
            let mut n_rz = 0.0f64;
            let mut n_sfx = 0.0f64;
            for ((rz, (s, fx)), f0) in b.rz.iter_mut().zip(b.s.iter().zip(&b.t1)).zip(&b.f0) {
                let sfx = s - fx;
                *rz = sfx - f0 * self.tau;
                n_rz = n_rz.max(rz.abs());
                n_sfx = n_sfx.max(sfx.abs());
            }
            raw.norm_rz = raw.norm_rz.max(n_rz / e);
            raw.norm_s_minus_fx = raw.norm_s_minus_fx.max(n_sfx / e);
            raw.norm_s = raw.norm_s.max(dense::amax(&b.s) / e);
            raw.norm_z = raw.norm_z.max(dense::amax(&b.z) * e / sc.sigma);
        }
        let mut dot_cx = 0.0;
        for i in 0..self.x.len() {
            self.rx[i] = self.c[i] * self.tau - self.fz[i];
            dot_cx += self.c[i] * self.x[i];
            let u = 1.0 / (sc.d[i] * sc.sigma);
            raw.norm_rx = raw.norm_rx.max(self.rx[i].abs() * u);
            raw.norm_fz = raw.norm_fz.max(self.fz[i].abs() * u);
            raw.norm_x = raw.norm_x.max((self.x[i] * sc.d[i]).abs());
        }
        self.r_tau = dot_cx + dot_bz + self.kappa;
        raw.dot_cx = dot_cx / sc.sigma;
        raw.dot_bz = dot_bz / sc.sigma;
        self.info = Info::new(&raw, self.norm_f0, self.norm_c);
        self.info
    }

    /// The Newton direction for the current right-hand side (X, Y in the blocks).
    fn direction(&mut self, rhs: &Rhs) {
        let refine = self.settings.iterative_refinement_max_iter;
        if rhs.first {
            // First solve of the iteration: the parts shared by predictor and corrector.
            self.a.fill(0.0);
            self.psi = 0.0;
            for b in &mut self.blocks {
                dense::congruence(b.n, &b.g, &b.rz, &mut b.grzg, &mut b.t2);
                adjoint(&b.terms, b.n, &b.grzg, 1.0, &mut self.a);
                self.psi += dense::dot(&b.gf0g, &b.rz);
            }
            for i in 0..self.rhs.len() {
                self.rhs[i] = -self.h[i] - self.c[i];
            }
            self.schur.solve(&self.rhs, &mut self.dx2, refine);
            self.cdx2 = dense::dot(&self.c, &self.dx2);
            self.bdz2 = -dense::dot(&self.h, &self.dx2) - self.phi;
        }
        let eta = rhs.eta;
        for i in 0..self.rhs.len() {
            self.rhs[i] = -eta * self.rx[i] + eta * self.a[i];
        }
        let mut f0y = 0.0;
        for b in &self.blocks {
            adjoint(&b.terms, b.n, &b.yc, -1.0, &mut self.rhs);
            f0y += dense::dot(&b.f0, &b.yc);
        }
        self.schur.solve(&self.rhs, &mut self.dx1, refine);
        let bdz1 = eta * self.psi - f0y - dense::dot(&self.h, &self.dx1);
        let num =
            -rhs.d_kappa / self.tau + eta * self.r_tau + dense::dot(&self.c, &self.dx1) + bdz1;
        let den = self.kappa / self.tau - self.cdx2 - self.bdz2;
        self.dtau = num / den;
        for i in 0..self.dx.len() {
            self.dx[i] = self.dx1[i] + self.dtau * self.dx2[i];
        }
        self.dkappa = -(rhs.d_kappa + self.kappa * self.dtau) / self.tau;
        for b in &mut self.blocks {
            let n = b.n;
            // V' = η r_z − 𝓕Δx − F₀Δτ = −ΔS.
            for ((v, rz), f0) in b.d_s.iter_mut().zip(&b.rz).zip(&b.f0) {
                *v = eta * rz - f0 * self.dtau;
            }
            apply(&b.terms, n, &self.dx, -1.0, &mut b.d_s);
            dense::congruence(n, &b.rinv, &b.d_s, &mut b.dz, &mut b.t2);
            for i in 0..n * n {
                b.dz[i] -= b.xc[i];
                b.ds[i] = -b.xc[i] - b.dz[i];
                b.d_s[i] = -b.d_s[i];
            }
        }
    }

    /// min(cap, largest step keeping S, Z, τ, κ in their cones).
    fn max_step(&mut self, cap: f64) -> f64 {
        let mut alpha = cap;
        for (x, dx) in [(self.tau, self.dtau), (self.kappa, self.dkappa)] {
            if dx < 0.0 {
                alpha = alpha.min(-x / dx);
            }
        }
        for b in &mut self.blocks {
            let ds = std::mem::take(&mut b.ds);
            let dz = std::mem::take(&mut b.dz);
            alpha = b.max_step(&ds, &mut self.eig, alpha);
            alpha = b.max_step(&dz, &mut self.eig, alpha);
            b.ds = ds;
            b.dz = dz;
        }
        alpha
    }

    fn take_step(&mut self, alpha: f64) {
        for (x, dx) in self.x.iter_mut().zip(&self.dx) {
            *x += alpha * dx;
        }
        self.tau += alpha * self.dtau;
        self.kappa += alpha * self.dkappa;
        for b in &mut self.blocks {
            let n = b.n;
            // ΔZ = R⁻ᵀ Δz̃ R⁻¹.
            dense::congruence(n, &b.rinv_t, &b.dz, &mut b.t1, &mut b.t2);
            for i in 0..n * n {
                b.s[i] += alpha * b.d_s[i];
                b.z[i] += alpha * b.t1[i];
            }
        }
    }
}
