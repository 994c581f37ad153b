//! A dense convex QP solver that allocates only when it is built: the MPC's native solver for
//! the dense forms ([`super::QpForm::Blocked`], [`super::QpForm::Condensed`];
//! `mpc_qp_solver = 2`, docs/controller.md §2.10).
//!
//! Problem (the same data as clarabel's with one nonnegative cone, [`super::qp`]):
//!
//! ```text
//! min ½ xᵀP x + qᵀx   s.t.   A x + s = b,  s ≥ 0          P ⪰ 0 (n × n), A (m × n) constant
//! ```
//!
//! with the dual z ≥ 0 of the rows. Optimality (KKT):
//!
//! ```text
//! r_d = P x + q + Aᵀz = 0,   r_p = A x + s − b = 0,   s ∘ z = 0,   s, z ≥ 0     (K1)
//! ```
//!
//! **Method.** Mehrotra's primal-dual predictor-corrector interior-point method (Nocedal &
//! Wright, *Numerical Optimization*, 2nd ed., §16.6) from an infeasible start. Each iteration
//! solves the Newton system of (K1) with the complementarity right-hand side r_c twice, once with
//! r_c = s∘z (affine predictor) and once with r_c = s∘z + Δs_a∘Δz_a − σμ (corrector,
//! σ = (μ_a/μ)³, μ = sᵀz/m), reduced to the normal equations
//!
//! ```text
//! (P + Aᵀ W A) Δx = −r_d − Aᵀ((z ∘ r_p − r_c) ⊘ s),   W = diag(z ⊘ s)                   (N1)
//! Δs = −r_p − A Δx,   Δz = −(r_c + z ∘ Δs) ⊘ s                                          (N2)
//! ```
//!
//! (N1) is factored once per iteration by an in-place Cholesky factorisation of the dense
//! n × n matrix. One step length α = min(1, 0.99 α_max) for x, s and z (α_max keeps s, z ≥ 0).
//! The start point is the solution of (N1) with W = I (s = b − A x and z = −s), shifted into the
//! positive orthant by Mehrotra's heuristic (§16.6, "starting point"). Rows of A are stored as
//! compressed rows, so forming Aᵀ W A costs the sum of the squared row lengths.
//!
//! **Scaling.** The cost (P, q) is divided by max(1, max_i P_ii, ‖q‖_∞) before the solve (the
//! minimiser does not change); the tolerances below apply to the scaled problem, and z is
//! reported in its units.
//!
//! **Stopping** (checked before each iteration, in this order):
//! 1. solved: ‖r_p‖_∞ ≤ ε_feas (1 + ‖b‖_∞), ‖r_d‖_∞ ≤ ε_feas (1 + ‖q‖_∞) and
//!    sᵀz ≤ ε_gap (1 + |½xᵀPx + qᵀx|), with ε_feas = [`TOL_FEAS`], ε_gap = [`TOL_GAP`];
//! 2. infeasible: bᵀz < 0 and ‖Aᵀz‖_∞ ≤ ε_inf (−bᵀz), ε_inf = [`TOL_INFEAS`] (z is then a Farkas
//!    certificate to that tolerance: a feasible point would need ‖x‖₁ ≥ 1/ε_inf);
//! 3. the wall-clock limit, if any, and the iteration budget.
//!
//! A pivot of the Cholesky factorisation that is not above [`PIVOT_MIN`] times its column's
//! diagonal (a singular normal matrix: P not positive definite on a direction no row bounds,
//! i.e. an unbounded or ill-posed problem), or a non-finite iterate, is a numerical breakdown,
//! except that a breakdown after the first iteration at an iterate that meets the stopping rule 1
//! with ε_feas and ε_gap multiplied by [`REDUCED`] accepts that iterate ([`DenseQp::reduced`];
//! near the solution W spans many orders of magnitude and rounding can cost the normal matrix its
//! definiteness).
//! Everything is deterministic: the same data give the same iterates bit for bit.

use std::time::Instant;

/// Feasibility tolerance ε_feas (primal and dual residuals, relative as in the module docs).
pub const TOL_FEAS: f64 = 1e-9;

/// Duality-gap tolerance ε_gap (sᵀz relative to 1 + |objective| of the scaled problem).
pub const TOL_GAP: f64 = 1e-12;

/// Factor on ε_feas and ε_gap of the reduced tolerances that an iterate must meet to be
/// accepted when the factorisation breaks down after the first iteration.
pub const REDUCED: f64 = 1e3;

/// Infeasibility-certificate tolerance ε_inf.
pub const TOL_INFEAS: f64 = 1e-9;

/// Smallest accepted Cholesky pivot relative to its column's diagonal.
pub const PIVOT_MIN: f64 = 1e-14;

/// Fraction of the step to the boundary of s, z ≥ 0 that is taken.
pub const STEP_FRACTION: f64 = 0.99;

/// Why a solve gave no solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DenseQpError {
    /// P, q or b has the wrong length for this solver (values seen; nothing was solved).
    DataSize {
        /// Length of P's packed upper triangle (n(n+1)/2 expected).
        p: usize,
        /// Length of q (n expected).
        q: usize,
        /// Length of b (m expected).
        b: usize,
    },
    /// P, q or b holds a value that is not finite (nothing was solved).
    NonFiniteData,
    /// The iteration budget ran out before the stopping criteria held.
    IterationLimit,
    /// The wall-clock limit ran out.
    TimeLimit,
    /// A certificate of primal infeasibility was found (stopping rule 2).
    Infeasible,
    /// The normal matrix (N1) is not positive definite: the Cholesky pivot of `column` was
    /// `pivot` (relative to the column's diagonal).
    NonPositivePivot {
        /// Column of the normal matrix.
        column: usize,
        /// The pivot divided by the column's diagonal.
        pivot: f64,
    },
    /// An iterate or step became non-finite.
    NonFiniteIterate,
}

impl std::fmt::Display for DenseQpError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DenseQpError::DataSize { p, q, b } => {
                write!(f, "QP data of the wrong size: P {p}, q {q}, b {b} values")
            }
            DenseQpError::NonFiniteData => write!(f, "QP data not finite"),
            DenseQpError::IterationLimit => write!(f, "iteration budget exhausted"),
            DenseQpError::TimeLimit => write!(f, "time limit reached"),
            DenseQpError::Infeasible => write!(f, "primal infeasible (Farkas certificate)"),
            DenseQpError::NonPositivePivot { column, pivot } => write!(
                f,
                "normal matrix not positive definite (pivot {pivot:.3e} of its diagonal in column {column})"
            ),
            DenseQpError::NonFiniteIterate => write!(f, "iterate not finite"),
        }
    }
}

impl std::error::Error for DenseQpError {}

/// Why a solver could not be built.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildError(pub String);

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "dense QP: {}", self.0)
    }
}

impl std::error::Error for BuildError {}

/// The solver for one constraint matrix A, with every buffer of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct DenseQp {
    n: usize,
    m: usize,
    /// A by rows: row r's entries are `col[ptr[r]..ptr[r + 1]]`, `val[…]`.
    ptr: Vec<usize>,
    col: Vec<usize>,
    val: Vec<f64>,
    max_iter: u32,
    time_limit: f64,
    /// Scaled copies of this solve's P (packed upper triangle), q and b.
    p: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    x: Vec<f64>,
    s: Vec<f64>,
    z: Vec<f64>,
    dx: Vec<f64>,
    ds: Vec<f64>,
    dz: Vec<f64>,
    /// Affine-step products Δs_a ∘ Δz_a.
    ds_dz: Vec<f64>,
    r_d: Vec<f64>,
    r_p: Vec<f64>,
    r_c: Vec<f64>,
    /// Normal matrix (N1), row-major n × n; its lower triangle is overwritten by the factor.
    k: Vec<f64>,
    /// Diagonal of (N1) before factorisation (pivot test).
    diag: Vec<f64>,
    /// Cost scale of the last solve (module docs, "Scaling").
    scale: f64,
    iterations: u32,
    /// The last solve stopped at the reduced tolerances.
    reduced: bool,
}

fn norm_inf(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Largest α > 0 with v + α dv ≥ 0 (v > 0; infinite if dv ≥ 0).
fn max_step(v: &[f64], dv: &[f64]) -> f64 {
    v.iter().zip(dv).fold(
        f64::INFINITY,
        |a: f64, (&vi, &di)| {
            if di < 0.0 { a.min(-vi / di) } else { a }
        },
    )
}

impl DenseQp {
    /// A solver for `n` variables and the `m` rows of A given as columns of (row, value) (the
    /// layout of [`super::condensed::a_matrix`]), with an iteration budget and a wall-clock
    /// limit \[s\] (0 = none). A's values must be finite and its row indices below `m`.
    pub fn new(
        n: usize,
        m: usize,
        columns: &[Vec<(usize, f64)>],
        max_iter: u32,
        time_limit: f64,
    ) -> Result<Self, BuildError> {
        if n == 0 || columns.len() != n {
            return Err(BuildError(format!(
                "{} columns of A for {n} variables (need n ≥ 1 columns, one per variable)",
                columns.len()
            )));
        }
        let mut rows: Vec<Vec<(usize, f64)>> = vec![Vec::new(); m];
        for (c, entries) in columns.iter().enumerate() {
            for &(r, v) in entries {
                if r >= m || !v.is_finite() {
                    return Err(BuildError(format!(
                        "entry ({r}, {c}) = {v} of A: the row must be below {m} and the value finite"
                    )));
                }
                rows[r].push((c, v));
            }
        }
        let mut ptr = Vec::with_capacity(m + 1);
        let (mut col, mut val) = (Vec::new(), Vec::new());
        ptr.push(0);
        for row in &rows {
            for &(c, v) in row {
                col.push(c);
                val.push(v);
            }
            ptr.push(col.len());
        }
        Ok(DenseQp {
            n,
            m,
            ptr,
            col,
            val,
            max_iter,
            time_limit,
            p: vec![0.0; n * (n + 1) / 2],
            q: vec![0.0; n],
            b: vec![0.0; m],
            x: vec![0.0; n],
            s: vec![0.0; m],
            z: vec![0.0; m],
            dx: vec![0.0; n],
            ds: vec![0.0; m],
            dz: vec![0.0; m],
            ds_dz: vec![0.0; m],
            r_d: vec![0.0; n],
            r_p: vec![0.0; m],
            r_c: vec![0.0; m],
            k: vec![0.0; n * n],
            diag: vec![0.0; n],
            scale: 1.0,
            iterations: 0,
            reduced: false,
        })
    }

    /// Number of variables n.
    pub fn variables(&self) -> usize {
        self.n
    }

    /// Number of rows m.
    pub fn rows(&self) -> usize {
        self.m
    }

    /// The solution x of the last solve (valid after `Ok`).
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The slacks s = b − A x of the last solve.
    pub fn s(&self) -> &[f64] {
        &self.s
    }

    /// The duals z of the last solve, in the units of the scaled cost ([`DenseQp::scale`]).
    pub fn z(&self) -> &[f64] {
        &self.z
    }

    /// The factor the cost was divided by in the last solve.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Newton iterations of the last solve.
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// Whether the last solve was accepted at the reduced tolerances ([`REDUCED`]: the
    /// factorisation broke down first).
    pub fn reduced(&self) -> bool {
        self.reduced
    }

    /// Solve for P (upper triangle packed by columns: entry (i, j), i ≤ j, at j(j+1)/2 + i), q
    /// (n values) and b (m values); the solution is then [`DenseQp::x`]. Allocates nothing.
    pub fn solve(&mut self, p: &[f64], q: &[f64], b: &[f64]) -> Result<(), DenseQpError> {
        let start = Instant::now();
        self.iterations = 0;
        if p.len() != self.p.len() || q.len() != self.n || b.len() != self.m {
            return Err(DenseQpError::DataSize {
                p: p.len(),
                q: q.len(),
                b: b.len(),
            });
        }
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(p) && finite(q) && finite(b)) {
            return Err(DenseQpError::NonFiniteData);
        }
        let pmax = (0..self.n).fold(0.0f64, |a, j| a.max(p[j * (j + 1) / 2 + j].abs()));
        self.scale = 1.0f64.max(pmax).max(norm_inf(q));
        let inv = 1.0 / self.scale;
        self.p.iter_mut().zip(p).for_each(|(d, v)| *d = v * inv);
        self.q.iter_mut().zip(q).for_each(|(d, v)| *d = v * inv);
        self.b.copy_from_slice(b);
        self.start_point()?;
        let (b_norm, q_norm) = (norm_inf(&self.b), norm_inf(&self.q));
        self.reduced = false;
        loop {
            self.residuals();
            let gap = dot(&self.s, &self.z);
            let objective = 0.5 * self.quad(&self.x) + dot(&self.q, &self.x);
            let (rp, rd) = (norm_inf(&self.r_p), norm_inf(&self.r_d));
            let within = |f: f64| {
                rp <= f * TOL_FEAS * (1.0 + b_norm)
                    && rd <= f * TOL_FEAS * (1.0 + q_norm)
                    && gap <= f * TOL_GAP * (1.0 + objective.abs())
            };
            if within(1.0) {
                return Ok(());
            }
            if self.certifies_infeasibility() {
                return Err(DenseQpError::Infeasible);
            }
            if self.time_limit > 0.0 && start.elapsed().as_secs_f64() >= self.time_limit {
                return Err(DenseQpError::TimeLimit);
            }
            if self.iterations >= self.max_iter {
                return Err(DenseQpError::IterationLimit);
            }
            self.iterations += 1;
            match self.step(gap / self.m.max(1) as f64) {
                Ok(()) => {}
                // The normal matrix lost definiteness to rounding near the solution (W's entries
                // span many orders of magnitude there): the current iterate is accepted if it
                // meets the reduced tolerances.
                Err(DenseQpError::NonPositivePivot { .. })
                    if self.iterations > 1 && within(REDUCED) =>
                {
                    self.reduced = true;
                    return Ok(());
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// xᵀ P x of the scaled P.
    fn quad(&self, x: &[f64]) -> f64 {
        let mut sum = 0.0;
        for j in 0..self.n {
            let c = j * (j + 1) / 2;
            for i in 0..j {
                sum += 2.0 * x[i] * self.p[c + i] * x[j];
            }
            sum += x[j] * self.p[c + j] * x[j];
        }
        sum
    }

    /// out = P x (scaled P).
    fn p_times(p: &[f64], n: usize, x: &[f64], out: &mut [f64]) {
        out[..n].fill(0.0);
        for j in 0..n {
            let c = j * (j + 1) / 2;
            for i in 0..j {
                out[i] += p[c + i] * x[j];
                out[j] += p[c + i] * x[i];
            }
            out[j] += p[c + j] * x[j];
        }
    }

    /// r_d = P x + q + Aᵀz, r_p = A x + s − b.
    fn residuals(&mut self) {
        Self::p_times(&self.p, self.n, &self.x, &mut self.r_d);
        for (r, q) in self.r_d.iter_mut().zip(&self.q) {
            *r += q;
        }
        for r in 0..self.m {
            let mut ax = 0.0;
            for e in self.ptr[r]..self.ptr[r + 1] {
                let c = self.col[e];
                ax += self.val[e] * self.x[c];
                self.r_d[c] += self.val[e] * self.z[r];
            }
            self.r_p[r] = ax + self.s[r] - self.b[r];
        }
    }

    /// Stopping rule 2 (module docs).
    fn certifies_infeasibility(&mut self) -> bool {
        let bz = dot(&self.b, &self.z);
        if bz >= 0.0 || self.m == 0 {
            return false;
        }
        // Aᵀz into dx (free between iterations).
        self.dx.fill(0.0);
        for r in 0..self.m {
            for e in self.ptr[r]..self.ptr[r + 1] {
                self.dx[self.col[e]] += self.val[e] * self.z[r];
            }
        }
        norm_inf(&self.dx) <= TOL_INFEAS * -bz
    }

    /// Form P + Aᵀ W A (W = diag(w_r) with w_r = `weight(r)`) and factor it in place.
    fn factor(&mut self, weight: impl Fn(&Self, usize) -> f64) -> Result<(), DenseQpError> {
        let n = self.n;
        for j in 0..n {
            let c = j * (j + 1) / 2;
            for i in 0..=j {
                // Lower triangle: row j, column i.
                self.k[j * n + i] = self.p[c + i];
            }
        }
        for r in 0..self.m {
            let w = weight(self, r);
            for e in self.ptr[r]..self.ptr[r + 1] {
                let (ce, ve) = (self.col[e], self.val[e] * w);
                for f in self.ptr[r]..self.ptr[r + 1] {
                    let cf = self.col[f];
                    if cf <= ce {
                        self.k[ce * n + cf] += ve * self.val[f];
                    }
                }
            }
        }
        for j in 0..n {
            self.diag[j] = self.k[j * n + j];
        }
        // Cholesky K = L Lᵀ, L in the lower triangle (row-major).
        for j in 0..n {
            let mut d = self.k[j * n + j];
            for t in 0..j {
                d -= self.k[j * n + t] * self.k[j * n + t];
            }
            // NaN fails `is_finite` (a NaN pivot is a breakdown too).
            if !d.is_finite() || d <= PIVOT_MIN * self.diag[j] {
                let pivot = if self.diag[j] != 0.0 {
                    d / self.diag[j]
                } else {
                    d
                };
                return Err(DenseQpError::NonPositivePivot { column: j, pivot });
            }
            let l = d.sqrt();
            self.k[j * n + j] = l;
            for i in j + 1..n {
                let mut v = self.k[i * n + j];
                for t in 0..j {
                    v -= self.k[i * n + t] * self.k[j * n + t];
                }
                self.k[i * n + j] = v / l;
            }
        }
        Ok(())
    }

    /// Solve L Lᵀ v = v in place (v = `dx`).
    fn back_solve(&mut self) {
        let n = self.n;
        for i in 0..n {
            let mut v = self.dx[i];
            for t in 0..i {
                v -= self.k[i * n + t] * self.dx[t];
            }
            self.dx[i] = v / self.k[i * n + i];
        }
        for i in (0..n).rev() {
            let mut v = self.dx[i];
            for t in i + 1..n {
                v -= self.k[t * n + i] * self.dx[t];
            }
            self.dx[i] = v / self.k[i * n + i];
        }
    }

    /// The start point (module docs).
    fn start_point(&mut self) -> Result<(), DenseQpError> {
        self.factor(|_, _| 1.0)?;
        // (P + AᵀA) x = −q + Aᵀb.
        for (d, q) in self.dx.iter_mut().zip(&self.q) {
            *d = -q;
        }
        for r in 0..self.m {
            for e in self.ptr[r]..self.ptr[r + 1] {
                self.dx[self.col[e]] += self.val[e] * self.b[r];
            }
        }
        self.back_solve();
        self.x.copy_from_slice(&self.dx);
        if self.m == 0 {
            return Ok(());
        }
        for r in 0..self.m {
            let ax: f64 = (self.ptr[r]..self.ptr[r + 1])
                .map(|e| self.val[e] * self.x[self.col[e]])
                .sum();
            self.s[r] = self.b[r] - ax;
            self.z[r] = -self.s[r];
        }
        let shift = |v: &mut [f64]| {
            let lo = v.iter().fold(f64::INFINITY, |a, &x| a.min(x));
            let d = (-1.5 * lo).max(0.0);
            v.iter_mut().for_each(|x| *x += d);
        };
        shift(&mut self.s);
        shift(&mut self.z);
        let sz = dot(&self.s, &self.z);
        let (sum_s, sum_z) = (self.s.iter().sum::<f64>(), self.z.iter().sum::<f64>());
        if sz > 0.0 && sum_s > 0.0 && sum_z > 0.0 {
            let (ds, dz) = (0.5 * sz / sum_z, 0.5 * sz / sum_s);
            self.s.iter_mut().for_each(|x| *x += ds);
            self.z.iter_mut().for_each(|x| *x += dz);
        } else {
            // s and z both zero (A x = b at the start): the unit point.
            self.s.iter_mut().for_each(|x| *x = x.max(1.0));
            self.z.iter_mut().for_each(|x| *x = x.max(1.0));
        }
        self.check_finite()
    }

    /// The direction (N1)–(N2) for the current r_c, into dx, ds, dz (factor current).
    fn direction(&mut self) {
        // rhs = −r_d − Aᵀ((z ∘ r_p − r_c) ⊘ s)
        for (d, r) in self.dx.iter_mut().zip(&self.r_d) {
            *d = -r;
        }
        for r in 0..self.m {
            let t = (self.z[r] * self.r_p[r] - self.r_c[r]) / self.s[r];
            for e in self.ptr[r]..self.ptr[r + 1] {
                self.dx[self.col[e]] -= self.val[e] * t;
            }
        }
        self.back_solve();
        for r in 0..self.m {
            let adx: f64 = (self.ptr[r]..self.ptr[r + 1])
                .map(|e| self.val[e] * self.dx[self.col[e]])
                .sum();
            self.ds[r] = -self.r_p[r] - adx;
            self.dz[r] = -(self.r_c[r] + self.z[r] * self.ds[r]) / self.s[r];
        }
    }

    /// One predictor-corrector iteration at complementarity μ.
    fn step(&mut self, mu: f64) -> Result<(), DenseQpError> {
        if self.m == 0 {
            // Unconstrained: one Newton step P Δx = −r_d is exact.
            self.factor(|_, _| 0.0)?;
            for (d, r) in self.dx.iter_mut().zip(&self.r_d) {
                *d = -r;
            }
            self.back_solve();
            for (x, d) in self.x.iter_mut().zip(&self.dx) {
                *x += d;
            }
            return self.check_finite();
        }
        self.factor(|qp, r| qp.z[r] / qp.s[r])?;
        // Predictor.
        for r in 0..self.m {
            self.r_c[r] = self.s[r] * self.z[r];
        }
        self.direction();
        let alpha = max_step(&self.s, &self.ds)
            .min(max_step(&self.z, &self.dz))
            .min(1.0);
        let mut mu_aff = 0.0;
        for r in 0..self.m {
            mu_aff += (self.s[r] + alpha * self.ds[r]) * (self.z[r] + alpha * self.dz[r]);
            self.ds_dz[r] = self.ds[r] * self.dz[r];
        }
        mu_aff /= self.m as f64;
        let sigma = if mu > 0.0 {
            (mu_aff / mu).clamp(0.0, 1.0).powi(3)
        } else {
            0.0
        };
        // Corrector.
        for r in 0..self.m {
            self.r_c[r] = self.s[r] * self.z[r] + self.ds_dz[r] - sigma * mu;
        }
        self.direction();
        let alpha =
            (STEP_FRACTION * max_step(&self.s, &self.ds).min(max_step(&self.z, &self.dz))).min(1.0);
        for (x, d) in self.x.iter_mut().zip(&self.dx) {
            *x += alpha * d;
        }
        for r in 0..self.m {
            self.s[r] += alpha * self.ds[r];
            self.z[r] += alpha * self.dz[r];
        }
        self.check_finite()
    }

    fn check_finite(&self) -> Result<(), DenseQpError> {
        if self
            .x
            .iter()
            .chain(&self.s)
            .chain(&self.z)
            .all(|v| v.is_finite())
        {
            Ok(())
        } else {
            Err(DenseQpError::NonFiniteIterate)
        }
    }
}

#[cfg(test)]
mod tests;
