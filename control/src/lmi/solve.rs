//! A small SDP layer: LMIs F(x) = F₀ + Σ x_k F_k ⪰ 0, solved by clarabel (PSD triangle cones,
//! the default) or by the native dense solver of the `sdp` crate ([`LmiSolver`]).
//!
//! Clarabel solves min ½xᵀPx + cᵀx s.t. A x + s = b, s ∈ K. An LMI F(x) ⪰ 0 of size n is the
//! cone `PSDTriangleConeT(n)` with s = svec(F(x)) (see [`super::svec`]), i.e. b = svec(F₀) and
//! column k of A is −svec(F_k). The coefficient matrices F_k are read off an affine matrix
//! function by evaluating it at x = 0 and at the unit vectors, so the *same* function that builds
//! the problem is used again by the a-posteriori verification.
#![allow(non_snake_case)]

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

use super::options::LmiSolver;
use super::svec::{svec, svec_len};
use sdp::Status;

/// One LMI F(x) ⪰ 0 in coefficient form.
pub(crate) struct AffineLmi {
    /// Matrix size n.
    pub dim: usize,
    /// svec(F₀).
    pub f0: Vec<f64>,
    /// (k, svec(F_k)) for the variables that appear.
    pub fk: Vec<(usize, Vec<f64>)>,
}

impl AffineLmi {
    /// Reads the coefficients of an affine matrix function `eval` of `n_var` variables.
    pub fn from_affine(n_var: usize, eval: impl Fn(&[f64]) -> DMatrix<f64>) -> Self {
        let mut x = vec![0.0; n_var];
        let m0 = eval(&x);
        let dim = m0.nrows();
        let f0 = svec(&m0);
        let mut fk = Vec::new();
        for k in 0..n_var {
            x[k] = 1.0;
            let mk = eval(&x);
            x[k] = 0.0;
            let d: Vec<f64> = svec(&mk).iter().zip(&f0).map(|(a, b)| a - b).collect();
            if d.iter().any(|v| *v != 0.0) {
                fk.push((k, d));
            }
        }
        Self { dim, f0, fk }
    }
}

/// min cᵀx subject to a list of LMIs.
pub(crate) struct Sdp {
    /// Number of scalar decision variables.
    pub n_var: usize,
    /// Linear objective.
    pub c: Vec<f64>,
    /// Constraints F_j(x) ⪰ 0.
    pub lmis: Vec<AffineLmi>,
}

/// Outcome of one solve (clarabel's statuses mapped to the `sdp` crate's, which has the same
/// names for every status a synthesis can meet).
pub(crate) struct SdpSolution {
    pub x: Vec<f64>,
    pub status: Status,
    pub iterations: u32,
}

/// clarabel's status as an `sdp` status (`MaxTime` cannot occur: no time limit is set;
/// `Unsolved` is a solver that did not run, `CallbackTerminated` needs a callback, none is set).
fn status_of(s: SolverStatus) -> Status {
    match s {
        SolverStatus::Solved => Status::Solved,
        SolverStatus::AlmostSolved => Status::AlmostSolved,
        SolverStatus::PrimalInfeasible => Status::PrimalInfeasible,
        SolverStatus::AlmostPrimalInfeasible => Status::AlmostPrimalInfeasible,
        SolverStatus::DualInfeasible => Status::DualInfeasible,
        SolverStatus::AlmostDualInfeasible => Status::AlmostDualInfeasible,
        SolverStatus::MaxIterations | SolverStatus::MaxTime => Status::MaxIterations,
        SolverStatus::InsufficientProgress => Status::InsufficientProgress,
        SolverStatus::NumericalError
        | SolverStatus::Unsolved
        | SolverStatus::CallbackTerminated => Status::NumericalError,
    }
}

/// Solver settings used by the synthesis.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SolveSettings {
    pub max_iter: u32,
    pub tol: f64,
    pub verbose: bool,
    pub solver: LmiSolver,
}

impl Sdp {
    /// Solves the problem with the solver `s` names.
    pub fn solve(&self, s: &SolveSettings) -> Result<SdpSolution, String> {
        match s.solver {
            LmiSolver::Clarabel => self.solve_clarabel(s),
            LmiSolver::Native => self.solve_native(s),
        }
    }

    /// The same problem for the `sdp` crate's dense interior-point solver: svec entries back to
    /// matrix entries (off-diagonals carry √2 in svec), the same tolerance and iteration limit.
    fn solve_native(&self, s: &SolveSettings) -> Result<SdpSolution, String> {
        let mut b = sdp::ProblemBuilder::new();
        let vars = b.vars(self.n_var);
        for (v, c) in vars.iter().zip(&self.c) {
            if *c != 0.0 {
                b.minimise(*v, *c);
            }
        }
        for l in &self.lmis {
            let mut lmi = sdp::Lmi::new(l.dim);
            let mut add = |var: Option<sdp::Var>, col: &[f64]| {
                let mut k = 0;
                for j in 0..l.dim {
                    for i in 0..=j {
                        let v = col[k];
                        k += 1;
                        if v != 0.0 {
                            let entry = if i == j {
                                v
                            } else {
                                v / std::f64::consts::SQRT_2
                            };
                            lmi.add_entry(var, i, j, entry);
                        }
                    }
                }
            };
            add(None, &l.f0);
            for (k, col) in &l.fk {
                add(Some(vars[*k]), col);
            }
            b.lmi(lmi);
        }
        let problem = b.build().map_err(|e| format!("native SDP: {e}"))?;
        let settings = sdp::Settings {
            max_iter: s.max_iter,
            ..sdp::Settings::with_tol(s.tol)
        };
        let sol = sdp::Backend::Native
            .solve(&problem, &settings)
            .map_err(|e| format!("native SDP: {e}"))?;
        Ok(SdpSolution {
            x: sol.x,
            status: sol.status,
            iterations: sol.iterations,
        })
    }

    /// Assembles the conic problem and solves it with clarabel.
    fn solve_clarabel(&self, s: &SolveSettings) -> Result<SdpSolution, String> {
        let m: usize = self.lmis.iter().map(|l| svec_len(l.dim)).sum();
        let (mut I, mut J, mut V) = (Vec::new(), Vec::new(), Vec::new());
        let mut b = Vec::with_capacity(m);
        let mut cones = Vec::with_capacity(self.lmis.len());
        let mut row = 0;
        for l in &self.lmis {
            b.extend_from_slice(&l.f0);
            for (k, col) in &l.fk {
                for (r, v) in col.iter().enumerate() {
                    if *v != 0.0 {
                        I.push(row + r);
                        J.push(*k);
                        V.push(-v);
                    }
                }
            }
            cones.push(SupportedConeT::PSDTriangleConeT(l.dim));
            row += svec_len(l.dim);
        }
        let A = CscMatrix::new_from_triplets(m, self.n_var, I, J, V);
        let P = CscMatrix::zeros((self.n_var, self.n_var));
        let settings = DefaultSettingsBuilder::default()
            .verbose(s.verbose)
            .max_iter(s.max_iter)
            .tol_feas(s.tol)
            .tol_gap_abs(s.tol)
            .tol_gap_rel(s.tol)
            // Measured: clarabel's chordal decomposition splits each 8×8 block into 2 smaller
            // cones plus ~640 extra variables, which made the solve slower, not faster.
            .chordal_decomposition_enable(false)
            .max_threads(1)
            .build()
            .map_err(|e| format!("clarabel settings: {e:?}"))?;
        super::blas::exclusive(|| {
            let mut solver = DefaultSolver::new(&P, &self.c, &A, &b, &cones, settings)
                .map_err(|e| format!("clarabel setup: {e:?}"))?;
            solver.solve();
            let sol = &solver.solution;
            Ok(SdpSolution {
                x: sol.x.clone(),
                status: status_of(sol.status),
                iterations: sol.iterations,
            })
        })
    }
}
