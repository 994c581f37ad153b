//! The paper's Theorem 1, eq. (28), as printed — kept so that users can see it is infeasible
//! (errata 10) instead of getting silently wrong gains.
//!
//! Minimal fixes only (errata 4, 5, 7, 9): the ρ column of B20 is −vx, 1/m and 1/Iz use the
//! positive half-range, B̃2 uses the nominal a0 = 1/m0, b0 = 1/Iz0, and H carries the vertex
//! index i (H_i = K_i Q). Everything else follows eq. (17) and (28): one scalar N per matrix
//! (Nf = Nr = Nm = NI), the nominal matrices with the C̃·ã "hull centre" terms, z = [e_y, Δψ, v_y]
//! and the full w = [w1, ρ, w2, w3, δ_ffw]. Block sizes of (28): 4, 5, 3, 4, 4, 1, 1, 5, 5 (32).
//!
//! The LMIs are linear in (Q, H_i, γ², ε1, ε2, ε3); we minimise γ². Clarabel returns a primal
//! infeasibility certificate for the paper's uncertainty set (for every γ, since γ² is free), and
//! the synthesis reports [`SynthesisError::Infeasible`]. If it were feasible, the result is
//! verified like the vertex formulation (rebuilt LMIs and the frozen closed-loop grid).
#![allow(non_snake_case)]

use std::time::Instant;

use nalgebra::{DMatrix, SMatrix};

use super::design_model::{DesignModel, dense};
use super::solve::{AffineLmi, Sdp};
use super::verify::max_eig;
use super::vertex::{S0, h_of, q_of};
use super::{
    SynthesisError, SynthesisOptions, SynthesisResult, Verification, infeasible, status_name,
    usable,
};
use crate::lateral::scheduling::ScheduledGains;
use crate::model::error_model::{NW, NX};

/// Sizes of the 9 block rows of eq. (28).
const BLOCKS: [usize; 9] = [NX, NW, 3, NX, NX, 1, 1, NW, NW];
/// Variables: Q (10), H_1..H_4 (16), γ², ε1, ε2, ε3.
const N_VAR: usize = S0 + 4;

/// The matrices of eq. (17) at speed vertex (vx, w = 1/vx), with errata 4, 5, 7.
struct Eq17 {
    A0: SMatrix<f64, NX, NX>,
    At: SMatrix<f64, NX, NX>,
    B10: SMatrix<f64, NX, 1>,
    B1t: SMatrix<f64, NX, 1>,
    B20: SMatrix<f64, NX, NW>,
    B2t: SMatrix<f64, NX, NW>,
}

fn eq17(m: &DesignModel, vx: f64, w: f64) -> Eq17 {
    let (lf, lr) = (m.lf, m.lr);
    let (a0, at) = m.inv_mass_mid_half();
    let (b0, bt) = m.inv_inertia_mid_half();
    let (cf0, cr0) = (m.cf0, m.cr0);
    let (cft, crt) = (m.c_unc * cf0, m.c_unc * cr0);
    let mut A0 = SMatrix::<f64, NX, NX>::zeros();
    A0[(0, 1)] = vx;
    A0[(0, 2)] = 1.0;
    A0[(1, 3)] = 1.0;
    A0[(2, 2)] = -((cf0 + cr0) * a0 + (cft + crt) * at) * w;
    A0[(2, 3)] = -vx - ((cf0 * lf - cr0 * lr) * a0 + (cft * lf - crt * lr) * at) * w;
    A0[(3, 2)] = ((cr0 * lr - cf0 * lf) * b0 + (crt * lr - cft * lf) * bt) * w;
    A0[(3, 3)] = -((cf0 * lf * lf + cr0 * lr * lr) * b0 + (cft * lf * lf + crt * lr * lr) * bt) * w;
    let mut At = SMatrix::<f64, NX, NX>::zeros();
    At[(2, 2)] = -((cft + crt) * a0 + (cf0 + cr0) * at) * w;
    At[(2, 3)] = -((cft * lf - crt * lr) * a0 + (cf0 * lf - cr0 * lr) * at) * w;
    At[(3, 2)] = ((crt * lr - cft * lf) * b0 + (cr0 * lr - cf0 * lf) * bt) * w;
    At[(3, 3)] = -((cft * lf * lf + crt * lr * lr) * b0 + (cf0 * lf * lf + cr0 * lr * lr) * bt) * w;
    let B10 =
        SMatrix::<f64, NX, 1>::new(0.0, 0.0, cf0 * a0 + cft * at, cf0 * lf * b0 + cft * lf * bt);
    let B1t =
        SMatrix::<f64, NX, 1>::new(0.0, 0.0, cft * a0 + cf0 * at, cft * lf * b0 + cf0 * lf * bt);
    let mut B20 = SMatrix::<f64, NX, NW>::zeros();
    B20[(0, 0)] = 1.0;
    B20[(1, 1)] = -vx;
    B20[(2, 2)] = 1.0;
    B20[(3, 3)] = 1.0;
    B20[(2, 4)] = B10[2];
    B20[(3, 4)] = B10[3];
    let mut B2t = SMatrix::<f64, NX, NW>::zeros();
    B2t[(2, 4)] = B1t[2];
    B2t[(3, 4)] = B1t[3];
    Eq17 {
        A0,
        At,
        B10,
        B1t,
        B20,
        B2t,
    }
}

fn offsets() -> [usize; 10] {
    let mut o = [0; 10];
    for k in 0..9 {
        o[k + 1] = o[k] + BLOCKS[k];
    }
    o
}

/// The left-hand side of eq. (28) at vertex `i` (must be ≺ 0).
fn lhs28(e: &Eq17, x: &[f64], i: usize) -> DMatrix<f64> {
    let Q = q_of(x);
    let H = h_of(x, i);
    let (g2, e1, e2, e3) = (x[S0], x[S0 + 1], x[S0 + 2], x[S0 + 3]);
    let o = offsets();
    let n = o[9];
    let mut M = DMatrix::zeros(n, n);
    let mut put = |r: usize, c: usize, b: &DMatrix<f64>| {
        M.view_mut((o[r], o[c]), (b.nrows(), b.ncols()))
            .copy_from(b);
        if r != c {
            M.view_mut((o[c], o[r]), (b.ncols(), b.nrows()))
                .copy_from(&b.transpose());
        }
    };
    let bh = e.B10 * H;
    let theta = Q * e.A0.transpose() + e.A0 * Q + bh.transpose() + bh;
    let C = SMatrix::<f64, 3, NX>::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    put(0, 0, &dense(&theta));
    put(0, 1, &dense(&e.B20));
    put(0, 2, &dense(&(Q * C.transpose())));
    put(0, 3, &(dense(&e.At) * e1));
    put(0, 4, &dense(&Q));
    put(0, 5, &(dense(&e.B1t) * e2));
    put(0, 6, &dense(&H.transpose()));
    put(0, 7, &(dense(&e.B2t) * e3));
    put(1, 8, &DMatrix::identity(NW, NW));
    let diag = [
        (1, -g2),
        (2, -1.0),
        (3, -e1),
        (4, -e1),
        (5, -e2),
        (6, -e2),
        (7, -e3),
        (8, -e3),
    ];
    for (blk, v) in diag {
        for k in 0..BLOCKS[blk] {
            M[(o[blk] + k, o[blk] + k)] = v;
        }
    }
    M
}

/// Principal sub-block of eq. (28) without the γ-, B20- and C-dependent rows (blocks 1, 4–8).
/// It is homogeneous of degree 1 in (Q, H_i, ε1, ε2, ε3) and must be ≺ 0 for eq. (28) to hold
/// for *any* γ (a principal submatrix of a negative definite matrix is negative definite).
fn homogeneous_block(e: &Eq17, x: &[f64], i: usize) -> DMatrix<f64> {
    let full = lhs28(e, x, i);
    let o = offsets();
    let idx: Vec<usize> = [0usize, 3, 4, 5, 6, 7]
        .iter()
        .flat_map(|&b| o[b]..o[b + 1])
        .collect();
    DMatrix::from_fn(idx.len(), idx.len(), |r, c| full[(idx[r], idx[c])])
}

/// Max-margin test of errata 10: s* = min s subject to homogeneous_block_i ≼ sI (all i),
/// tr Q ≥ 1, Q ⪰ 0, ε ≥ 0. By homogeneity, s* > 0 certifies that eq. (28) is infeasible for every
/// γ; `None` if the solver found no finite minimum (the homogeneous part can be made ≺ 0).
fn homogeneous_margin(
    verts: &[Eq17],
    opts: &SynthesisOptions,
) -> Result<Option<(f64, u32)>, SynthesisError> {
    let mut lmis = Vec::new();
    lmis.push(AffineLmi::from_affine(N_VAR, |x| dense(&q_of(x))));
    lmis.push(AffineLmi::from_affine(N_VAR, |x| {
        DMatrix::from_element(1, 1, q_of(x).trace() - 1.0)
    }));
    for k in 1..=3 {
        lmis.push(AffineLmi::from_affine(N_VAR, |x| {
            DMatrix::from_element(1, 1, x[S0 + k])
        }));
    }
    for (i, e) in verts.iter().enumerate() {
        lmis.push(AffineLmi::from_affine(N_VAR, |x| {
            let mut y = x.to_vec();
            let s = y[S0];
            y[S0] = 0.0; // γ² does not enter the sub-block
            let B = homogeneous_block(e, &y, i);
            let n = B.nrows();
            DMatrix::identity(n, n) * s - B
        }));
    }
    let mut c = vec![0.0; N_VAR];
    c[S0] = 1.0;
    let sol = Sdp {
        n_var: N_VAR,
        c,
        lmis,
    }
    .solve(&opts.settings())
    .map_err(|e| SynthesisError::SolverFailed {
        stage: "Theorem 1 max-margin test".into(),
        status: e,
    })?;
    if usable(sol.status) && sol.x[S0].is_finite() {
        Ok(Some((sol.x[S0], sol.iterations)))
    } else {
        Ok(None)
    }
}

/// Solves eq. (28) (min γ²) and reports infeasibility.
pub(crate) fn solve_theorem1(
    model: &DesignModel,
    opts: &SynthesisOptions,
) -> Result<SynthesisResult, SynthesisError> {
    let t0 = Instant::now();
    let eps = opts.lmi_margin;
    let verts: Vec<Eq17> = model
        .polytope()
        .vertices()
        .iter()
        .map(|&(v, w)| eq17(model, v, w))
        .collect();
    let certified =
        homogeneous_margin(&verts, opts)?.filter(|(s, _)| *s > opts.verify_tol.max(1e-9));
    if let Some((s, it)) = certified {
        return Err(SynthesisError::Infeasible {
            formulation: "PaperTheorem1 (eq. 28 as printed)".into(),
            detail: format!(
                "the γ-independent principal block of eq. (28) (rows Θ_i, ε1Ã_i, Q, ε2B̃1, \
                 H_iᵀ, ε3B̃2) cannot be made negative definite: min over Q ≻ 0 (tr Q = 1), \
                 H_i, ε > 0 of its largest eigenvalue is s* = {s:.4e} > 0 ({it} iterations), \
                 so eq. (28) has no solution for any γ. The bound of Lemma 2 with Υ = I lets \
                 the scalar uncertainty act as a full block (errata 10); use \
                 Formulation::VertexExact (errata 11)"
            ),
        });
    }
    let mut lmis = Vec::new();
    lmis.push(AffineLmi::from_affine(N_VAR, |x| {
        dense(&q_of(x)) - DMatrix::identity(NX, NX) * eps
    }));
    for k in 1..=3 {
        lmis.push(AffineLmi::from_affine(N_VAR, |x| {
            DMatrix::from_element(1, 1, x[S0 + k] - eps)
        }));
    }
    for (i, e) in verts.iter().enumerate() {
        lmis.push(AffineLmi::from_affine(N_VAR, |x| {
            let M = lhs28(e, x, i);
            let n = M.nrows();
            -M - DMatrix::identity(n, n) * eps
        }));
    }
    let mut c = vec![0.0; N_VAR];
    c[S0] = 1.0;
    let sol = Sdp {
        n_var: N_VAR,
        c,
        lmis,
    }
    .solve(&opts.settings())
    .map_err(|e| SynthesisError::SolverFailed {
        stage: "Theorem 1 (eq. 28)".into(),
        status: e,
    })?;
    if infeasible(sol.status) {
        return Err(SynthesisError::Infeasible {
            formulation: "PaperTheorem1 (eq. 28 as printed)".into(),
            detail: format!(
                "clarabel returns {} after {} iterations: no Q ≻ 0, H_i, ε1..ε3 > 0 satisfy the 4 \
                 vertex LMIs of eq. (28) for any γ (γ² is a free variable). The norm-bounded \
                 bound of Lemma 2 with Υ = I lets the scalar uncertainty act as a full block \
                 (errata 10); use Formulation::VertexExact (errata 11)",
                status_name(sol.status),
                sol.iterations
            ),
        });
    }
    if !usable(sol.status) {
        return Err(SynthesisError::SolverFailed {
            stage: "Theorem 1 (eq. 28)".into(),
            status: format!(
                "{} after {} iterations (neither solved nor certified infeasible)",
                status_name(sol.status),
                sol.iterations
            ),
        });
    }
    // Feasible (e.g. with small uncertainty): verify the printed LMIs and the closed loop.
    let x = &sol.x;
    let mut worst = f64::NEG_INFINITY;
    let mut worst_name = String::new();
    let mut eigs = Vec::with_capacity(verts.len());
    for (i, e) in verts.iter().enumerate() {
        let m = max_eig(&lhs28(e, x, i));
        eigs.push(m);
        if m > worst || m.is_nan() {
            worst = m;
            worst_name = format!("eq. (28) at vertex {}", i + 1);
        }
        if m.is_nan() || m >= -opts.verify_tol {
            return Err(SynthesisError::VerificationFailed {
                which: worst_name,
                by: m,
            });
        }
    }
    let Q = q_of(x);
    let q_min_eig = crate::eigen::symmetric_min(&Q);
    let Qinv = Q
        .try_inverse()
        .ok_or_else(|| SynthesisError::VerificationFailed {
            which: "Q ≻ 0 (singular)".into(),
            by: q_min_eig,
        })?;
    let k: [[f64; NX]; 4] = std::array::from_fn(|i| {
        let r = h_of(x, i) * Qinv;
        std::array::from_fn(|j| r[(0, j)])
    });
    let gains = ScheduledGains {
        polytope: model.polytope(),
        k,
    };
    let (cl, cl_worst) = super::verify::frozen_closed_loop(model, &gains);
    if cl.is_nan() || cl >= -opts.verify_tol {
        return Err(SynthesisError::VerificationFailed {
            which: format!("Theorem 1 closed-loop stability at {cl_worst}"),
            by: cl,
        });
    }
    let gamma = x[S0].max(0.0).sqrt();
    Ok(SynthesisResult {
        gains,
        gamma_star: gamma,
        gamma,
        status: status_name(sol.status),
        iterations: sol.iterations,
        solve_time_s: t0.elapsed().as_secs_f64(),
        q: std::array::from_fn(|i| std::array::from_fn(|j| Q[(i, j)])),
        verification: Verification {
            lmi_count: verts.len(),
            lmi_max_eig: worst,
            lmi_worst: worst_name,
            lmi_max_eigs: eigs,
            q_min_eig,
            grid_points: super::verify::grid_len(model),
            closed_loop_max_re: cl,
            closed_loop_worst: cl_worst,
            actuator_max_re: None,
            actuator_worst: String::new(),
            gain_max_abs: gains.k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())),
        },
    })
}
