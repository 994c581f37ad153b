//! Exact vertex LMIs (errata 11): the bounded-real lemma for the closed loop of eq. (23),
//! imposed at every corner of the uncertainty box and every (vx, 1/vx) vertex, in Q ≻ 0 and
//! H_i = K_i Q (congruence of eq. 25 with diag(Q, I, I), Q = P⁻¹).
//!
//! With performance output z = C x + D u (eq. 20, re-weighted per errata 12, see
//! [`super::SynthesisOptions`]) and weighted disturbance B2·W_w, the LMI at speed vertex i and
//! parameter corner c is
//!
//! ```text
//! ⎡ He(A_ic Q + B1_c H_i) + 2αQ   B2_ic W_w   (C Q + D H_i)ᵀ ⎤
//! ⎢ (B2_ic W_w)ᵀ                  −γ² I       0              ⎥ ≺ 0.
//! ⎣ C Q + D H_i                   0           −I             ⎦
//! ```
//!
//! It is affine in (A, B1 H_i, B2), which are multi-affine in (vx, 1/vx, Cf, Cr, 1/m, 1/Iz), so
//! negativity at the corners implies it on the whole box; since B1 does not depend on vx
//! (errata 8) the scheduled closed loop Σ h_i (A(ϑ_i) + B1 K_i) is the convex combination of the
//! vertex closed loops, and one common Q certifies quadratic stability and ‖T_zw‖∞ < γ for every
//! frozen and time-varying parameter in the box.
//!
//! Regularisation (errata 12): step 1 minimises γ² → γ*; step 2 fixes γ = f·γ* and minimises t
//! subject to K_i Q K_iᵀ = H_i Q⁻¹ H_iᵀ ≤ t, i.e. [t, H_i; H_iᵀ, Q] ⪰ 0 (Schur complement).
//!
//! Scaling (errata 13): the LMIs are built for the scaled model x̃ = T⁻¹x, ũ = u/s_u
//! (Ã = T⁻¹AT, B̃1 = T⁻¹B1 s_u, B̃2 = T⁻¹B2, C̃ = C T, D̃ = D s_u), which leaves γ unchanged;
//! the gains are unscaled by K = s_u K̃ T⁻¹.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, SMatrix};

use super::design_model::{DesignModel, dense};
use super::solve::AffineLmi;
use crate::model::error_model::{ErrorMatrices, FrozenParams, NW, NX};

/// Number of entries of the symmetric 4×4 Q.
pub(crate) const NQ: usize = 10;
/// Offset of H_1..H_4 (row vectors, 4 each) in the decision vector.
pub(crate) const H0: usize = NQ;
/// Offset of the first scalar after Q and H.
pub(crate) const S0: usize = NQ + 4 * NX;

/// Q from the first 10 decision variables (upper triangle, row-free order (i ≤ j) by columns).
pub(crate) fn q_of(x: &[f64]) -> SMatrix<f64, NX, NX> {
    let mut q = SMatrix::<f64, NX, NX>::zeros();
    let mut k = 0;
    for j in 0..NX {
        for i in 0..=j {
            q[(i, j)] = x[k];
            q[(j, i)] = x[k];
            k += 1;
        }
    }
    q
}

/// H_i (1×4) from the decision vector.
pub(crate) fn h_of(x: &[f64], i: usize) -> SMatrix<f64, 1, NX> {
    SMatrix::<f64, 1, NX>::from_row_slice(&x[H0 + NX * i..H0 + NX * (i + 1)])
}

/// Performance weights: z = C x + D u, disturbance weight W_w (errata 12).
#[derive(Debug, Clone)]
pub(crate) struct Performance {
    /// nz×4.
    pub C: DMatrix<f64>,
    /// nz×1.
    pub D: DMatrix<f64>,
    /// Diagonal of W_w (5).
    pub w: [f64; NW],
    /// Decay rate α ≥ 0 [1/s].
    pub alpha: f64,
}

impl Performance {
    /// z = [w_ey e_y, w_dpsi Δψ, w_vy v_y, w_u δ_fb], dropping zero rows.
    pub fn new(z_weights: [f64; 3], u_weight: f64, w: [f64; NW], alpha: f64) -> Self {
        let mut rows: Vec<([f64; NX], f64)> = Vec::new();
        for (j, &wz) in z_weights.iter().enumerate() {
            if wz != 0.0 {
                let mut r = [0.0; NX];
                r[j] = wz;
                rows.push((r, 0.0));
            }
        }
        if u_weight != 0.0 {
            rows.push(([0.0; NX], u_weight));
        }
        let nz = rows.len();
        let C = DMatrix::from_fn(nz, NX, |i, j| rows[i].0[j]);
        let D = DMatrix::from_fn(nz, 1, |i, _| rows[i].1);
        Self { C, D, w, alpha }
    }
}

/// State and input scaling x = T x̃, u = s_u ũ (errata 13).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scaling {
    /// Diagonal of T.
    pub t: [f64; NX],
    /// s_u.
    pub su: f64,
}

impl Scaling {
    /// Input scaling only: ũ such that the largest nominal |B1| entry (C_f/m, C_f l_f/I_z ≈ 10²)
    /// is 1; states stay in physical units (T = I).
    ///
    /// Measured: this removes clarabel's numerical trouble of the raw problem (errata 13) and
    /// gives the same γ* as the unscaled problem (to 1e-4). A state scaling (e.g. T = diag(1,
    /// 0.1, 1, 0.3)) made things worse: the H∞ optimum is approached with Q tending to singular,
    /// so the strictness margin εI acts on the solution, and in scaled units it is a different,
    /// larger margin in physical units (γ* of controller 2 rose by 0.5 %).
    pub fn for_model(model: &DesignModel) -> Self {
        let p = model.matrices(model.vx_max, 1.0 / model.vx_max, &model.nominal());
        let b1 = p.B1.amax();
        Self {
            t: [1.0; NX],
            su: if b1 > 0.0 { 1.0 / b1 } else { 1.0 },
        }
    }

    /// The scaled (A, B1, B2·W_w) of a plant.
    pub fn plant(
        &self,
        p: &ErrorMatrices,
        w: &[f64; NW],
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let mut A = dense(&p.A);
        let mut B1 = dense(&p.B1);
        // Disturbance columns with weight 0 are dropped (smaller LMIs, same constraint).
        let cols: Vec<usize> = (0..NW).filter(|&j| w[j] != 0.0).collect();
        let mut B2 = DMatrix::zeros(NX, cols.len());
        for i in 0..NX {
            for j in 0..NX {
                A[(i, j)] *= self.t[j] / self.t[i];
            }
            B1[(i, 0)] *= self.su / self.t[i];
            for (c, &j) in cols.iter().enumerate() {
                B2[(i, c)] = p.B2[(i, j)] * w[j] / self.t[i];
            }
        }
        (A, B1, B2)
    }

    /// Scaled (C, D).
    pub fn perf(&self, perf: &Performance) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut C = perf.C.clone();
        for i in 0..C.nrows() {
            for j in 0..NX {
                C[(i, j)] *= self.t[j];
            }
        }
        (C, &perf.D * self.su)
    }

    /// Physical Q = T Q̃ T and H = s_u H̃ T from scaled ones.
    pub fn unscale_q(&self, q: &SMatrix<f64, NX, NX>) -> SMatrix<f64, NX, NX> {
        SMatrix::<f64, NX, NX>::from_fn(|i, j| self.t[i] * q[(i, j)] * self.t[j])
    }

    /// Physical H from scaled H̃.
    pub fn unscale_h(&self, h: &SMatrix<f64, 1, NX>) -> SMatrix<f64, 1, NX> {
        SMatrix::<f64, 1, NX>::from_fn(|_, j| self.su * h[(0, j)] * self.t[j])
    }
}

/// The bounded-real-lemma matrix M (must be ≺ 0) for given Q, H_i and γ².
#[allow(clippy::too_many_arguments)]
pub(crate) fn brl_matrix(
    A: &DMatrix<f64>,
    B1: &DMatrix<f64>,
    B2: &DMatrix<f64>,
    C: &DMatrix<f64>,
    D: &DMatrix<f64>,
    alpha: f64,
    Q: &DMatrix<f64>,
    H: &DMatrix<f64>,
    g2: f64,
) -> DMatrix<f64> {
    let nw = B2.ncols();
    let nz = C.nrows();
    let n = NX + nw + nz;
    let mut M = DMatrix::zeros(n, n);
    let aq = A * Q + B1 * H;
    let he = &aq + aq.transpose() + Q * (2.0 * alpha);
    let z = C * Q + D * H;
    M.view_mut((0, 0), (NX, NX)).copy_from(&he);
    M.view_mut((0, NX), (NX, nw)).copy_from(B2);
    M.view_mut((NX, 0), (nw, NX)).copy_from(&B2.transpose());
    M.view_mut((0, NX + nw), (NX, nz)).copy_from(&z.transpose());
    M.view_mut((NX + nw, 0), (nz, NX)).copy_from(&z);
    for k in 0..nw {
        M[(NX + k, NX + k)] = -g2;
    }
    for k in 0..nz {
        M[(NX + nw + k, NX + nw + k)] = -1.0;
    }
    M
}

/// The bounded-real-lemma matrix for a *fixed* γ with the disturbance block eliminated by a
/// Schur complement (exactly equivalent, since −γ²I ≺ 0):
/// [He(AQ + B1H) + 2αQ + γ⁻² B2B2ᵀ, (CQ + DH)ᵀ; CQ + DH, −I] ≺ 0. Used in step 2 (8×8 instead of
/// 13×13 blocks); the verification always rebuilds the full matrix of [`brl_matrix`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn brl_matrix_fixed_gamma(
    A: &DMatrix<f64>,
    B1: &DMatrix<f64>,
    B2: &DMatrix<f64>,
    C: &DMatrix<f64>,
    D: &DMatrix<f64>,
    alpha: f64,
    Q: &DMatrix<f64>,
    H: &DMatrix<f64>,
    g2: f64,
) -> DMatrix<f64> {
    let nz = C.nrows();
    let n = NX + nz;
    let mut M = DMatrix::zeros(n, n);
    let aq = A * Q + B1 * H;
    let he = &aq + aq.transpose() + Q * (2.0 * alpha) + B2 * B2.transpose() / g2;
    let z = C * Q + D * H;
    M.view_mut((0, 0), (NX, NX)).copy_from(&he);
    M.view_mut((0, NX), (NX, nz)).copy_from(&z.transpose());
    M.view_mut((NX, 0), (nz, NX)).copy_from(&z);
    for k in 0..nz {
        M[(NX + k, NX + k)] = -1.0;
    }
    M
}

/// Step-1 form of the bounded-real lemma with γ² moved onto the output block:
/// [He(AQ̂ + B1Ĥ) + 2αQ̂ + B2B2ᵀ, (CQ̂ + DĤ)ᵀ; CQ̂ + DĤ, −γ²I] ≺ 0, an LMI in (Q̂, Ĥ, γ²).
///
/// Derivation: the Schur complement of −γ²I in [`brl_matrix`] gives
/// He(AQ + B1H) + γ⁻²B2B2ᵀ + ZᵀZ ≺ 0 (Z = CQ + DH); multiplying by γ² and substituting
/// Q̂ = γ²Q, Ĥ = γ²H gives He(AQ̂ + B1Ĥ) + B2B2ᵀ + γ⁻²ẐᵀẐ ≺ 0, whose Schur complement is the
/// matrix above. Same γ* and K = ĤQ̂⁻¹ = HQ⁻¹ as the 13×13 form, with 8×8 blocks.
#[allow(clippy::too_many_arguments)]
pub(crate) fn brl_matrix_gamma_on_z(
    A: &DMatrix<f64>,
    B1: &DMatrix<f64>,
    B2: &DMatrix<f64>,
    C: &DMatrix<f64>,
    D: &DMatrix<f64>,
    alpha: f64,
    Q: &DMatrix<f64>,
    H: &DMatrix<f64>,
    g2: f64,
) -> DMatrix<f64> {
    let mut M = brl_matrix_fixed_gamma(A, B1, B2, C, D, alpha, Q, H, 1.0);
    for k in NX..M.nrows() {
        M[(k, k)] = -g2;
    }
    M
}

/// One (speed vertex, parameter corner) pair of the vertex set.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VertexPoint {
    /// Speed vertex index 0..4 (order of [`crate::lateral::scheduling::SpeedPolytope::vertex`]).
    pub i: usize,
    /// (vx, 1/vx) of the vertex.
    pub vw: (f64, f64),
    /// Corner index.
    pub c: usize,
    /// Parameters of the corner.
    pub p: FrozenParams,
}

/// All (vertex, corner) pairs; with `tie_stiffness` (paper's Nf = Nr) only corners with equal
/// relative stiffness deviation are kept.
pub(crate) fn vertex_points(model: &DesignModel, tie_stiffness: bool) -> Vec<VertexPoint> {
    let corners: Vec<FrozenParams> = model
        .corners()
        .into_iter()
        .filter(|p| {
            !tie_stiffness || ((p.cf > model.cf0) == (p.cr > model.cr0)) || model.c_unc == 0.0
        })
        .collect();
    let mut out = Vec::new();
    for (i, vw) in model.polytope().vertices().into_iter().enumerate() {
        for (c, p) in corners.iter().enumerate() {
            out.push(VertexPoint { i, vw, c, p: *p });
        }
    }
    out
}

/// Name of a vertex LMI in messages.
pub(crate) fn point_name(v: &VertexPoint) -> String {
    format!(
        "BRL LMI at speed vertex {} (vx = {:.3} m/s, 1/vx = {:.4} s/m), corner {} (Cf = {:.0}, Cr = {:.0}, m = {:.1}, Iz = {:.1})",
        v.i + 1,
        v.vw.0,
        v.vw.1,
        v.c + 1,
        v.p.cf,
        v.p.cr,
        1.0 / v.p.a,
        1.0 / v.p.b
    )
}

/// Which scalar variables follow Q and H in the decision vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Stage {
    /// Step 1: variable γ² at index S0; objective γ².
    MinGamma,
    /// Step 2: fixed γ²; variable t at index S0; objective t.
    MinGain { g2: f64 },
}

/// Builds the LMIs of one stage in scaled coordinates.
pub(crate) fn build_lmis(
    model: &DesignModel,
    points: &[VertexPoint],
    perf: &Performance,
    sc: &Scaling,
    stage: Stage,
    margin: f64,
) -> (usize, Vec<f64>, Vec<AffineLmi>) {
    let n_var = S0 + 1;
    let mut c = vec![0.0; n_var];
    c[S0] = 1.0;
    let (Cs, Ds) = sc.perf(perf);
    let mut lmis = Vec::with_capacity(points.len() + 5);
    // Q ⪰ margin·I.
    lmis.push(AffineLmi::from_affine(n_var, |x| {
        let q = dense(&q_of(x));
        q - DMatrix::identity(NX, NX) * margin
    }));
    for v in points {
        let plant = model.matrices(v.vw.0, v.vw.1, &v.p);
        let (A, B1, B2) = sc.plant(&plant, &perf.w);
        let i = v.i;
        let lmi = AffineLmi::from_affine(n_var, |x| {
            let q = dense(&q_of(x));
            let h = dense(&h_of(x, i));
            let M = match stage {
                Stage::MinGamma => {
                    brl_matrix_gamma_on_z(&A, &B1, &B2, &Cs, &Ds, perf.alpha, &q, &h, x[S0])
                }
                Stage::MinGain { g2 } => {
                    brl_matrix_fixed_gamma(&A, &B1, &B2, &Cs, &Ds, perf.alpha, &q, &h, g2)
                }
            };
            let n = M.nrows();
            -M - DMatrix::identity(n, n) * margin
        });
        lmis.push(lmi);
    }
    if let Stage::MinGain { .. } = stage {
        for i in 0..4 {
            lmis.push(AffineLmi::from_affine(n_var, |x| {
                let mut S = DMatrix::zeros(NX + 1, NX + 1);
                S[(0, 0)] = x[S0];
                let h = h_of(x, i);
                for j in 0..NX {
                    S[(0, j + 1)] = h[(0, j)];
                    S[(j + 1, 0)] = h[(0, j)];
                }
                S.view_mut((1, 1), (NX, NX)).copy_from(&dense(&q_of(x)));
                S
            }));
        }
    }
    (n_var, c, lmis)
}
