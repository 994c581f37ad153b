//! The MPC's QP solver, built once at design time: clarabel's interior-point method
//! ([`QpSolver::Clarabel`], the default) or the native dense solver of [`super::dense_qp`]
//! ([`QpSolver::Native`], the dense forms only; `mpc_qp_solver`, docs/controller.md §2.10).
//!
//! clarabel: each sample's data are written with clarabel's data-update functions (`update_P`,
//! `update_q`, `update_A`, `update_b`: values only, the sparsity patterns and the equilibration
//! of the design-time data are kept; presolve and zero dropping are off so that updates are
//! accepted). The native solver reads the same P (upper triangle), q and b buffers; its A is the
//! constant one of the dense forms, given once at design time.
//!
//! Budget per sample: `mpc_max_iter` iterations and, if `mpc_time_limit` > 0, a wall-clock limit.
//! Anything but `Solved`/`AlmostSolved` with finite values (clarabel) or the native solver's
//! stopping rule 1, or data that is not finite, is a failure ([`QpFailure`]) which the law turns
//! into its fallback command.
//!
//! Allocation: the update functions and the solve work in the solver's own storage. Measured with
//! the counting allocator of `tests/alloc_free.rs`: each `solve` of clarabel 0.11.1 makes exactly
//! one heap allocation (about 400 bytes), which the next solve frees: clarabel's internal timers
//! keep a map per timed section, and the per-solve reset (`timers.reset_timer("solve")`) drops
//! the nested map of "IP iteration", re-created at the first timed section of the next loop.
//! No setting or cargo feature disables the timers, and the solver's `timers` field cannot be
//! emptied (`solve` unwraps it): nothing in clarabel 0.11.1's API avoids it; the test pins that
//! count (one per QP, no growth). The native solver allocates nothing after it is built (the
//! same test: zero allocations per sample).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};

use super::blocking::Blocking;
use super::dense_qp::{DenseQp, DenseQpError};
use super::horizon::{Horizon, Weights};
use super::{MpcError, condensed, sparse};

/// Which solver solves the QP (the FMU's `mpc_qp_solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpSolver {
    /// clarabel (the default): every [`QpForm`]; one heap allocation per solve.
    #[default]
    Clarabel,
    /// The native dense interior-point solver ([`super::dense_qp`]): [`QpForm::Blocked`] and
    /// [`QpForm::Condensed`] only; no heap allocation after design.
    Native,
}

/// The FMU's `mpc_qp_solver` code: 1 = [`QpSolver::Clarabel`], 2 = [`QpSolver::Native`].
impl From<QpSolver> for i32 {
    fn from(s: QpSolver) -> i32 {
        match s {
            QpSolver::Clarabel => 1,
            QpSolver::Native => 2,
        }
    }
}

/// From the FMU's `mpc_qp_solver` code; the error names the codes.
impl TryFrom<i32> for QpSolver {
    type Error = String;

    fn try_from(code: i32) -> Result<Self, String> {
        match code {
            1 => Ok(QpSolver::Clarabel),
            2 => Ok(QpSolver::Native),
            _ => Err(format!(
                "mpc_qp_solver = {code}: must be 1 (clarabel) or 2 (the native dense QP solver)"
            )),
        }
    }
}

/// How the QP is posed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpForm {
    /// The condensed form with move blocking ([`super::blocking`]): B < N variables (11 for
    /// N = 40), dense P, constant A. The default (the fastest; docs/controller.md §2.10).
    #[default]
    Blocked,
    /// States eliminated: N variables, dense P, constant A ([`condensed`]).
    Condensed,
    /// States kept: 6N variables, dynamics as equality rows ([`sparse`]).
    Sparse,
}

/// Why a sample's QP gave no usable plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum QpFailure {
    /// The problem data are not finite (nothing was solved).
    NonFiniteData,
    /// clarabel refused the data update (a dimension mismatch: a bug).
    UpdateRejected,
    /// clarabel stopped with this status (iteration or time budget, numerical trouble, …).
    Status(SolverStatus),
    /// Solved, but the plan is not finite (native solver: an iterate became non-finite).
    NonFiniteSolution,
    /// Native solver: the iteration budget (`mpc_max_iter`) ran out.
    IterationLimit,
    /// Native solver: the wall-clock budget (`mpc_time_limit`) ran out.
    TimeLimit,
    /// Native solver: a certificate of infeasibility was found.
    Infeasible,
    /// Native solver: the normal matrix is not positive definite (the pivot of `column`,
    /// relative to its diagonal, was `pivot`).
    NonPositivePivot {
        /// Column of the normal matrix.
        column: usize,
        /// The pivot divided by the column's diagonal.
        pivot: f64,
    },
}

impl From<DenseQpError> for QpFailure {
    fn from(e: DenseQpError) -> Self {
        match e {
            DenseQpError::DataSize { .. } => QpFailure::UpdateRejected,
            DenseQpError::NonFiniteData => QpFailure::NonFiniteData,
            DenseQpError::IterationLimit => QpFailure::IterationLimit,
            DenseQpError::TimeLimit => QpFailure::TimeLimit,
            DenseQpError::Infeasible => QpFailure::Infeasible,
            DenseQpError::NonPositivePivot { column, pivot } => {
                QpFailure::NonPositivePivot { column, pivot }
            }
            DenseQpError::NonFiniteIterate => QpFailure::NonFiniteSolution,
        }
    }
}

impl std::fmt::Display for QpFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            QpFailure::NonFiniteData => write!(f, "QP data not finite"),
            QpFailure::UpdateRejected => write!(f, "QP data update rejected"),
            QpFailure::Status(s) => write!(f, "QP solver status {s:?}"),
            QpFailure::NonFiniteSolution => write!(f, "QP solution not finite"),
            QpFailure::IterationLimit => write!(f, "QP iteration budget exhausted (native solver)"),
            QpFailure::TimeLimit => write!(f, "QP time limit reached (native solver)"),
            QpFailure::Infeasible => write!(f, "QP infeasible (native solver's certificate)"),
            QpFailure::NonPositivePivot { column, pivot } => write!(
                f,
                "QP normal matrix not positive definite (native solver: pivot {pivot:.3e} of its diagonal in column {column})"
            ),
        }
    }
}

/// Solver budget.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Interior-point iterations.
    pub max_iter: u32,
    /// Wall-clock limit \[s\]; 0 = none.
    pub time_limit: f64,
}

/// The design-time problem the solver was built from (kept to rebuild it for a clone).
#[derive(Clone)]
struct Template {
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
    settings: DefaultSettings<f64>,
}

impl Template {
    fn solver(&self) -> DefaultSolver<f64> {
        DefaultSolver::new(
            &self.p,
            &self.q,
            &self.a,
            &self.b,
            &self.cones,
            self.settings.clone(),
        )
        .expect("the template's dimensions were checked when it was built")
    }
}

/// The solver proper.
enum Backend {
    /// clarabel, with the design-time problem it was built from (to rebuild it for a clone).
    Clarabel {
        template: Template,
        solver: Box<DefaultSolver<f64>>,
    },
    /// The native dense solver.
    Native(DenseQp),
}

impl Clone for Backend {
    fn clone(&self) -> Self {
        match self {
            Backend::Clarabel { template, .. } => Backend::Clarabel {
                template: template.clone(),
                solver: Box::new(template.solver()),
            },
            Backend::Native(d) => Backend::Native(d.clone()),
        }
    }
}

/// A solver built once plus the buffers of one sample's data.
#[derive(Clone)]
pub struct Qp {
    form: QpForm,
    n: usize,
    blocking: Blocking,
    backend: Backend,
    buffers: Buffers,
    scratch: condensed::Scratch,
    /// Iterations of the last solve.
    pub iterations: u32,
    /// The last solve was the native solver's, accepted at its reduced tolerances
    /// ([`super::dense_qp::REDUCED`]).
    pub reduced: bool,
}

impl std::fmt::Debug for Qp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Qp")
            .field("form", &self.form)
            .field("solver", &self.solver())
            .field("n", &self.n)
            .field("variables", &self.buffers.q.len())
            .field("rows", &self.buffers.b.len())
            .finish()
    }
}

fn csc(rows: usize, cols: Vec<Vec<(usize, f64)>>) -> CscMatrix<f64> {
    let mut colptr = vec![0];
    let (mut rowval, mut nzval) = (Vec::new(), Vec::new());
    for c in &cols {
        for &(r, v) in c {
            rowval.push(r);
            nzval.push(v);
        }
        colptr.push(rowval.len());
    }
    CscMatrix::new(rows, cols.len(), colptr, rowval, nzval)
}

/// Columns of (row, value) from a visitor `visit(f)` calling `f(column, row, value)`.
fn columns(
    ncols: usize,
    visit: impl FnOnce(&mut dyn FnMut(usize, usize, f64)),
) -> Vec<Vec<(usize, f64)>> {
    let mut cols = vec![Vec::new(); ncols];
    visit(&mut |c, r, v| cols[c].push((r, v)));
    cols
}

impl Qp {
    /// Build clarabel's solver for horizon `hz.n` in `form`, with `hz` as the representative
    /// data that fix clarabel's equilibration.
    pub fn new(form: QpForm, hz: &Horizon, w: &Weights, budget: Budget) -> Self {
        Self::build(form, QpSolver::Clarabel, hz, w, budget)
    }

    /// Build `solver` for horizon `hz.n` in `form` (`hz`: representative data, see
    /// [`Qp::new`]). The native solver with [`QpForm::Sparse`] is refused
    /// ([`MpcError::SolverForm`]): it solves the dense forms only.
    pub fn with_solver(
        form: QpForm,
        solver: QpSolver,
        hz: &Horizon,
        w: &Weights,
        budget: Budget,
    ) -> Result<Self, MpcError> {
        if solver == QpSolver::Native && form == QpForm::Sparse {
            return Err(MpcError::SolverForm { solver, form });
        }
        Ok(Self::build(form, solver, hz, w, budget))
    }

    fn build(form: QpForm, solver: QpSolver, hz: &Horizon, w: &Weights, budget: Budget) -> Self {
        let n = hz.n;
        let blocking = match form {
            QpForm::Blocked => Blocking::schedule(n),
            QpForm::Condensed | QpForm::Sparse => Blocking::none(n),
        };
        let nb = blocking.blocks();
        let (nv, m) = match form {
            QpForm::Blocked | QpForm::Condensed => (nb, condensed::rows(nb)),
            QpForm::Sparse => (sparse::vars(n), sparse::rows(n)),
        };
        let (p_cols, a_cols, cones) = match form {
            QpForm::Blocked | QpForm::Condensed => {
                let p = condensed::p_pattern(nb)
                    .into_iter()
                    .map(|c| c.into_iter().map(|r| (r, 0.0)).collect())
                    .collect();
                (p, condensed::a_matrix(nb), vec![NonnegativeConeT(m)])
            }
            QpForm::Sparse => (
                columns(nv, |f| sparse::visit_p(hz, w, f)),
                columns(nv, |f| sparse::visit_a(hz, f)),
                vec![ZeroConeT(sparse::eq_rows(n)), NonnegativeConeT(4 * n)],
            ),
        };
        let p = csc(nv, p_cols);
        // The native solver keeps A by rows (built from these columns).
        let a_cols_dense = match solver {
            QpSolver::Native => a_cols.clone(),
            QpSolver::Clarabel => Vec::new(),
        };
        let a = csc(m, a_cols);
        let settings = DefaultSettings {
            max_iter: budget.max_iter,
            time_limit: if budget.time_limit > 0.0 {
                budget.time_limit
            } else {
                f64::INFINITY
            },
            verbose: false,
            presolve_enable: false,
            input_sparse_dropzeros: false,
            // Without iterative refinement of the KKT solves the controller benchmark's step went
            // from 2.5 ms to 0.8 ms (docs/controller.md §2.10), and the plans change by less than
            // the solver's tolerance (the LQ and condensed/sparse comparisons of tests/mpc.rs
            // print the same figures with and without it).
            iterative_refinement_enable: false,
            ..DefaultSettings::default()
        };
        let mut scratch = condensed::Scratch::new(n);
        let full = match form {
            QpForm::Blocked => n * (n + 1) / 2,
            QpForm::Condensed | QpForm::Sparse => 0,
        };
        let mut buffers = Buffers {
            p: p.nzval.clone(),
            q: vec![0.0; nv],
            a: a.nzval.clone(),
            b: vec![0.0; m],
            p_full: vec![0.0; full],
            q_full: vec![0.0; if full > 0 { n } else { 0 }],
        };
        buffers.fill(form, &blocking, hz, w, &mut scratch);
        let backend = match solver {
            QpSolver::Native => Backend::Native(
                DenseQp::new(nv, m, &a_cols_dense, budget.max_iter, budget.time_limit)
                    .expect("the dense forms' constraint matrix is finite and within its rows"),
            ),
            QpSolver::Clarabel => {
                // The representative data are the template, so that clarabel's equilibration is
                // computed on realistic magnitudes.
                let mut template = Template {
                    p,
                    q: buffers.q.clone(),
                    a,
                    b: buffers.b.clone(),
                    cones,
                    settings,
                };
                template.p.nzval.copy_from_slice(&buffers.p);
                template.a.nzval.copy_from_slice(&buffers.a);
                Backend::Clarabel {
                    solver: Box::new(template.solver()),
                    template,
                }
            }
        };
        Qp {
            form,
            n,
            blocking,
            backend,
            buffers,
            scratch,
            iterations: 0,
            reduced: false,
        }
    }

    /// The form.
    pub fn form(&self) -> QpForm {
        self.form
    }

    /// The solver.
    pub fn solver(&self) -> QpSolver {
        match self.backend {
            Backend::Clarabel { .. } => QpSolver::Clarabel,
            Backend::Native(_) => QpSolver::Native,
        }
    }

    /// Number of decision variables.
    pub fn variables(&self) -> usize {
        self.buffers.q.len()
    }

    /// Solve for `hz`; on success the optimal inputs u_0 … u_{N−1} are written to `plan`.
    pub fn solve(&mut self, hz: &Horizon, w: &Weights, plan: &mut [f64]) -> Result<(), QpFailure> {
        self.iterations = 0;
        self.reduced = false;
        let d = &mut self.buffers;
        d.fill(self.form, &self.blocking, hz, w, &mut self.scratch);
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !(finite(&d.p) && finite(&d.q) && finite(&d.a) && finite(&d.b)) {
            return Err(QpFailure::NonFiniteData);
        }
        let nb = self.blocking.blocks();
        let v = match &mut self.backend {
            Backend::Clarabel { solver: s, .. } => {
                let updated = s
                    .update_P(&d.p)
                    .and_then(|_| s.update_q(&d.q))
                    .and_then(|_| match self.form {
                        QpForm::Blocked | QpForm::Condensed => Ok(()),
                        QpForm::Sparse => s.update_A(&d.a),
                    })
                    .and_then(|_| s.update_b(&d.b));
                if updated.is_err() {
                    return Err(QpFailure::UpdateRejected);
                }
                s.solve();
                self.iterations = s.solution.iterations;
                match s.solution.status {
                    SolverStatus::Solved | SolverStatus::AlmostSolved => {}
                    other => return Err(QpFailure::Status(other)),
                }
                &s.solution.x[..nb]
            }
            Backend::Native(dense) => {
                let r = dense.solve(&d.p, &d.q, &d.b);
                self.iterations = dense.iterations();
                r?;
                self.reduced = dense.reduced();
                &dense.x()[..nb]
            }
        };
        if !finite(v) {
            return Err(QpFailure::NonFiniteSolution);
        }
        self.blocking.expand(v, plan);
        Ok(())
    }
}

/// The values of one sample's QP data (P and A in their patterns' order).
#[derive(Debug, Clone, PartialEq)]
struct Buffers {
    p: Vec<f64>,
    q: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    /// The full condensed P and q before blocking ([`QpForm::Blocked`] only, else empty).
    p_full: Vec<f64>,
    q_full: Vec<f64>,
}

impl Buffers {
    fn fill(
        &mut self,
        form: QpForm,
        blocking: &Blocking,
        hz: &Horizon,
        w: &Weights,
        sc: &mut condensed::Scratch,
    ) {
        match form {
            QpForm::Blocked => {
                condensed::fill_cost(hz, w, sc, &mut self.p_full, &mut self.q_full);
                blocking.compress(&self.p_full, &self.q_full, &mut self.p, &mut self.q);
                condensed::fill_rhs(hz, blocking.blocks(), &mut self.b);
            }
            QpForm::Condensed => condensed::fill(hz, w, sc, &mut self.p, &mut self.q, &mut self.b),
            QpForm::Sparse => {
                sparse::fill(hz, w, &mut self.p, &mut self.q, &mut self.a, &mut self.b)
            }
        }
    }
}
