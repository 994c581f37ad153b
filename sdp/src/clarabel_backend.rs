//! The same [`Problem`] solved by clarabel (feature `clarabel`): the reference every native
//! result is checked against.
//!
//! Clarabel solves min cᵀx s.t. A x + s = b, s ∈ K. A block of size n > 1 becomes the cone
//! `PSDTriangleConeT(n)` with s = svec(F(x)), i.e. b = svec(F₀) and column i of A = −svec(F_i);
//! svec stacks the upper triangle column by column ((0,0), (0,1), (1,1), (0,2), …) with the
//! off-diagonal entries ×√2, so that svec(A)·svec(B) = tr(AB). Consecutive 1 × 1 blocks become
//! one `NonnegativeConeT`. The dual z of a PSD cone is svec(Z).
//!
//! Settings: the tolerances, iteration limit, step fraction and equilibration of [`Settings`]
//! (the same names and defaults as clarabel's); chordal decomposition off (measured slower on the
//! pathfmu LMIs, see `control/src/lmi/solve.rs`), one thread, no printing. Every solve holds
//! [`blas_lock`]: the serial OpenBLAS that `build.rs` may link (`PATHFMU_BLAS=openblas`) is not safe for concurrent callers.

use std::sync::{Mutex, MutexGuard, PoisonError};

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

use crate::problem::{Problem, SdpError};
use crate::settings::Settings;
use crate::solution::{Solution, Status};

/// Length n(n+1)/2 of svec of an n × n symmetric matrix.
pub const fn svec_len(n: usize) -> usize {
    n * (n + 1) / 2
}

/// Index of entry (i, j) (either order) in svec: j(j+1)/2 + i for i ≤ j.
pub const fn svec_index(i: usize, j: usize) -> usize {
    let (i, j) = if i <= j { (i, j) } else { (j, i) };
    j * (j + 1) / 2 + i
}

/// svec of the symmetric part of the square `a` (clarabel's `PSDTriangleConeT` convention).
pub fn svec(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut v = vec![0.0; svec_len(n)];
    for j in 0..n {
        for i in 0..=j {
            let s = 0.5 * (a[(i, j)] + a[(j, i)]);
            v[svec_index(i, j)] = if i == j {
                s
            } else {
                s * std::f64::consts::SQRT_2
            };
        }
    }
    v
}

/// The symmetric n × n matrix whose svec is `v` (`v.len()` = n(n+1)/2).
pub fn smat(n: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| {
        let x = v[svec_index(i, j)];
        if i == j {
            x
        } else {
            x / std::f64::consts::SQRT_2
        }
    })
}

/// The process-wide lock every clarabel solve of this crate holds (OpenBLAS, see module docs).
/// Other code that calls the same statically linked OpenBLAS should hold it too.
pub fn blas_lock() -> MutexGuard<'static, ()> {
    static CALLER: Mutex<()> = Mutex::new(());
    // A panic inside a solve leaves no OpenBLAS state behind that a later caller could see.
    CALLER.lock().unwrap_or_else(PoisonError::into_inner)
}

fn map_status(s: SolverStatus) -> Status {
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

/// Solves `problem` with clarabel; the [`Solution`] has the same meaning and normalisations as
/// the native solver's.
pub fn solve(problem: &Problem, settings: &Settings) -> Result<Solution, SdpError> {
    problem.validate()?;
    settings.validate()?;
    let m = problem.n_vars;
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::new();
    let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
    let mut offsets = Vec::with_capacity(problem.blocks.len());
    for blk in &problem.blocks {
        let n = blk.dim();
        let row0 = b.len();
        offsets.push(row0);
        b.extend(svec(&blk.constant));
        for (i, f) in &blk.terms {
            for (r, v) in svec(f).into_iter().enumerate() {
                if v != 0.0 {
                    rows.push(row0 + r);
                    cols.push(*i);
                    vals.push(-v);
                }
            }
        }
        match (n, cones.last_mut()) {
            (1, Some(SupportedConeT::NonnegativeConeT(k))) => *k += 1,
            (1, _) => cones.push(SupportedConeT::NonnegativeConeT(1)),
            _ => cones.push(SupportedConeT::PSDTriangleConeT(n)),
        }
    }
    let a = CscMatrix::new_from_triplets(b.len(), m, rows, cols, vals);
    let p = CscMatrix::zeros((m, m));
    let s = settings;
    let cs = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(s.max_iter)
        .tol_feas(s.tol_feas)
        .tol_gap_abs(s.tol_gap_abs)
        .tol_gap_rel(s.tol_gap_rel)
        .tol_infeas_abs(s.tol_infeas_abs)
        .tol_infeas_rel(s.tol_infeas_rel)
        .tol_ktratio(s.tol_ktratio)
        .reduced_tol_feas(s.reduced_tol_feas)
        .reduced_tol_gap_abs(s.reduced_tol_gap_abs)
        .reduced_tol_gap_rel(s.reduced_tol_gap_rel)
        .reduced_tol_infeas_abs(s.reduced_tol_infeas_abs)
        .reduced_tol_infeas_rel(s.reduced_tol_infeas_rel)
        .reduced_tol_ktratio(s.reduced_tol_ktratio)
        .max_step_fraction(s.max_step_fraction)
        .min_terminate_step_length(s.min_terminate_step_length)
        .equilibrate_enable(s.equilibrate)
        .equilibrate_max_iter(s.equilibrate_max_iter)
        .equilibrate_min_scaling(1.0 / s.equilibrate_bound)
        .equilibrate_max_scaling(s.equilibrate_bound)
        .chordal_decomposition_enable(false)
        .max_threads(1)
        .build()
        .map_err(|e| SdpError::Backend(format!("clarabel settings: {e:?}")))?;
    let _one_at_a_time = blas_lock();
    let mut solver = DefaultSolver::new(&p, &problem.cost, &a, &b, &cones, cs)
        .map_err(|e| SdpError::Backend(format!("clarabel setup: {e:?}")))?;
    solver.solve();
    let cl = &solver.solution;
    let status = map_status(cl.status);
    let mut z: Vec<DMatrix<f64>> = problem
        .blocks
        .iter()
        .zip(&offsets)
        .map(|(blk, &o)| {
            let n = blk.dim();
            smat(n, &cl.z[o..o + svec_len(n)])
        })
        .collect();
    let mut x = cl.x.clone();
    let (mut primal_objective, mut dual_objective) = (cl.obj_val, cl.obj_val_dual);
    if status.is_primal_infeasible() {
        let bz: f64 = problem
            .blocks
            .iter()
            .zip(&z)
            .map(|(blk, zk)| blk.constant.dot(zk))
            .sum();
        z.iter_mut().for_each(|zk| *zk /= -bz);
        x.fill(f64::NAN);
        (primal_objective, dual_objective) = (f64::INFINITY, f64::INFINITY);
    } else if status.is_dual_infeasible() {
        let cx = problem.objective(&x);
        x.iter_mut().for_each(|v| *v /= -cx);
        z.iter_mut().for_each(|zk| zk.fill(f64::NAN));
        (primal_objective, dual_objective) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    }
    Ok(Solution {
        status,
        x,
        z,
        primal_objective,
        dual_objective,
        iterations: cl.iterations,
        res_primal: solver.info.res_primal,
        res_dual: solver.info.res_dual,
        gap_abs: solver.info.gap_abs,
        gap_rel: solver.info.gap_rel,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svec_preserves_the_trace_inner_product_and_smat_inverts_it() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 2.0, 5.0, -1.0, 3.0, -1.0, 7.0]);
        let b = DMatrix::from_row_slice(3, 3, &[0.5, -1.0, 2.0, -1.0, 4.0, 0.0, 2.0, 0.0, -3.0]);
        let (sa, sb) = (svec(&a), svec(&b));
        let ip: f64 = sa.iter().zip(&sb).map(|(x, y)| x * y).sum();
        assert!((ip - (&a * &b).trace()).abs() < 1e-12);
        assert_eq!(smat(3, &sa), a);
        let order: Vec<(usize, usize)> =
            (0..3).flat_map(|j| (0..=j).map(move |i| (i, j))).collect();
        for (k, &(i, j)) in order.iter().enumerate() {
            assert_eq!((svec_index(i, j), svec_index(j, i)), (k, k));
        }
    }
}
